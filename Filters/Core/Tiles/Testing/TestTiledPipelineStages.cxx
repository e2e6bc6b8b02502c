// The stages of the tiled pipeline run as another process would run them: the split through
// its bytes, the tiles in reverse order, each result through a TileRun file, the totals summed
// separately. The merged mesh must be the same bytes as runTiledPipeline()'s: the contract the
// MPI driver (vtkUrbanMeshTiledPipeline) relies on for outputs that do not depend on the ranks.
#include "umTiledPipelineStages.h"

#include "umTilesTestScan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace um::tiles;

namespace
{
using umtest::ScratchDir;

std::string bytesOf(const fs::path& path)
{
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

} // namespace

TEST(TiledPipelineStages, TilesInAnyOrderThroughFilesGiveTheSerialBytes)
{
  ScratchDir dir("um_tiled_stages");
  const std::string scan = umtest::writeBuildingScan(dir.path);
  fs::create_directories(dir.path / "serial");
  fs::create_directories(dir.path / "staged");
  const TiledPipelineReport serial =
    runTiledPipeline(scan, umtest::smallTiledRun(dir.path / "serial", dir.path / "serial.ply"));
  ASSERT_EQ(serial.split.tiling.count(), 4);

  TiledPipelineOptions o = umtest::smallTiledRun(dir.path / "staged", dir.path / "staged.ply");
  const SplitResult made = splitIntoTiles(scan, o.scratchDir, o.tiling);
  const TiledPlan plan = planTiles(deserializeSplit(serializeSplit(made)), o);
  EXPECT_EQ(plan.split.files, made.files);
  EXPECT_EQ(plan.split.pointsInCore, made.pointsInCore);
  const int count = plan.split.tiling.count();
  TileTotals totals;
  for (int k = count - 1; k >= 0; --k)
  {
    const TileRun run = runTile(plan, k, o);
    writeTileRun(o.scratchDir + "/run_" + std::to_string(k), run);
    if (run.status == TileRun::Run)
    {
      totals.croppedFaces += run.croppedFaces;
      totals.tileFaces += run.tileFaces;
      totals.interiorFaces += run.interiorFaces;
      ++totals.tilesRun;
    }
    else
      ++totals.tilesSkipped;
  }
  std::vector<std::string> runs(count);
  for (int k = 0; k < count; ++k)
    runs[k] = o.scratchDir + "/run_" + std::to_string(k);
  TiledPipelineReport staged;
  finishTiledPipeline(plan, runs, totals, o, staged);
  for (int k = 0; k < count; ++k)
    EXPECT_FALSE(fs::exists(runs[k])) << "the seam pass leaves no tile result behind";

  EXPECT_EQ(staged.targetFaces, serial.targetFaces);
  EXPECT_EQ(staged.finalFaces, serial.finalFaces);
  EXPECT_EQ(staged.zip.seamBoundaryEdges, 0u);
  const std::string a = bytesOf(dir.path / "serial.ply"), b = bytesOf(dir.path / "staged.ply");
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the staged merged mesh differs from the serial one";
}

TEST(TiledPipelineStages, DamagedTileResultsAndSplitsAreRejected)
{
  ScratchDir dir("um_tiled_stages_bad");
  TileRun run;
  run.status = TileRun::Run;
  run.seam.mesh.points = { um::Vec3(0, 0, 0), um::Vec3(1, 0, 0), um::Vec3(0, 1, 0) };
  run.seam.mesh.triangles = { { 0, 1, 2 } };
  run.seam.locked = run.seam.feature = { 0, 0, 0 };
  const std::string path = (dir.path / "run").string();
  writeTileRun(path, run);
  EXPECT_EQ(readTileRun(path).seam.mesh.triangles.size(), 1u);
  const std::string bytes = bytesOf(path);
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() - 9);
  EXPECT_THROW(readTileRun(path), um::Error);
  run.seam.mesh.triangles = { { 0, 1, 3 } };
  writeTileRun(path, run);
  EXPECT_THROW(readTileRun(path), um::Error);
  EXPECT_THROW(readTileRun((dir.path / "none").string()), um::Error);

  SplitResult split;
  split.tiling.nx = 2;
  split.pointsInTile = split.pointsInCore = { 1, 2 };
  split.files = { "a", "b" };
  const std::string s = serializeSplit(split);
  EXPECT_EQ(deserializeSplit(s).files, split.files);
  EXPECT_THROW(deserializeSplit(s.substr(0, s.size() - 1)), um::Error);
  EXPECT_THROW(deserializeSplit("nonsense"), um::Error);
}

