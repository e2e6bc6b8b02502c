// Tiling: which tile cores and margins hold a point, and the streaming split
// into scratch files.
#include "umTileSplit.h"
#include "umTiling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

using namespace um::tiles;

namespace
{
Tiling fourByTwo()
{
  Bounds2 b;
  b.add(0.3, 0.0, 0);
  b.add(99.7, 50.0, 5);
  TilingOptions o;
  o.tileSize = 25;
  o.margin = 2;
  return makeTiling(b, 100, o);
}
} // namespace

TEST(Tiling, GridCoversTheBoundsFromWholeMetres)
{
  const Tiling t = fourByTwo();
  EXPECT_EQ(t.originX, 0.0);
  EXPECT_EQ(t.originY, 0.0);
  EXPECT_EQ(t.nx, 4);
  EXPECT_EQ(t.ny, 2);
  EXPECT_EQ(t.planeX(1), 25.0);
}

TEST(Tiling, PointOnACoreBorderBelongsToOneCoreAndBothMargins)
{
  const Tiling t = fourByTwo();
  EXPECT_EQ(t.coreTile(25.0, 10.0), t.index(1, 0)); // half-open cores
  EXPECT_EQ(t.coreTile(24.999, 10.0), t.index(0, 0));
  std::vector<int> hits;
  t.tilesWithMargin(25.0, 10.0, hits);
  EXPECT_EQ(hits, (std::vector<int>{ t.index(0, 0), t.index(1, 0) }));
  // Exactly on the margin's edge: still in (closed); a hair beyond: not.
  t.tilesWithMargin(27.0, 10.0, hits);
  EXPECT_EQ(hits, (std::vector<int>{ t.index(0, 0), t.index(1, 0) }));
  t.tilesWithMargin(27.001, 10.0, hits);
  EXPECT_EQ(hits, (std::vector<int>{ t.index(1, 0) }));
  // Near a corner: four tiles.
  t.tilesWithMargin(24.0, 26.0, hits);
  EXPECT_EQ(hits.size(), 4u);
  // The scene's maximum is in the last tile, not outside.
  EXPECT_EQ(t.coreTile(100.0, 50.0), t.index(3, 1));
}

TEST(Tiling, SizeFromAPointBudget)
{
  Bounds2 b;
  b.add(1000, 2000, 0);
  b.add(1400, 2400, 0);
  TilingOptions o;
  o.pointsPerTile = 1000000;
  const Tiling t = makeTiling(b, 16000000, o); // 16 tiles of 100 m
  EXPECT_EQ(t.size, 100.0);
  EXPECT_EQ(t.nx, 4);
  EXPECT_EQ(t.ny, 4);
  EXPECT_EQ(t.margin, 4.0); // the default: 10% of the tile, at most 4
  o.tileSize = 30;
  EXPECT_EQ(makeTiling(b, 16000000, o).margin, 3.0);
  o.tileSize = 0;
  o.margin = 200;
  EXPECT_THROW(makeTiling(b, 16000000, o), um::Error);
  EXPECT_THROW(makeTiling(Bounds2(), 10, TilingOptions()), um::Error);
}

TEST(TileSplit, EveryPointGoesToEachTileWhoseMarginHoldsIt)
{
  const auto dir =
    std::filesystem::temp_directory_path() / ("um_tiles_split_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string ply = (dir / "cloud.ply").string();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(85000.0, 85060.0), uy(445000.0, 445030.0);
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 5000; ++i)
    pts.push_back({ ux(rng), uy(rng), 1.0 + i % 7 });
  pts.push_back({ 85020.0, 445010.0, 2 }); // on a core border
  {
    std::ofstream f(ply);
    f << "ply\nformat ascii 1.0\nelement vertex " << pts.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty "
         "float nx\n"
         "property float ny\nproperty float nz\nend_header\n";
    f.precision(17);
    for (const auto& p : pts)
      f << p[0] << " " << p[1] << " " << p[2] << " 0 0 1\n";
  }
  TilingOptions o;
  o.tileSize = 20;
  o.margin = 1.5;
  const SplitResult r = splitIntoTiles(ply, dir.string(), o);
  EXPECT_EQ(r.passes, 2);
  EXPECT_TRUE(r.hasNormals);
  EXPECT_EQ(r.points, static_cast<std::int64_t>(pts.size()));
  EXPECT_EQ(r.tiling.nx, 3);
  EXPECT_EQ(r.tiling.ny, 2);
  std::int64_t core = 0;
  for (std::int64_t c : r.pointsInCore)
    core += c;
  EXPECT_EQ(core, r.points);
  for (int k = 0; k < r.tiling.count(); ++k)
  {
    const int i = k % r.tiling.nx, j = k / r.tiling.nx;
    const double x0 = r.tiling.planeX(i) - o.margin, x1 = r.tiling.planeX(i + 1) + o.margin;
    const double y0 = r.tiling.planeY(j) - o.margin, y1 = r.tiling.planeY(j + 1) + o.margin;
    std::int64_t expected = 0;
    for (const auto& p : pts)
      expected += p[0] >= x0 && p[0] <= x1 && p[1] >= y0 && p[1] <= y1;
    ASSERT_FALSE(r.files[k].empty());
    const std::vector<TilePoint> got = readTileFile(r.files[k]);
    EXPECT_EQ(static_cast<std::int64_t>(got.size()), expected) << "tile " << k;
    EXPECT_EQ(r.pointsInTile[k], expected);
    for (const TilePoint& p : got)
    {
      EXPECT_TRUE(p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1);
      EXPECT_EQ(p.nz, 1.0f);
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(TileSplit, TruncatedAndUnsupportedFilesAreErrors)
{
  const auto dir =
    std::filesystem::temp_directory_path() / ("um_tiles_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string ply = (dir / "trunc.ply").string();
  {
    std::ofstream f(ply, std::ios::binary);
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty "
         "float x\n"
         "property float y\nproperty float z\nend_header\n";
    const float v[6] = { 1, 2, 3, 4, 5, 6 };
    f.write(reinterpret_cast<const char*>(v), sizeof(v));
  }
  TilingOptions o;
  o.tileSize = 10;
  EXPECT_THROW(splitIntoTiles(ply, dir.string(), o), um::Error);
  EXPECT_THROW(splitIntoTiles((dir / "x.stl").string(), dir.string(), o), um::Error);
  EXPECT_THROW(splitIntoTiles((dir / "missing.xyz").string(), dir.string(), o), um::Error);
  std::filesystem::remove_all(dir);
}
