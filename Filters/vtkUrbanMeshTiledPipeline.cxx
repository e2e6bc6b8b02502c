#include "vtkUrbanMeshTiledPipeline.h"

#include "vtkCellArray.h"
#include "vtkCommunicator.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include "umTileMeshIO.h"
#include "umTileSeam.h"
#include "umTiledPipelineStages.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;

vtkStandardNewMacro(vtkUrbanMeshTiledPipeline);

namespace
{
std::string str(const char* s)
{
  return s ? std::string(s) : std::string();
}

const char* const Aborted = "aborted";

std::string runFile(const std::string& scratch, int k)
{
  return scratch + "/tile_" + std::to_string(k) + ".run";
}
} // namespace

vtkUrbanMeshTiledPipeline::vtkUrbanMeshTiledPipeline()
{
  // The defaults are the core's (and so the CLI's tiled mode).
  const um::tiles::TiledPipelineOptions o;
  this->Depth = o.poisson.depth;
  this->Keep = o.keep;
  this->TargetFaces = o.targetFaces;
  this->TrimDistance = o.trimDistance;
  this->Features = o.features;
  this->SetController(vtkMultiProcessController::GetGlobalController());
  this->SetNumberOfInputPorts(0);
}

vtkUrbanMeshTiledPipeline::~vtkUrbanMeshTiledPipeline()
{
  this->SetInputFileName(nullptr);
  this->SetOutputFileName(nullptr);
  this->SetTileDirectory(nullptr);
  this->SetScratchDirectory(nullptr);
  this->SetController(nullptr);
}

vtkCxxSetObjectMacro(vtkUrbanMeshTiledPipeline, Controller, vtkMultiProcessController);

int vtkUrbanMeshTiledPipeline::Execute()
{
  return this->ExecuteTo(str(this->OutputFileName));
}

int vtkUrbanMeshTiledPipeline::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  // Every process must execute (Execute() is collective), not only the one asked for piece 0.
  outputVector->GetInformationObject(0)->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

int vtkUrbanMeshTiledPipeline::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  const bool first = !this->Controller || this->Controller->GetLocalProcessId() == 0;
  std::string merged = str(this->OutputFileName);
  const bool temporary = merged.empty();
  if (temporary)
  {
    // Only process 0 writes it; a name of its own so that two sources never share it.
    fs::path parent = str(this->ScratchDirectory);
    if (parent.empty())
      parent = str(this->TileDirectory);
    if (parent.empty())
      parent = fs::temp_directory_path();
    merged = (parent /
      (".urbanmesh_merged_" + std::to_string(::getpid()) + "_" +
        std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()) + ".ply"))
               .string();
  }
  int ok = this->ExecuteTo(merged);
  if (ok && first)
  {
    try
    {
      const um::TriangleMesh mesh = um::tiles::readPly(merged);
      vtkNew<vtkPoints> points;
      points->SetDataTypeToDouble(); // UTM-size coordinates keep their millimetres
      points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.points.size()));
      for (std::size_t i = 0; i < mesh.points.size(); ++i)
        points->SetPoint(static_cast<vtkIdType>(i), mesh.points[i].data());
      vtkNew<vtkIdTypeArray> offsets, connectivity;
      offsets->SetNumberOfValues(static_cast<vtkIdType>(mesh.triangles.size()) + 1);
      connectivity->SetNumberOfValues(3 * static_cast<vtkIdType>(mesh.triangles.size()));
      for (std::size_t i = 0; i <= mesh.triangles.size(); ++i)
        offsets->SetValue(static_cast<vtkIdType>(i), 3 * static_cast<vtkIdType>(i));
      for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
        for (int c = 0; c < 3; ++c)
          connectivity->SetValue(3 * static_cast<vtkIdType>(i) + c, mesh.triangles[i][c]);
      vtkNew<vtkCellArray> polys;
      polys->SetData(offsets, connectivity);
      output->SetPoints(points);
      output->SetPolys(polys);
    }
    catch (const std::exception& e)
    {
      vtkErrorMacro(<< "reading the merged mesh back: " << e.what());
      ok = 0;
    }
  }
  if (temporary && first)
  {
    std::error_code ec;
    fs::remove(merged, ec);
  }
  this->UpdateProgress(1.0);
  return ok;
}