TEST(TiledPipelineStages, AssignTilesBalancesPointsAndDependsOnlyOnTheSplit)
{
  SplitResult split;
  split.tiling.nx = 3;
  split.tiling.ny = 2;
  split.pointsInTile = { 10, 90, 40, 40, 0, 20 };
  const std::vector<int> one = assignTiles(split, 1);
  EXPECT_EQ(one, std::vector<int>(6, 0));
  // By hand: tile 1 (90) -> 0; 2 (40) -> 1; 3 (40) -> 1; 5 (20) -> 1 (80 < 90); 0 (10) -> 0;
  // 4 (0) -> 0 (100 = 100: the lower process).
  const std::vector<int> two = assignTiles(split, 2);
  EXPECT_EQ(two, (std::vector<int>{ 0, 0, 1, 1, 0, 1 }));
  std::int64_t load[2] = { 0, 0 };
  for (int k = 0; k < 6; ++k)
    load[two[k]] += split.pointsInTile[k];
  EXPECT_EQ(load[0], 100);
  EXPECT_EQ(load[1], 100);
  EXPECT_EQ(assignTiles(split, 2), two);
  const std::vector<int> many = assignTiles(split, 8);
  for (int p : many)
    EXPECT_TRUE(p >= 0 && p < 8);
}

TEST(TiledPipelineStages, SeamWindowsPreparedByAnyProcessesGiveTheSameBytes)
{
  ScratchDir dir("um_tiled_seam_share");
  const std::string scan = umtest::writeBuildingScan(dir.path);
  const fs::path scratch = dir.path / "scratch", saved = dir.path / "saved";
  fs::create_directories(scratch);
  TiledPipelineOptions o = umtest::smallTiledRun(scratch, dir.path / "unused.ply");
  o.seamWindowReach = 1; // windows that read different tiles, rows of tiles dropped between
  const TiledPlan plan = planTiles(splitIntoTiles(scan, o.scratchDir, o.tiling), o);
  const int count = plan.split.tiling.count();
  ASSERT_EQ(count, 4);
  TileTotals totals;
  std::vector<std::string> runs(count);
  for (int k = 0; k < count; ++k)
  {
    const TileRun run = runTile(plan, k, o);
    runs[k] = o.scratchDir + "/run_" + std::to_string(k);
    writeTileRun(runs[k], run);
    ASSERT_EQ(run.status, TileRun::Run);
    totals.croppedFaces += run.croppedFaces;
    totals.tileFaces += run.tileFaces;
    totals.interiorFaces += run.interiorFaces;
    ++totals.tilesRun;
  }
  fs::copy(scratch, saved, fs::copy_options::recursive);

  // The seam pass on a fresh copy of the tile results; owner empty: one process, no files.
  auto seamPass =
    [&](const std::vector<int>& owner, const std::vector<int>& order, const std::string& name)
  {
    fs::remove_all(scratch);
    fs::copy(saved, scratch, fs::copy_options::recursive);
    o.merged = (dir.path / name).string();
    int waits = 0;
    TiledPipelineReport r;
    finishTiledPipeline(plan, runs, totals, o, r, owner,
      [&]()
      {
        ++waits;
        for (int p : order) // the other processes, while process 0 did its first windows
          prepareSeamWindows(plan, runs, o, owner, p);
      });
    EXPECT_EQ(waits, order.empty() ? 0 : 1);
    for (const auto& e : fs::directory_iterator(scratch))
      EXPECT_NE(e.path().extension(), ".prep") << "a prepared window was left behind";
    EXPECT_EQ(r.seamWindows, 9);
    return bytesOf(o.merged);
  };
  const std::string one = seamPass({}, {}, "one.ply");
  ASSERT_FALSE(one.empty());

  const std::vector<int> two = assignSeamWindows(plan, o, 2);
  ASSERT_EQ(two.size(), 9u);
  EXPECT_EQ(assignSeamWindows(plan, o, 1), std::vector<int>(9, 0));
  EXPECT_TRUE(std::is_sorted(two.begin(), two.end())) << "runs of windows in row order";
  EXPECT_EQ(two.front(), 0);
  EXPECT_EQ(two.back(), 1);
  EXPECT_TRUE(seamPass(two, { 1 }, "two.ply") == one) << "2 processes differ from 1";

  // Any spread gives the same bytes: every third window to each of three processes.
  std::vector<int> three(9);
  for (int w = 0; w < 9; ++w)
    three[w] = w % 3;
  EXPECT_TRUE(seamPass(three, { 2, 1 }, "three.ply") == one) << "3 processes differ from 1";

  // A prepared window missing (its process failed) is an error, not a silent hole.
  fs::remove_all(scratch);
  fs::copy(saved, scratch, fs::copy_options::recursive);
  TiledPipelineReport r;
  EXPECT_THROW(finishTiledPipeline(plan, runs, totals, o, r, two), um::Error);
}
