// The whole tiled pipeline on a synthetic building scan cut into 2 x 2 tiles: the seams close,
// the global face budget is met within 1%, the merged file holds what the report says, and bad
// input leaves no merged file.
#include "umTiledPipeline.h"

#include "umTileMeshIO.h"
#include "umTilesTestScan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace um::tiles;

namespace
{
using umtest::ScratchDir;

TiledPipelineOptions smallRun(const fs::path& dir)
{
  return umtest::smallTiledRun(dir, dir / "merged.ply");
}
} // namespace

TEST(TiledPipeline, SyntheticBuildingInFourTilesMeetsTheBudgetWithClosedSeams)
{
  ScratchDir dir("um_tiled_pipeline");
  const std::string scan = umtest::writeBuildingScan(dir.path);
  const TiledPipelineOptions o = smallRun(dir.path);
  const TiledPipelineReport r = runTiledPipeline(scan, o);
  EXPECT_EQ(r.split.tiling.nx, 2);
  EXPECT_EQ(r.split.tiling.ny, 2);
  EXPECT_EQ(r.tilesRun, 4);
  EXPECT_GT(r.zip.seamVertices, 0u);
  EXPECT_EQ(r.zip.seamBoundaryEdges, 0u);
  EXPECT_EQ(r.targetFaces, std::llround(0.2 * static_cast<double>(r.croppedFaces)));
  EXPECT_LE(std::abs(static_cast<double>(r.finalFaces - r.targetFaces)), 0.01 * r.targetFaces);
  // The merged file's header agrees with the report (and the per-tile scratch is gone).
  std::ifstream f(o.merged, std::ios::binary);
  ASSERT_TRUE(f.good());
  std::string line, header;
  while (std::getline(f, line) && line != "end_header")
    header += line + "\n";
  EXPECT_NE(
    header.find("element vertex " + std::to_string(r.finalVertices) + "\n"), std::string::npos);
  EXPECT_NE(header.find("element face " + std::to_string(r.finalFaces) + "\n"), std::string::npos);
  const auto bytes = fs::file_size(o.merged);
  EXPECT_EQ(bytes,
    header.size() + std::string("end_header\n").size() + 24 * r.finalVertices + 13 * r.finalFaces);
  for (const auto& e : fs::directory_iterator(dir.path))
    EXPECT_EQ(e.path().extension() == ".bin" || e.path().extension() == ".piece", false)
      << e.path();
}

TEST(TiledPipeline, BadInputLeavesNoMergedMesh)
{
  ScratchDir dir("um_tiled_pipeline_bad");
  TiledPipelineOptions o = smallRun(dir.path);
  EXPECT_THROW(runTiledPipeline((dir.path / "missing.ply").string(), o), um::Error);
  // A handful of points: every tile is skipped, an error, nothing written.
  const std::string few = (dir.path / "few.xyz").string();
  {
    std::ofstream f(few);
    for (int i = 0; i < 20; ++i)
      f << 85000 + 0.7 * i << " " << 445000 + 0.3 * i << " 1 0 0 1\n";
  }
  EXPECT_THROW(runTiledPipeline(few, o), um::Error);
  EXPECT_FALSE(fs::exists(o.merged));
  EXPECT_FALSE(fs::exists(o.merged + ".part"));
}

// The seam pass goes window by window (a tile shifted by half around each tile corner): with
// 4 x 3 tiles of 3.5 m the window borders cut every seam of the building, so a window that
// zipped or decimated its border differently from its neighbour leaves a crack, a non-manifold
// edge or a duplicate vertex there. Each window reads only the bands near its corner.
TEST(TiledPipeline, SeamWindowsOneAfterAnotherCloseTheSeamsWithinTheBudget)
{
  ScratchDir dir("um_tiled_pipeline_windows");
  const std::string scan = umtest::writeBuildingScan(dir.path);
  TiledPipelineOptions o = smallRun(dir.path);
  o.tiling.tileSize = 3.5;
  o.tiling.margin = 1;
  o.poisson.depth = 6;
  o.tileDir = (dir.path / "tiles").string();
  fs::create_directories(o.tileDir);
  const TiledPipelineReport r = runTiledPipeline(scan, o);
  const Tiling& t = r.split.tiling;
  ASSERT_GE(t.nx, 4);
  ASSERT_GE(t.ny, 3);
  EXPECT_EQ(r.seamWindows, (t.nx + 1) * (t.ny + 1));
  EXPECT_EQ(r.zip.seamBoundaryEdges, 0u);
  EXPECT_LE(std::abs(static_cast<double>(r.finalFaces - r.targetFaces)), 0.01 * r.targetFaces);
  // The seam pass did decimate: the bands end smaller than the zip left them.
  EXPECT_LT(r.bandFacesAfter, r.bandFacesBefore);
  // The working set of a window is set by the tiles around its corner, not by the scene.
  EXPECT_LT(r.largestWindowFaces, (r.tileFaces - r.interiorFaces) / 2);

  // The merged file itself, independently of the report.
  const um::TriangleMesh m = readPly(o.merged);
  EXPECT_EQ(static_cast<std::int64_t>(m.triangles.size()), r.finalFaces);
  EXPECT_EQ(static_cast<std::int64_t>(m.points.size()), r.finalVertices);
  EXPECT_EQ(countSeamBoundaryEdges(m, t), 0u);
  std::map<std::pair<std::int32_t, std::int32_t>, int> uses;
  std::vector<char> used(m.points.size(), 0);
  for (const um::Tri& f : m.triangles)
    for (int q = 0; q < 3; ++q)
    {
      used[f[q]] = 1;
      const std::int32_t a = f[q], b = f[(q + 1) % 3];
      ++uses[{ std::min(a, b), std::max(a, b) }];
    }
  int nonManifold = 0;
  for (const auto& kv : uses)
    nonManifold += kv.second > 2;
  EXPECT_EQ(nonManifold, 0);
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << "unused vertices";
  std::set<std::array<double, 3>> positions;
  for (const um::Vec3& p : m.points)
    positions.insert({ p.x(), p.y(), p.z() });
  EXPECT_EQ(positions.size(), m.points.size()) << "duplicate vertices";
  // Every face is in exactly one per-tile mesh.
  std::int64_t perTile = 0;
  for (const auto& e : fs::directory_iterator(o.tileDir))
    perTile += static_cast<std::int64_t>(readPly(e.path().string()).triangles.size());
  EXPECT_EQ(perTile, r.finalFaces);
}
