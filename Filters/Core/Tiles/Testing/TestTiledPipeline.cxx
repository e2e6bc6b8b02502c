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
#include <limits>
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

namespace
{
// A rolling terrain of 13.5 x 10 m at UTM-size coordinates (x y z nx ny nz text), 0.1 m apart.
std::string writeTerrainScan(const fs::path& dir)
{
  const std::string path = (dir / "terrain.xyz").string();
  std::ofstream f(path);
  f.precision(12);
  for (int i = 0; i < 135; ++i)
    for (int j = 0; j < 100; ++j)
    {
      const double x = 0.1 * i + 0.013 * ((i * 7 + j * 3) % 5), y = 0.1 * j + 0.011 * ((i + j) % 4);
      const double z = 2 + 0.5 * std::sin(0.6 * x) * std::cos(0.5 * y);
      um::Vec3 n(-0.3 * std::cos(0.6 * x) * std::cos(0.5 * y),
        0.25 * std::sin(0.6 * x) * std::sin(0.5 * y), 1);
      n.normalize();
      f << x + 85000.3 << " " << y + 445000.2 << " " << z << " " << n.x() << " " << n.y() << " "
        << n.z() << "\n";
    }
  return path;
}

// The terrain in 4 x 3 tiles of 3.5 m with 1 m margins, depth 6, trimmed at 1 m.
TiledPipelineOptions terrainRun(const fs::path& dir)
{
  TiledPipelineOptions o = smallRun(dir);
  o.tiling.tileSize = 3.5;
  o.tiling.margin = 1;
  o.poisson.depth = 6;
  o.trimDistance = 1;
  return o;
}

struct MeshFigures
{
  std::size_t faces = 0, boundary = 0, seamBoundary = 0, nonManifold = 0, duplicates = 0;
};

MeshFigures figuresOf(const um::TriangleMesh& m, const Tiling& t)
{
  MeshFigures r;
  r.faces = m.triangles.size();
  std::map<std::pair<std::int32_t, std::int32_t>, int> uses;
  for (const um::Tri& f : m.triangles)
    for (int q = 0; q < 3; ++q)
    {
      const std::int32_t a = f[q], b = f[(q + 1) % 3];
      ++uses[{ std::min(a, b), std::max(a, b) }];
    }
  for (const auto& kv : uses)
  {
    r.boundary += kv.second == 1;
    r.nonManifold += kv.second > 2;
  }
  r.seamBoundary = countSeamBoundaryEdges(m, t);
  std::set<std::array<double, 3>> positions;
  for (const um::Vec3& p : m.points)
    positions.insert({ p.x(), p.y(), p.z() });
  r.duplicates = m.points.size() - positions.size();
  return r;
}
} // namespace