int vtkUrbanMeshTiledPipeline::ExecuteTo(const std::string& merged)
{
  namespace t = um::tiles;
  vtkMultiProcessController* c = this->Controller;
  const int n = c ? c->GetNumberOfProcesses() : 1;
  const int rank = c ? c->GetLocalProcessId() : 0;
  const bool parallel = c && n > 1;
  this->NumberOfProcesses = parallel ? n : 1;
  this->ParallelMode = parallel
    ? "mpi (" + std::to_string(n) + " processes, " + c->GetClassName() + ")"
    : !c ? "single process (no vtkMultiProcessController)"
         : "single process (" + std::string(c->GetClassName()) + " with 1 process)";
  this->TilesRun = this->TilesRunHere = this->TilesSkipped = 0;
  this->CroppedFaces = this->GlobalTargetFaces = this->FinalFaces = this->FinalVertices = 0;
  this->SeamBoundaryEdges = 0;

  t::TiledPipelineOptions o;
  o.tiling.tileSize = this->TileSize;
  o.tiling.pointsPerTile = this->TilePoints;
  o.tiling.margin = this->TileMargin;
  o.seamWindowReach = this->SeamWindowReach;
  o.merged = merged;
  o.tileDir = str(this->TileDirectory);
  o.poisson.depth = this->Depth;
  o.keep = this->Keep;
  o.targetFaces = this->TargetFaces;
  o.trimDistance = this->TrimDistance;
  o.features = this->Features;
  o.poisson.threads = o.featureOptions.threads = o.decimate.threads = this->Threads;
  if (this->Verbose)
    o.log = [rank](const std::string& s)
    { std::cout << "[rank " << rank << "] " << s << std::endl; };
  auto log = [&](const std::string& s)
  {
    if (o.log)
      o.log(s);
  };
  log(this->ParallelMode);

  // Collectives every process calls in the same order, whatever failed where.
  auto anyFailed = [&](bool failedHere)
  {
    int mine = failedHere ? 1 : 0, all = mine;
    if (parallel)
      c->AllReduce(&mine, &all, 1, vtkCommunicator::MAX_OP);
    return all != 0;
  };
  auto broadcast = [&](std::string& s)
  {
    if (!parallel)
      return;
    long long size = static_cast<long long>(s.size());
    c->Broadcast(&size, 1, 0);
    s.resize(static_cast<std::size_t>(size));
    if (size > 0)
      c->Broadcast(&s[0], size, 0);
  };
  std::string error, scratch, splitBytes;
  auto cleanup = [&]()
  {
    if (rank == 0 && !scratch.empty())
    {
      std::error_code ec;
      fs::remove_all(scratch, ec);
    }
  };

  // 1. Rank 0 checks and splits; every process gets the split.
  t::TiledPlan plan;
  if (rank == 0)
  {
    try
    {
      const std::string input = str(this->InputFileName);
      if (input.empty())
        throw um::Error("no InputFileName");
      if (!fs::is_regular_file(input))
        throw um::Error("'" + input + "' does not exist");
      if (this->TileSize <= 0 && this->TilePoints <= 0)
        throw um::Error("set TileSize or TilePoints");
      if (o.merged.empty() && o.tileDir.empty())
        throw um::Error("set OutputFileName or TileDirectory (nothing would be written)");
      if (!o.merged.empty() && fs::path(o.merged).extension() != ".ply")
        throw um::Error("the merged mesh is written as .ply (got '" + o.merged + "')");
      t::checkTiledOptions(o);
      std::error_code ec;
      if (!o.merged.empty() && fs::path(o.merged).has_parent_path())
        fs::create_directories(fs::path(o.merged).parent_path(), ec);
      if (!o.tileDir.empty())
      {
        fs::create_directories(o.tileDir, ec);
        if (!fs::is_directory(o.tileDir))
          throw um::Error("cannot create the tile folder '" + o.tileDir + "'");
      }
      fs::path parent = str(this->ScratchDirectory);
      if (parent.empty())
        parent = !o.merged.empty() ? fs::absolute(o.merged).parent_path() : fs::absolute(o.tileDir);
      const fs::path dir = parent /
        (".urbanmesh_tiles_" + std::to_string(::getpid()) + "_" +
          std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
      if (!fs::create_directories(dir, ec))
        throw um::Error("cannot create the scratch folder '" + dir.string() + "'");
      scratch = fs::absolute(dir).string();
      o.scratchDir = scratch;
      const double cpu0 = t::cpuSeconds();
      const t::SplitResult split = t::splitIntoTiles(input, scratch, o.tiling);
      std::ostringstream s;
      s << "split: " << split.points << " points into " << split.tiling.nx << " x "
        << split.tiling.ny << " tiles of " << split.tiling.size << " (margin "
        << split.tiling.margin << "), " << t::cpuSeconds() - cpu0
        << " cpu-s (the other processes wait)";
      log(s.str());
      plan = t::planTiles(split, o, log);
      splitBytes = t::serializeSplit(split);
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }
  if (anyFailed(!error.empty()))
  {
    if (!error.empty())
      vtkErrorMacro(<< error);
    cleanup();
    return 0;
  }
  broadcast(scratch);
  broadcast(splitBytes);
  o.scratchDir = scratch;
  if (rank != 0)
  {
    try
    {
      plan = t::planTiles(t::deserializeSplit(splitBytes), o);
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }
  const t::Tiling& tiling = plan.split.tiling;
  this->TilesX = tiling.nx;
  this->TilesY = tiling.ny;
  this->OriginX = tiling.originX;
  this->OriginY = tiling.originY;
  this->TileEdge = tiling.size;

  // 2. Each tile on the rank assignTiles() gives it (by points, not timing); its result (seam part,
  // counts) to a file for rank 0.
  long long local[5] = { 0, 0, 0, 0, 0 }; // cropped, tile, interior faces; tiles run, skipped
  // Per tile: 1 when it ran, then the faces of its seam part (the seam windows' cost).
  std::vector<long long> tileFacts(2 * static_cast<std::size_t>(tiling.count()), 0);
  const double cpuTiles = t::cpuSeconds();
  if (error.empty())
  {
    try
    {
      const std::vector<int> owner = t::assignTiles(plan.split, parallel ? n : 1);
      const auto mine = std::count(owner.begin(), owner.end(), rank);
      int done = 0;
      this->UpdateProgress(0.1);
      for (int k = 0; k < tiling.count(); ++k)
      {
        if (owner[k] != rank)
          continue;
        // Between tiles only; the other processes see it at the next collective.
        if (this->GetAbortExecute())
          throw um::Error(Aborted);
        const t::TileRun run = t::runTile(plan, k, o);
        this->UpdateProgress(0.1 + 0.8 * (++done) / static_cast<double>(mine));
        t::writeTileRun(runFile(scratch, k), run);
        if (run.status == t::TileRun::Run)
        {
          tileFacts[k] = 1;
          tileFacts[tiling.count() + k] = static_cast<long long>(run.seam.mesh.triangles.size());
          local[0] += run.croppedFaces;
          local[1] += run.tileFaces;
          local[2] += run.interiorFaces;
          ++local[3];
          log(t::describeTileRun(plan, k, run));
        }
        else
          ++local[4];
      }
    }
    catch (const std::exception& e)
    {
      error = e.what();
    }
  }
  if (anyFailed(!error.empty()))
  {
    if (!error.empty() && error != Aborted)
      vtkErrorMacro(<< "rank " << rank << ": " << error);
    cleanup();
    return 0;
  }
  this->TilesRunHere = static_cast<int>(local[3]);
  {
    std::ostringstream s;
    s << "tiles: " << local[3] << " run here, " << t::cpuSeconds() - cpuTiles << " cpu-s";
    log(s.str());
  }
  // The global budget's counts, summed over the processes.
  long long global[5] = { local[0], local[1], local[2], local[3], local[4] };
  std::vector<long long> allFacts(tileFacts);
  if (parallel)
  {
    c->AllReduce(local, global, 5, vtkCommunicator::SUM_OP);
    c->AllReduce(tileFacts.data(), allFacts.data(), static_cast<vtkIdType>(tileFacts.size()),
      vtkCommunicator::SUM_OP);
  }
  std::vector<std::string> runFiles(tiling.count());
  std::vector<std::int64_t> seamFaces(tiling.count());
  for (int k = 0; k < tiling.count(); ++k)
  {
    if (allFacts[k])
      runFiles[k] = runFile(scratch, k);
    seamFaces[k] = allFacts[tiling.count() + k];
  }

  // 3. The seam windows: the other ranks prepare theirs (read, zip; no budget needed) to files
  // while rank 0 prepares, decimates and writes its own (the first in window order); then rank
  // 0 decimates the others' in window order and writes the outputs.
  std::vector<int> windowOwner;
  try
  {
    if (parallel)
      windowOwner = t::assignSeamWindows(plan, o, n, seamFaces);
    if (rank != 0)
    {
      const double cpu0 = t::cpuSeconds();
      t::prepareSeamWindows(plan, runFiles, o, windowOwner, rank);
      std::ostringstream s;
      s << "seam windows: " << std::count(windowOwner.begin(), windowOwner.end(), rank) << " of "
        << windowOwner.size() << " prepared here, " << t::cpuSeconds() - cpu0 << " cpu-s";
      log(s.str());
    }
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  // The collective that tells rank 0 the windows of the others are ready (or that one failed).
  bool synced = false, othersFailed = false;
  auto sync = [&](bool failedHere)
  {
    synced = true;
    othersFailed = anyFailed(failedHere);
  };
  if (rank != 0)
  {
    sync(!error.empty());
    if (othersFailed)
    {
      if (!error.empty())
        vtkErrorMacro(<< "rank " << rank << ": " << error);
      return 0; // rank 0 cleans up
    }
  }
  long long figures[5] = { 0, 0, 0, 0, 0 }; // ok, final faces, vertices, target, seam edges
  if (rank == 0)
  {
    const std::string othersFailedMessage = "another process failed to prepare its seam windows";
    try
    {
      if (!error.empty())
        throw um::Error(error);
      const double cpu0 = t::cpuSeconds();
      double cpuOwn = 0;
      t::TileTotals totals;
      totals.croppedFaces = global[0];
      totals.tileFaces = global[1];
      totals.interiorFaces = global[2];
      totals.tilesRun = static_cast<int>(global[3]);
      totals.tilesSkipped = static_cast<int>(global[4]);
      for (int k = 0; k < tiling.count(); ++k)
        if (runFiles[k].empty())
          std::remove(runFile(scratch, k).c_str()); // a skipped tile's
      t::TiledPipelineReport report;
      t::finishTiledPipeline(plan, runFiles, totals, o, report, windowOwner,
        [&]()
        {
          cpuOwn = t::cpuSeconds() - cpu0;
          if (parallel)
            sync(false);
          if (othersFailed)
            throw um::Error(othersFailedMessage);
        });
      std::ostringstream s;
      s << "seams: " << report.zip.welded << " welded, " << report.zip.gapTriangles
        << " gap triangles, " << report.zip.seamBoundaryEdges << " seam boundary edges; faces "
        << report.finalFaces << " (target " << report.targetFaces << "); seam pass here "
        << t::cpuSeconds() - cpu0 << " cpu-s";
      if (parallel)
        s << " (" << std::count(windowOwner.begin(), windowOwner.end(), 0) << " of "
          << windowOwner.size() << " windows prepared here; until the others' were needed "
          << cpuOwn << ")";
      s << "; all windows: read " << report.cpuSeamRead << ", zip " << report.cpuSeamZip
        << ", decimation " << report.cpuSeamDecimate << " cpu-s";
      log(s.str());
      if (report.zip.seamBoundaryEdges > 0 && o.seamWindowReach > 0)
      {
        vtkWarningMacro(<< report.zip.seamBoundaryEdges
                        << " seam boundary edges are left open; tiles this small for the scene "
                           "need a wider seam window (SeamWindowReach "
                        << 2 * o.seamWindowReach << ", or 0 for all seams at once)");
      }
      figures[0] = 1;
      figures[1] = report.finalFaces;
      figures[2] = report.finalVertices;
      figures[3] = report.targetFaces;
      figures[4] = static_cast<long long>(report.zip.seamBoundaryEdges);
    }
    catch (const std::exception& e)
    {
      error = e.what();
      if (error != othersFailedMessage)
        vtkErrorMacro(<< error);
    }
    // Every rank passes the collective once: here when rank 0 needed no window of another
    // (or failed before).
    if (parallel && !synced)
      sync(!error.empty());
    cleanup();
    if (othersFailed)
      return 0; // the others returned without the figures
  }
  if (parallel)
    c->Broadcast(figures, 5, 0);
  this->TilesRun = static_cast<int>(global[3]);
  this->TilesSkipped = static_cast<int>(global[4]);
  this->CroppedFaces = static_cast<vtkIdType>(global[0]);
  this->FinalFaces = static_cast<vtkIdType>(figures[1]);
  this->FinalVertices = static_cast<vtkIdType>(figures[2]);
  this->GlobalTargetFaces = static_cast<vtkIdType>(figures[3]);
  this->SeamBoundaryEdges = static_cast<vtkIdType>(figures[4]);
  return figures[0] ? 1 : 0;
}

void vtkUrbanMeshTiledPipeline::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  auto show = [](const char* s) { return s ? s : "(none)"; };
  os << indent << "InputFileName: " << show(this->InputFileName) << "\n";
  os << indent << "OutputFileName: " << show(this->OutputFileName) << "\n";
  os << indent << "TileDirectory: " << show(this->TileDirectory) << "\n";
  os << indent << "ScratchDirectory: " << show(this->ScratchDirectory) << "\n";
  os << indent << "TileSize: " << this->TileSize << "\n";
  os << indent << "TilePoints: " << this->TilePoints << "\n";
  os << indent << "TileMargin: " << this->TileMargin << "\n";
  os << indent << "SeamWindowReach: " << this->SeamWindowReach << "\n";
  os << indent << "Depth: " << this->Depth << "\n";
  os << indent << "Keep: " << this->Keep << "\n";
  os << indent << "TargetFaces: " << this->TargetFaces << "\n";
  os << indent << "TrimDistance: " << this->TrimDistance << "\n";
  os << indent << "Features: " << this->Features << "\n";
  os << indent << "Threads: " << this->Threads << "\n";
  os << indent << "Verbose: " << this->Verbose << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
  os << indent << "ParallelMode: " << this->ParallelMode << "\n";
  os << indent << "FinalFaces: " << this->FinalFaces << "\n";
}
