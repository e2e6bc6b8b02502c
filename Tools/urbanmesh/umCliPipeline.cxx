// `urbanmesh pipeline`: reconstruct (for point clouds) -> features -> decimate -> compare, with
// a summary table. Without an input it runs on a synthetic building scan made in code.
#include "umCliCommands.h"
#include "umCliExport.h"

#include "umCliFormats.h"
#include "umCliIO.h"
#include "umCliOptions.h"
#include "umCliProgress.h"
#include "umCliStages.h"
#include "umCliTiles.h"

#include "umSyntheticBuilding.h"

#include "vtkAbstractArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

namespace fs = std::filesystem;

namespace umCli
{
namespace
{
vtkSmartPointer<vtkPolyData> syntheticScan(double spacing, double noise, std::uint64_t seed)
{
  const um::TriangleMesh building = um::makeSyntheticBuilding();
  const um::PointCloud scan = um::sampleSurface(building, spacing, noise, seed);
  auto data = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(scan.points.size()));
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(static_cast<vtkIdType>(scan.points.size()));
  for (std::size_t i = 0; i < scan.points.size(); ++i)
  {
    const um::Vec3& p = scan.points[i];
    points->SetPoint(static_cast<vtkIdType>(i), p.x(), p.y(), p.z());
    const um::Vec3 n = i < scan.normals.size() ? scan.normals[i] : um::Vec3(0, 0, 1);
    normals->SetTuple3(static_cast<vtkIdType>(i), n.x(), n.y(), n.z());
  }
  data->SetPoints(points);
  data->GetPointData()->SetNormals(normals);
  return data;
}

/// "dir/building_decimated.ply" -> "dir/building": the prefix of the intermediate files.
std::string basePrefix(const std::string& out)
{
  fs::path p(out);
  std::string stem = p.stem().string();
  const std::string suffix = "_decimated";
  if (stem.size() > suffix.size() &&
    stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
  {
    stem.resize(stem.size() - suffix.size());
  }
  return (p.parent_path() / stem).string();
}
} // namespace

int commandPipeline(int argc, char** argv, int first)
{
  Options o("pipeline", "urbanmesh pipeline [IN] [-o OUT] [options]",
    "Runs reconstruct -> features -> decimate -> compare and prints a summary: faces before\n"
    "and after (the share kept), Hausdorff mean/RMS/max (absolute and % of the bounding-box\n"
    "diagonal), time and peak memory per stage. A point cloud IN is reconstructed first; a mesh\n"
    "IN (with faces) skips reconstruction. Without IN, a synthetic building scan made in code\n"
    "(12 x 8 m, gable roof, recessed windows) is used. Besides OUT, the intermediate results are\n"
    "written next to it: PREFIX_scan.ply (synthetic input), PREFIX_reconstructed.ply,\n"
    "PREFIX_features.vtp, PREFIX_distances.vtp, where OUT is PREFIX_decimated.EXT.\n"
    "The options of reconstruct, decimate and compare apply, and of features --scales, --mode,\n"
    "--k and --feature-spacing (features' --spacing; --spacing here is the synthetic scan's).\n"
    "The budget is one of --keep F (fraction kept, default), --reduction F (fraction removed)\n"
    "or --faces N.");
  o.add("output", "OUT", "urbanmesh-output/<name>_decimated.ply", "decimated mesh", "o")
    .add("spacing", "X", "0.1", "synthetic input: sample spacing (m)")
    .add("noise", "X", "0.01", "synthetic input: normal noise standard deviation (m)")
    .add("synthetic-seed", "N", "1", "synthetic input: random seed")
    .flag("no-intermediate", "write only OUT")
    .add("classes", "LIST", "", "LAS input: keep only these classes (6 buildings; 2,6)")
    .add("bounds", "X0,X1,Y0,Y1,Z0,Z1", "",
      "LAS input: keep only the points in this box (file coordinates)")
    .add("tiles", "DIR", "",
      "also export the decimated mesh as a 3D Tiles set (as urbanmesh export; the --tiles-* "
      "options are export's); with --tile-size: the district tileset of the per-tile meshes "
      "(as export --district)");
  addWebOptions(o, "tiles-", "1");
  addReconstructOptions(o);
  {
    // Four of features' options, declared as features declares them (one default, one help);
    // its --spacing would clash with the synthetic input's --spacing: renamed here.
    Options features("features", "", "");
    addFeaturesOptions(features);
    const char* const names[][2] = { { "scales", "scales" }, { "mode", "mode" },
      { "feature-spacing", "spacing" }, { "k", "k" } };
    for (const auto& name : names)
    {
      const OptionSpec* s = features.declared(name[1]);
      o.add(name[0], s->placeholder, s->defaultValue, "features: " + s->help);
    }
  }
  addDecimateOptions(o);
  addCompareOptions(o);
  addTilesOptions(o);
  o.addCommon(true);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  if (tilesRequested(o))
  {
    return runTiledPipeline(o);
  }
  if (o.positional().size() > 1)
  {
    throw UsageError("urbanmesh pipeline takes at most one input (got " +
      std::to_string(o.positional().size()) + ")");
  }
  checkOptions(o, true, false, true, true);
  const bool synthetic = o.positional().empty();
  const double spacing = o.number("spacing", 1e-4, 100.0);
  const double noise = o.number("noise", 0.0, 10.0);
  const long long seed = o.integer64("synthetic-seed", 0, (1LL << 62));
  std::string out = o.str("output");
  if (!o.given("output"))
  {
    const std::string name =
      synthetic ? std::string("building") : fs::path(o.positional()[0]).stem().string();
    out = (fs::path("urbanmesh-output") / (name + "_decimated.ply")).string();
  }
  checkOutputPath(out, true);
  const bool intermediate = !o.isSet("no-intermediate");
  const std::string prefix = basePrefix(out);
  const bool ascii = o.isSet("ascii");
  // Checked before any stage runs: a bad --tiles-* option costs nothing.
  const bool tiles = o.given("tiles");
  WebSettings tileSettings;
  std::string tileDir;
  if (tiles)
  {
    tileSettings = readWebSettings(o, "tiles-");
    tileDir = prepareWebFolder(o.str("tiles"));
  }

  // The features stage reads its options from a view of the pipeline's (--feature-spacing).
  Options fo("pipeline", "", "");
  addFeaturesOptions(fo);
  fo.addCommon(true);
  {
    std::vector<std::string> args = { "urbanmesh", "--scales", o.str("scales"), "--mode",
      o.str("mode"), "--spacing", o.str("feature-spacing"), "--k", o.str("k"), "--threads",
      o.str("threads") };
    std::vector<char*> av;
    for (std::string& a : args)
    {
      av.push_back(&a[0]);
    }
    fo.parse(static_cast<int>(av.size()), av.data(), 1);
  }
  checkOptions(fo, false, true, false, false);

  std::vector<StageRecord> records;
  std::vector<std::string> written;
  // Files are written as soon as they are made (kept if a later stage fails); their time and
  // peak memory add up to one "write" stage.
  StageRecord writes;
  writes.name = "write";
  writes.peakIsStage = true;
  vtkSmartPointer<vtkAbstractArray> inputCrs; // a LAS input's CRS, passed on to VTP outputs
  auto save = [&](vtkPolyData* data, const std::string& path, const std::string& what)
  {
    if (inputCrs && !data->GetFieldData()->GetAbstractArray("CRS"))
    {
      data->GetFieldData()->AddArray(inputCrs);
    }
    StageMeter meter("write");
    writePolyData(data, path, ascii);
    const StageRecord w = meter.stop();
    writes.seconds += w.seconds;
    writes.peakMiB = std::max(writes.peakMiB, w.peakMiB);
    writes.peakIsStage = writes.peakIsStage && w.peakIsStage;
    written.push_back(path + " (" + what + ")");
  };
  vtkSmartPointer<vtkPolyData> input;
  std::string inputName;
  if (synthetic)
  {
    StageMeter meter("input");
    input = syntheticScan(spacing, noise, static_cast<std::uint64_t>(seed));
    records.push_back(
      meter.stop("synthetic building scan, " + thousands(input->GetNumberOfPoints()) +
        " points (spacing " + fmt(spacing) + ", noise " + fmt(noise) + ")"));
    inputName = "synthetic building scan";
    if (intermediate)
    {
      save(input, prefix + "_scan.ply", "input scan");
    }
  }
  else
  {
    inputName = o.positional()[0];
    setLasClasses(o, inputName);
    StageMeter meter("read");
    input = readPolyData(inputName);
    inputCrs = input->GetFieldData()->GetAbstractArray("CRS");
    records.push_back(meter.stop(thousands(input->GetNumberOfPoints()) + " points, " +
      thousands(countTriangles(input)) + " faces"));
  }
  std::cout << "input: " << inputName << "\n";

  vtkSmartPointer<vtkPolyData> mesh;
  if (hasSurface(input))
  {
    std::cout << "reconstruct: skipped, the input already has " << thousands(countTriangles(input))
              << " faces\n";
    mesh = input;
  }
  else
  {
    StageRecord r;
    mesh = runReconstruct(input, o, r);
    records.push_back(r);
    if (intermediate)
    {
      save(mesh, prefix + "_reconstructed.ply", "reconstructed mesh");
    }
  }

  StageRecord r;
  auto marked = runFeatures(mesh, fo, r);
  records.push_back(r);
  if (intermediate)
  {
    save(marked, prefix + "_features.vtp", "mesh with IsFeature, FeatureClass...");
  }

  std::string note;
  auto decimated = runDecimate(marked, o, r, note);
  records.push_back(r);
  if (!note.empty())
  {
    std::cout << note << "\n";
  }

  vtkSmartPointer<vtkPolyData> distances;
  // The marked mesh is the reconstruction plus IsFeature: the feature measures can use it.
  const CompareStats stats = runCompare(marked, decimated, o, r, &distances);
  records.push_back(r);

  save(decimated, out, "decimated mesh");
  std::rotate(written.begin(), written.end() - 1, written.end()); // the result first
  if (intermediate)
  {
    save(distances, prefix + "_distances.vtp", "reference with point array Distance");
  }
  writes.result = std::to_string(written.size()) + " files";
  records.push_back(writes);
  if (tiles)
  {
    // The decimated mesh (or a chain of it, --tiles-lod) as export writes it; errors against the
    // mesh before decimation, so a tile's geometric error is the pipeline's Hausdorff distance.
    std::cout << "\n== 3D Tiles (" << tileDir << ") ==\n";
    std::vector<StageRecord> tileRecords;
    const WebInput reference = webInputFrom(marked);
    // Reconstruction and decimation drop a scan's RGB: the tiles take it from the input.
    const WebInput scanColors = webColorSource(input);
    exportWeb(
      webInputFrom(decimated), tileSettings, tileDir, tileRecords, &reference.mesh, &scanColors);
    for (StageRecord& t : tileRecords)
    {
      t.name = t.name == "decimate" ? "tiles lod" : "tiles " + t.name;
      records.push_back(t);
    }
    written.push_back(tileDir + "/tileset.json (3D Tiles)");
  }

  const long long before = countTriangles(mesh);
  const long long after = countTriangles(decimated);
  std::cout << "\n== urbanmesh pipeline summary ==\n";
  std::cout << "faces before: " << thousands(before) << "\nfaces after:  " << thousands(after)
            << "\n"
            << keptLine(before, after) << "\n";
  std::cout << formatCompare(stats) << "\n";
  printStageTable(records.data(), static_cast<int>(records.size()));
  double total = 0;
  double peak = peakRssMiB();
  for (const StageRecord& s : records)
  {
    total += s.seconds;
    peak = std::max(peak, s.peakMiB);
  }
  std::printf("total %.2f s, peak memory of the process %.0f MiB\n", total, peak);
  std::cout << "\nwrote:\n";
  for (const std::string& w : written)
  {
    std::cout << "  " << w << "\n";
  }
  return 0;
}
} // namespace umCli
