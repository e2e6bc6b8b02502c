// The whole tiled pipeline on a synthetic building scan cut into 2 x 2 tiles: the seams close,
// the global face budget is met within 1%, the merged file holds what the report says, and bad
// input leaves no merged file.
#include "umTiledPipeline.h"

#include "umTilesTestScan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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