// The seam pass window by window (a tile shifted by half around each tile corner, reading the
// tiles within seamWindowReach of it) against one window over the whole scene (reach 0, the
// bands of every tile at once): on 4 x 3 tiles of a terrain the windows must close the same
// seams (no crack at a window border: the same count of boundary edges, all at the scene's own
// border and trimmed edges, locked; no duplicate vertex, no non-manifold edge), meet the budget,
// and each read a part of the bands only.
TEST(TiledPipeline, SeamWindowsOneAfterAnotherCloseTheSeamsAsOneWindowDoes)
{
  ScratchDir dir("um_tiled_pipeline_windows");
  const std::string scan = writeTerrainScan(dir.path);
  TiledPipelineOptions o = terrainRun(dir.path);
  o.seamWindowReach = 0;
  // The scene's and the trim's own borders stay as they are in both runs, so any boundary edge
  // more in the windowed run is a crack (the two seam passes decimate the band differently, and
  // with the band at full resolution they shortened those borders differently: 389 / 392 edges).
  o.decimate.lockBoundary = true;
  const TiledPipelineReport whole = runTiledPipeline(scan, o);
  const Tiling& t = whole.split.tiling;
  ASSERT_EQ(t.nx, 4);
  ASSERT_EQ(t.ny, 3);
  EXPECT_EQ(whole.seamWindows, 1);
  const MeshFigures one = figuresOf(readPly(o.merged), t);

  o.seamWindowReach = 1;
  o.tileDir = (dir.path / "tiles").string();
  fs::create_directories(o.tileDir);
  const TiledPipelineReport r = runTiledPipeline(scan, o);
  EXPECT_EQ(r.seamWindows, (t.nx + 1) * (t.ny + 1));
  EXPECT_EQ(r.zip.seamBoundaryEdges, 0u);
  EXPECT_EQ(r.targetFaces, whole.targetFaces);
  EXPECT_LE(std::abs(static_cast<double>(r.finalFaces - r.targetFaces)), 0.01 * r.targetFaces);
  EXPECT_LT(r.bandFacesAfter, r.bandFacesBefore); // the seam pass did decimate
  // The working set of a window is set by the tiles around its corner, not by the scene.
  EXPECT_LT(2 * r.largestWindowFaces, whole.largestWindowFaces);

  const um::TriangleMesh m = readPly(o.merged);
  EXPECT_EQ(static_cast<std::int64_t>(m.triangles.size()), r.finalFaces);
  EXPECT_EQ(static_cast<std::int64_t>(m.points.size()), r.finalVertices);
  const MeshFigures w = figuresOf(m, t);
  EXPECT_EQ(w.seamBoundary, 0u);
  EXPECT_EQ(w.nonManifold, 0u);
  EXPECT_EQ(w.duplicates, 0u);
  EXPECT_EQ(w.boundary, one.boundary) << "a crack where two windows meet";
  EXPECT_EQ(one.seamBoundary + one.nonManifold + one.duplicates, 0u);
  // Every face is in exactly one per-tile mesh.
  std::int64_t perTile = 0;
  for (const auto& e : fs::directory_iterator(o.tileDir))
    perTile += static_cast<std::int64_t>(readPly(e.path().string()).triangles.size());
  EXPECT_EQ(perTile, r.finalFaces);
}

// The seams must not stay denser than the rest after the seam pass. On a terrain of even
// density cut into 4 x 3 tiles and decimated to 10%, the output vertices within 0.3 m of an
// interior seam plane are compared with those in a strip as wide beyond the band, and those
// exactly on a seam plane are counted. With the band decimated in the tiles too, around their
// locked seam vertices (decimateBandOnce = false, the default), 845 of 2,295 vertices lay on
// a seam plane and the strip at the seams held 5.6 times the vertices of the other; with
// decimateBandOnce 40 of 2,312 and 2.1 times (the zip's gap triangles stay at the seam).
TEST(TiledPipeline, SeamsAreNotDenserThanTheRestAfterTheSeamPass)
{
  ScratchDir dir("um_tiled_pipeline_density");
  const std::string scan = writeTerrainScan(dir.path);
  TiledPipelineOptions o = terrainRun(dir.path);
  o.keep = 0.1;
  o.decimateBandOnce = true;
  const TiledPipelineReport r = runTiledPipeline(scan, o);
  EXPECT_EQ(r.zip.seamBoundaryEdges, 0u);
  EXPECT_LE(std::abs(static_cast<double>(r.finalFaces - r.targetFaces)), 0.01 * r.targetFaces);
  const Tiling& t = r.split.tiling;
  ASSERT_EQ(t.nx, 4);
  ASSERT_EQ(t.ny, 3);
  const um::TriangleMesh m = readPly(o.merged);
  const MeshFigures f = figuresOf(m, t);
  EXPECT_EQ(f.seamBoundary + f.nonManifold + f.duplicates, 0u);
  const double w = 0.3, from = r.bandWidth + 0.05;
  ASSERT_LT(from + w, 0.5 * t.size);
  std::size_t onPlane = 0, nearSeam = 0, beyondBand = 0;
  for (const um::Vec3& p : m.points)
  {
    double ds = std::numeric_limits<double>::infinity();
    for (int i = 1; i < t.nx; ++i)
      ds = std::min(ds, std::abs(p.x() - t.planeX(i)));
    for (int j = 1; j < t.ny; ++j)
      ds = std::min(ds, std::abs(p.y() - t.planeY(j)));
    onPlane += ds == 0;
    nearSeam += ds < w;
    beyondBand += ds >= from && ds < from + w;
  }
  // Both strips run along every interior seam plane; their areas differ at the corners only.
  EXPECT_LT(onPlane, m.points.size() / 20) << "the seam vertices stayed";
  EXPECT_GT(beyondBand, 0u);
  EXPECT_LT(nearSeam, 3 * beyondBand) << "the seams are denser than the rest";
}
