// The tiled pipeline as a mode of `urbanmesh pipeline`: the stage options
// (reconstruct, features, decimate) become the core options of
// um::tiles::runTiledPipeline(); the CLI adds the checks, the scratch folder
// and the summary.
#include "umCliTiles.h"

#include "umCliCommands.h"
#include "umCliExport.h"
#include "umCliProgress.h"
#include "umCliStages.h"

#include "umTiledPipeline.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <unistd.h>

namespace fs = std::filesystem;

namespace umCli
{
void addTilesOptions(Options& o)
{
  o.add("tile-size", "M", "",
     "tiled mode: square tiles of M (input units) processed one after "
     "another; memory is set by the tile, not the scene")
    .add("tile-points", "N", "", "tiled mode: tile size chosen for about N points per tile")
    .add("tile-margin", "M", "",
      "tiled mode: overlap reconstructed around each tile (default 10% of "
      "the tile, at most 4)")
    .add("tile-dir", "DIR", "",
      "tiled mode: folder of the per-tile meshes (default PREFIX_tiles "
      "next to OUT)")
    .add("seam-reach", "R", std::to_string(um::tiles::TiledPipelineOptions().seamWindowReach),
      "tiled mode: the seam pass reads the 2R x 2R tiles around each tile corner at a time; "
      "0: all seams at once (memory grows with the scene, but no window can leave a seam open)")
    .flag("merged",
      "tiled mode: also write OUT, all tiles welded into one "
      "mesh (binary PLY, streamed)");
}

bool tilesRequested(const Options& o)
{
  return o.given("tile-size") || o.given("tile-points");
}

int runTiledPipeline(const Options& o)
{
  if (o.positional().empty())
  {
    throw UsageError("the tiled pipeline needs an input point file (.ply, .xyz, .las)");
  }
  if (o.given("tile-size") && o.given("tile-points"))
  {
    throw UsageError("give only one of --tile-size, --tile-points");
  }
  const std::string input = o.positional()[0];
  if (!fs::exists(input))
  {
    throw RunError("'" + input + "' does not exist");
  }
  um::tiles::TiledPipelineOptions t;
  if (o.given("tile-size"))
    t.tiling.tileSize = o.number("tile-size", 1e-3, 1e7);
  else
    t.tiling.pointsPerTile = o.integer64("tile-points", 1000, 1LL << 40);
  if (o.given("tile-margin"))
    t.tiling.margin = o.number("tile-margin", 0.0, 1e7);
  t.seamWindowReach = o.integer("seam-reach", 0, 1000);

  std::string out = o.str("output");
  if (!o.given("output"))
    out = (fs::path("urbanmesh-output") / (fs::path(input).stem().string() + "_decimated.ply"))
            .string();
  const bool merged = o.isSet("merged");
  if (merged && fs::path(out).extension() != ".ply")
    throw UsageError("the tiled pipeline writes its merged mesh as .ply (got '" + out + "')");
  std::string stem = fs::path(out).stem().string();
  const std::string suffix = "_decimated";
  if (stem.size() > suffix.size() &&
    stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
    stem.resize(stem.size() - suffix.size());
  const fs::path outDir = fs::path(out).parent_path();
  const std::string tileDir =
    o.given("tile-dir") ? o.str("tile-dir") : (outDir / (stem + "_tiles")).string();
  std::error_code ec;
  if (!outDir.empty())
    fs::create_directories(outDir, ec);
  fs::create_directories(tileDir, ec);
  if (!fs::is_directory(tileDir))
    throw RunError("cannot create the tile folder '" + tileDir + "'");
  t.tileDir = tileDir;
  t.merged = merged ? out : "";

  // Stage options, as the single-process stages read them.
  t.poisson.depth = o.integer("depth", 1, 12);
  t.poisson.samplesPerNode = o.number("samples-per-node", 0.0, 1000.0);
  t.poisson.pointWeight = o.number("point-weight", 0.0, 1000.0);
  t.poisson.scale = o.number("scale", 1.0, 10.0);
  t.trimDistance = o.number("trim", 0.0, 1e300);
  const int orient = o.choice("orientation", { "up", "viewpoint", "propagate", "auto" });
  const um::NormalOrientation orientations[] = { um::NormalOrientation::Up,
    um::NormalOrientation::Viewpoint, um::NormalOrientation::Propagate,
    um::NormalOrientation::Auto };
  t.normals.orientation = orientations[orient];
  t.normals.neighbours = o.integer("neighbours", 3, 256);
  if (o.isSet("viewpoint"))
  {
    const std::vector<double> vp = o.numbers("viewpoint", -1e300, 1e300);
    if (vp.size() != 3)
      throw UsageError("option --viewpoint needs three numbers X,Y,Z");
    t.normals.viewpoint = um::Vec3(vp[0], vp[1], vp[2]);
  }
  t.useInputNormals = !o.isSet("ignore-normals");
  t.repairNormals = !o.isSet("no-repair-normals");
  const int threads = o.integer("threads", 0, 1024);
  t.poisson.threads = t.featureOptions.threads = t.decimate.threads = threads;
  const std::vector<double> scales = o.numbers("scales", 1e-6, 1e6);
  t.featureOptions.scales = scales;
  t.featureOptions.mode = o.choice("mode", { "relative", "absolute" }) == 0
    ? um::ThresholdMode::Relative
    : um::ThresholdMode::Absolute;
  t.featureOptions.meanSpacing = o.number("feature-spacing", 0.0, 1e300);
  t.featureOptions.k = o.number("k", 0.0, 1.0);
  const int penalty =
    o.choice("penalty", { "none", "additive", "multiplicative", "lock", "lines" });
  t.features = penalty != 0;
  t.decimate.penalty = penalty == 2 ? um::FeaturePenalty::Multiplicative
    : penalty == 3                  ? um::FeaturePenalty::Lock
    : penalty == 4                  ? um::FeaturePenalty::Lines
                                    : um::FeaturePenalty::Additive;
  t.decimate.penaltyScale = o.number("penalty-scale", 0.0, 1e300);
  t.decimate.featureWeight = o.number("feature-weight", 1.0, 1e300);
  // The one global budget.
  int budgets = o.given("keep") + o.given("reduction") + o.given("faces");
  if (budgets > 1)
    throw UsageError("give only one of --keep, --reduction, --faces");
  if (o.given("faces"))
    t.targetFaces = o.integer64("faces", 0, 1LL << 40);
  else if (o.given("reduction"))
    t.keep = 1.0 - o.fraction("reduction", 0.0, 0.999999);
  else
    t.keep = o.fraction("keep", 1e-6, 1.0);

  // --tiles: the per-tile meshes become a district tileset; options checked before the run.
  const bool district = o.given("tiles");
  WebSettings web;
  std::string webDir;
  if (district)
  {
    checkDistrictOptions(o, "tiles-");
    web = readWebSettings(o, "tiles-");
    webDir = prepareWebFolder(o.str("tiles"));
  }

  const fs::path scratch =
    fs::temp_directory_path() / ("urbanmesh-tiles-" + std::to_string(::getpid()));
  fs::create_directories(scratch, ec);
  t.scratchDir = scratch.string();
  const bool quiet = o.isSet("quiet");
  t.log = [quiet](const std::string& s)
  {
    if (!quiet)
      std::cout << s << std::endl;
  };
  std::cout << "input: " << input << " (tiled)\n";
  const auto t0 = std::chrono::steady_clock::now();
  um::tiles::TiledPipelineReport r;
  try
  {
    r = um::tiles::runTiledPipeline(input, t);
  }
  catch (const std::exception& e)
  {
    fs::remove_all(scratch, ec);
    throw RunError(e.what());
  }
  fs::remove_all(scratch, ec);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& g = r.split.tiling;
  std::printf("\n== urbanmesh pipeline (tiled) summary ==\n");
  std::printf("tiling: origin %.6f %.6f size %.9g margin %.9g nx %d ny %d\n", g.originX, g.originY,
    g.size, g.margin, g.nx, g.ny);
  std::printf("tiles: %d reconstructed, %d skipped; largest tile %s points of %s\n", r.tilesRun,
    r.tilesSkipped, thousands(r.largestTilePoints).c_str(), thousands(r.split.points).c_str());
  std::printf("faces before: %s\nfaces after:  %s\n%s (target %s)\n",
    thousands(r.croppedFaces).c_str(), thousands(r.finalFaces).c_str(),
    keptLine(r.croppedFaces, r.finalFaces).c_str(), thousands(r.targetFaces).c_str());
  std::printf("seams: %zu vertices welded, %zu gaps closed (%zu triangles), "
              "%zu unmatched seam "
              "faces trimmed, %zu seam boundary edges left\n",
    r.zip.welded, r.zip.loops, r.zip.gapTriangles, r.zip.trimmedFaces, r.zip.seamBoundaryEdges);
  if (r.zip.seamBoundaryEdges > 0 && t.seamWindowReach > 0)
    std::printf("warning: %zu seam boundary edges are left open; tiles this small for the scene "
                "need a wider seam window (--seam-reach %d, or 0 for all seams at once)\n",
      r.zip.seamBoundaryEdges, 2 * t.seamWindowReach);
  std::printf("total %.2f s (%.3g s per million points), peak memory of the "
              "process %.0f MiB\n",
    secs, secs / std::max(1e-9, static_cast<double>(r.split.points) / 1e6),
    um::tiles::peakResidentMiB());
  std::cout << "\nwrote:\n";
  if (merged)
    std::cout << "  " << out << " (merged mesh)\n";
  std::cout << "  " << tileDir << "/tile_<i>_<j>.ply (per-tile meshes)\n";
  if (district)
  {
    std::cout << "\n== 3D Tiles, district (" << webDir << ") ==\n";
    std::vector<StageRecord> records;
    exportDistrict(tileDir, web, webDir, records, quiet);
    printStageTable(records.data(), static_cast<int>(records.size()));
    std::cout << "  " << webDir << "/tileset.json (3D Tiles, district)\n";
  }
  return 0;
}
} // namespace umCli
