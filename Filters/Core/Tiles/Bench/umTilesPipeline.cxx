// um_tiles_pipeline: the tiled pipeline without VTK, for benchmarks (the same
// driver as `urbanmesh pipeline --tile-size`). Prints the figures of the run
// and the peak memory.
//   um_tiles_pipeline IN [--tile-size M | --tile-points N] [--tile-margin M]
//   [--depth D]
//     [--keep F | --faces N] [--trim D] [--samples-per-node X] [--threads N]
//     [--no-features] [--scale S] [--point-weight W] [--full-depth D] [--cg-iterations N]
//     [--cg-tolerance X]
//     [--neumann] [--no-repair-normals] [--no-align] [--seam-reach R] [--band-once]
//     (the Poisson and normal switches are PoissonOptions / TiledPipelineOptions fields, for
//     the distance study of Testing/Benchmarks/results/2026-12-20_tiles_distance.md)
//     [--tiles-dir DIR] [--merged OUT.ply] [--scratch DIR]
//     [--save-tiles DIR | --seams-from DIR [--seam-processes N]]
// --save-tiles copies the tile results (scratch folder after the last tile) to DIR;
// --seams-from DIR (with the same --scratch and options as the run that saved them) splits
// again, then runs the seam pass alone on those results: to time and compare the seam pass
// (--seam-processes: as N processes would, their shares of windows one after another).
#include "umTiledPipeline.h"
#include "umTiledPipelineStages.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
// The seam pass alone on saved tile results (see --seams-from).
um::tiles::TiledPipelineReport seamPassOnly(const std::string& input, const std::string& saved,
  const um::tiles::TiledPipelineOptions& o, int processes)
{
  namespace t = um::tiles;
  t::TiledPipelineReport r;
  r.split = t::splitIntoTiles(input, o.scratchDir, o.tiling);
  for (const std::string& f : r.split.files)
    if (!f.empty())
      fs::remove(f);
  fs::copy(saved, o.scratchDir, fs::copy_options::overwrite_existing | fs::copy_options::recursive);
  const t::TiledPlan plan = t::planTiles(r.split, o);
  const t::Tiling& tiling = r.split.tiling;
  std::vector<std::string> runFiles(tiling.count());
  t::TileTotals totals;
  std::vector<std::int64_t> seamFaces(tiling.count(), 0);
  for (int k = 0; k < tiling.count(); ++k)
  {
    const std::string path = o.scratchDir + "/tile_" + std::to_string(k % tiling.nx) + "_" +
      std::to_string(k / tiling.nx) + ".run";
    if (!fs::exists(path))
      continue;
    const t::TileRun run = t::readTileRun(path);
    seamFaces[k] = static_cast<std::int64_t>(run.seam.mesh.triangles.size());
    totals.croppedFaces += run.croppedFaces;
    totals.tileFaces += run.tileFaces;
    totals.interiorFaces += run.interiorFaces;
    ++totals.tilesRun;
    runFiles[k] = path;
  }
  totals.tilesSkipped = tiling.count() - totals.tilesRun;
  const double c0 = t::cpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  if (processes <= 1)
    t::finishTiledPipeline(plan, runFiles, totals, o, r);
  else
  {
    // The shares of processes 1.. one after another, then process 0's (prepared, decimated
    // and written, then the others' decimated and written).
    const std::vector<int> owner = t::assignSeamWindows(plan, o, processes, seamFaces);
    for (int p = 1; p < processes; ++p)
    {
      const double c = t::cpuSeconds();
      t::prepareSeamWindows(plan, runFiles, o, owner, p);
      std::printf("seam windows of process %d of %d prepared: %.2f cpu-s\n", p, processes,
        t::cpuSeconds() - c);
    }
    double c = t::cpuSeconds();
    t::finishTiledPipeline(plan, runFiles, totals, o, r, owner,
      [&]()
      {
        std::printf("process 0: its windows prepared, decimated and written: %.2f cpu-s\n",
          t::cpuSeconds() - c);
        c = t::cpuSeconds();
      });
    std::printf(
      "process 0: the others' windows decimated and written: %.2f cpu-s\n", t::cpuSeconds() - c);
  }
  r.cpuSeams = t::cpuSeconds() - c0;
  r.secondsSeams = t::secondsSince(t0);
  return r;
}
} // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::cerr
      << "usage: um_tiles_pipeline IN [--tile-size M | --tile-points "
         "N] [--tile-margin M] "
         "[--depth D] [--keep F | --faces N] [--trim D] "
         "[--samples-per-node X] [--scale S] [--point-weight W] [--full-depth D] "
         "[--cg-iterations N] [--cg-tolerance X] [--neumann] [--no-repair-normals] [--band-once] "
         "[--threads N] [--no-features] [--tiles-dir DIR] [--merged "
         "OUT.ply] [--scratch DIR]\n";
    return 2;
  }
  um::tiles::TiledPipelineOptions o;
  std::string input, scratch, saveTiles, seamsFrom;
  int seamProcesses = 1;
  for (int a = 1; a < argc; ++a)
  {
    const std::string k = argv[a];
    auto next = [&]() -> std::string
    {
      if (a + 1 >= argc)
      {
        std::cerr << "um_tiles_pipeline: error: " << k << " needs a value\n";
        std::exit(2);
      }
      return argv[++a];
    };
    if (k == "--tile-size")
      o.tiling.tileSize = std::stod(next());
    else if (k == "--tile-points")
      o.tiling.pointsPerTile = std::stoll(next());
    else if (k == "--tile-margin")
      o.tiling.margin = std::stod(next());
    else if (k == "--depth")
      o.poisson.depth = std::stoi(next());
    else if (k == "--scale")
      o.poisson.scale = std::stod(next()); // the cube over tile + margins: sets the finest cell
    else if (k == "--point-weight")
      o.poisson.pointWeight = std::stod(next());
    else if (k == "--full-depth")
      o.poisson.fullDepth = std::stoi(next());
    else if (k == "--cg-iterations")
      o.poisson.cgIterations = std::stoi(next());
    else if (k == "--cg-tolerance")
      o.poisson.cgTolerance = std::stod(next());
    else if (k == "--samples-per-node")
      o.poisson.samplesPerNode = std::stod(next());
    else if (k == "--keep")
      o.keep = std::stod(next());
    else if (k == "--faces")
      o.targetFaces = std::stoll(next());
    else if (k == "--trim")
      o.trimDistance = std::stod(next());
    else if (k == "--threads")
    {
      const int n = std::stoi(next());
      o.poisson.threads = o.decimate.threads = o.featureOptions.threads = n;
    }
    else if (k == "--seam-reach")
      o.seamWindowReach = std::stoi(next());
    else if (k == "--no-align")
      o.alignLattice = false;
    else if (k == "--band-once")
      o.decimateBandOnce = true; // the seam pass alone decimates the band
    else if (k == "--neumann")
      o.poisson.neumannBoundary = true;
    else if (k == "--no-repair-normals")
      o.repairNormals = false;
    else if (k == "--no-features")
      o.features = false;
    else if (k == "--tiles-dir")
      o.tileDir = next();
    else if (k == "--merged")
      o.merged = next();
    else if (k == "--scratch")
      scratch = next();
    else if (k == "--save-tiles")
      saveTiles = next();
    else if (k == "--seams-from")
      seamsFrom = next();
    else if (k == "--seam-processes")
      seamProcesses = std::stoi(next());
    else if (!k.empty() && k[0] != '-' && input.empty())
      input = k;
    else
    {
      std::cerr << "um_tiles_pipeline: error: unknown argument '" << k << "'\n";
      return 2;
    }
  }
  if (o.tiling.tileSize <= 0 && o.tiling.pointsPerTile <= 0)
    o.tiling.pointsPerTile = 1000000;
  const bool ownScratch = scratch.empty();
  if (ownScratch)
    scratch = (fs::temp_directory_path() / ("um_tiles_" + std::to_string(::getpid()))).string();
  fs::create_directories(scratch);
  if (!o.tileDir.empty())
    fs::create_directories(o.tileDir);
  o.scratchDir = scratch;
  o.log = [](const std::string& s) { std::cout << s << std::endl; };
  if (!saveTiles.empty())
    o.afterTiles = [&]()
    {
      fs::remove_all(saveTiles);
      fs::copy(scratch, saveTiles);
    };
  const auto t0 = std::chrono::steady_clock::now();
  int rc = 0;
  try
  {
    const um::tiles::TiledPipelineReport r = seamsFrom.empty()
      ? um::tiles::runTiledPipeline(input, o)
      : seamPassOnly(input, seamsFrom, o, seamProcesses);
    const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& t = r.split.tiling;
    std::printf("tiling: origin %.3f %.3f size %.6g margin %.6g nx %d ny %d\n", t.originX,
      t.originY, t.size, t.margin, t.nx, t.ny);
    std::printf("points %lld, tiles run %d, skipped %d, largest tile %lld points\n",
      static_cast<long long>(r.split.points), r.tilesRun, r.tilesSkipped,
      static_cast<long long>(r.largestTilePoints));
    std::printf("cell %.4g (%s), band %.4g, weld tolerance %.4g\n", r.cellSize,
      r.latticeAligned ? "one lattice for all tiles" : "per-tile cubes", r.bandWidth,
      r.weldTolerance);
    std::printf("faces: cropped %lld, target %lld, after tiles %lld (interior "
                "%lld), band %lld -> %lld, "
                "final %lld (budget error %+.3f%%), vertices %lld\n",
      static_cast<long long>(r.croppedFaces), static_cast<long long>(r.targetFaces),
      static_cast<long long>(r.tileFaces), static_cast<long long>(r.interiorFaces),
      static_cast<long long>(r.bandFacesBefore), static_cast<long long>(r.bandFacesAfter),
      static_cast<long long>(r.finalFaces),
      100.0 * (static_cast<double>(r.finalFaces) - static_cast<double>(r.targetFaces)) /
        static_cast<double>(std::max<long long>(1, r.targetFaces)),
      static_cast<long long>(r.finalVertices));
    std::printf("zip: %zu seam vertices, %zu welded, %zu loops closed by %zu "
                "triangles, %zu open "
                "chains, %zu unfilled loops, %zu in-plane faces dropped, %zu open seam "
                "edges -> %zu faces "
                "trimmed, %zu seam boundary edges left\n",
      r.zip.seamVertices, r.zip.welded, r.zip.loops, r.zip.gapTriangles, r.zip.openChains,
      r.zip.unfilledLoops, r.zip.duplicateFaces, r.zip.openSeamEdges, r.zip.trimmedFaces,
      r.zip.seamBoundaryEdges);
    std::printf("seam pass: %d windows, largest %lld faces read; memory: peak %.1f MiB after the "
                "tiles, resident at most %.1f MiB at the end of a window, peak %.1f MiB in all\n",
      r.seamWindows, static_cast<long long>(r.largestWindowFaces), r.peakTilesMiB,
      r.seamResidentMiB, um::tiles::peakResidentMiB());
    std::printf("time: split %.2f s, tiles %.2f s (poisson %.2f, features "
                "%.2f, decimate %.2f), "
                "seams %.2f s, write %.2f s, total %.2f s = %.3f s per million "
                "points\n",
      r.secondsSplit, r.secondsTiles, r.secondsPoisson, r.secondsFeatures, r.secondsDecimate,
      r.secondsSeams, r.secondsWrite, secs, secs / (static_cast<double>(r.split.points) / 1e6));
    std::printf("cpu: split %.2f s, tiles %.2f s, seam pass %.2f s (reading the tile results %.2f, "
                "zip %.2f, decimation %.2f)\n",
      r.cpuSplit, r.cpuTiles, r.cpuSeams, r.cpuSeamRead, r.cpuSeamZip, r.cpuSeamDecimate);
  }
  catch (const std::exception& e)
  {
    std::cerr << "um_tiles_pipeline: error: " << e.what() << "\n";
    rc = 1;
  }
  std::printf("peak resident memory (VmHWM) %.0f MiB\n", um::tiles::peakResidentMiB());
  if (ownScratch)
    fs::remove_all(scratch);
  return rc;
}
