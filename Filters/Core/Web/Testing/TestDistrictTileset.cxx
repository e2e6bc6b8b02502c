// The district quadtree on a synthetic 3 x 2 grid of height-field tiles at RD-size coordinates:
// structure (children inside their parents' boxes), monotone errors, faces shrinking upwards,
// closed seams, every content file read back; the per-tile PLY reader.
#include "umDistrictTileset.h"
#include "umGlbReader.h"

#include <nlohmann/json.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace
{
namespace fs = std::filesystem;
using um::Vec3;

const double kTile = 10, kOffsetX = 85000, kOffsetY = 446000;
const int kCells = 24;

double height(double x, double y)
{
  // Smooth ground plus a block: ridges the decimator has to keep.
  double z = 1.5 * std::sin(0.35 * x) * std::cos(0.25 * y);
  if (x > 6 && x < 13 && y > 4 && y < 15)
    z += 4;
  return z;
}

/// Tile (i, j): a kCells x kCells height field; neighbours compute the same seam vertices.
um::DistrictLeaf tile(int i, int j)
{
  um::DistrictLeaf l;
  l.i = i;
  l.j = j;
  const double step = kTile / kCells;
  for (int b = 0; b <= kCells; ++b)
    for (int a = 0; a <= kCells; ++a)
    {
      const double x = i * kTile + a * step, y = j * kTile + b * step;
      l.mesh.points.emplace_back(x + kOffsetX, y + kOffsetY, height(x, y));
    }
  const auto id = [](int a, int b) { return b * (kCells + 1) + a; };
  for (int b = 0; b < kCells; ++b)
    for (int a = 0; a < kCells; ++a)
    {
      l.mesh.triangles.push_back({ id(a, b), id(a + 1, b), id(a + 1, b + 1) });
      l.mesh.triangles.push_back({ id(a, b), id(a + 1, b + 1), id(a, b + 1) });
    }
  return l;
}

std::vector<um::DistrictLeaf> grid(int nx, int ny)
{
  std::vector<um::DistrictLeaf> leaves;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      leaves.push_back(tile(i, j));
  return leaves;
}

std::string scratch(const std::string& name)
{
  const fs::path p = fs::temp_directory_path() / ("um_district_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

bool inside(const nlohmann::json& child, const nlohmann::json& parent)
{
  const auto c = child["boundingVolume"]["box"], p = parent["boundingVolume"]["box"];
  for (int k = 0; k < 3; ++k)
  {
    const double ch = std::abs(c[3 + 4 * k].get<double>()),
                 ph = std::abs(p[3 + 4 * k].get<double>());
    if (c[k].get<double>() - ch < p[k].get<double>() - ph - 1e-9 ||
      c[k].get<double>() + ch > p[k].get<double>() + ph + 1e-9)
      return false;
  }
  return true;
}

/// Boundary edges (one face) of a mesh whose both ends lie strictly inside [x0,x1] x [y0,y1].
std::size_t innerBoundaryEdges(
  const um::glbread::ReadGlb& g, double x0, double x1, double y0, double y1, double margin)
{
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t f = 0; f + 2 < g.indices.size(); f += 3)
    for (int k = 0; k < 3; ++k)
    {
      std::uint32_t a = g.indices[f + k], b = g.indices[f + (k + 1) % 3];
      edges[{ std::min(a, b), std::max(a, b) }]++;
    }
  const auto in = [&](const Vec3& p)
  {
    return p.x() > x0 + margin && p.x() < x1 - margin && p.y() > y0 + margin && p.y() < y1 - margin;
  };
  std::size_t n = 0;
  for (const auto& e : edges)
    if (e.second == 1 && in(g.points[e.first.first]) && in(g.points[e.first.second]))
      ++n;
  return n;
}

TEST(DistrictTileset, QuadtreeOfAGrid)
{
  const std::string dir = scratch("grid");
  const std::vector<um::DistrictLeaf> leaves = grid(3, 2);
  um::DistrictOptions o;
  o.threads = 2;
  const um::DistrictResult r = um::buildDistrictTileset(leaves, o, dir);
  // 3 x 2 leaves -> 2 x 1 parents -> 1 root.
  EXPECT_EQ(r.levels, 3);
  ASSERT_EQ(r.nodes.size(), 6u + 2u + 1u);
  EXPECT_NEAR(r.origin.x(), kOffsetX + 15, 1e-9);

  std::ifstream f(dir + "/tileset.json");
  const nlohmann::json doc = nlohmann::json::parse(f);
  EXPECT_EQ(doc["asset"]["version"], "1.1");
  EXPECT_EQ(doc["root"]["refine"], "REPLACE");
  ASSERT_TRUE(doc["root"].contains("transform"));
  EXPECT_NEAR(doc["root"]["transform"][12].get<double>(), r.origin.x(), 1e-9);
  EXPECT_GE(doc["geometricError"].get<double>(), doc["root"]["geometricError"].get<double>());

  // Walk the tree: boxes nest, errors do not grow downwards, faces grow downwards, contents read
  // back with the written counts and lie inside their boxes.
  std::map<std::string, std::size_t> faces;
  for (const um::DistrictNode& n : r.nodes)
    faces[n.uri] = n.faces;
  std::size_t tiles = 0, leafCount = 0;
  std::function<std::size_t(const nlohmann::json&, int)> walk = [&](const nlohmann::json& t,
                                                                  int depth) -> std::size_t
  {
    ++tiles;
    const std::string uri = t["content"]["uri"];
    EXPECT_TRUE(fs::exists(dir + "/" + uri)) << uri;
    const um::glbread::ReadGlb g = um::glbread::readGlbFile(dir + "/" + uri);
    EXPECT_EQ(g.indices.size(), 3 * faces[uri]) << uri;
    const auto box = t["boundingVolume"]["box"];
    for (const Vec3& p : g.points)
      for (int k = 0; k < 3; ++k)
        EXPECT_LE(
          std::abs(p[k] - box[k].get<double>()), std::abs(box[3 + 4 * k].get<double>()) + 1e-4)
          << uri;
    std::size_t childFaces = 0;
    if (!t.contains("children"))
    {
      ++leafCount;
      EXPECT_EQ(depth, 2) << uri; // every leaf at the same depth
      EXPECT_EQ(t["geometricError"].get<double>(), 0.0);
      return faces[uri];
    }
    for (const auto& c : t["children"])
    {
      EXPECT_TRUE(inside(c, t)) << c["content"]["uri"] << " outside " << uri;
      EXPECT_LE(c["geometricError"].get<double>(), t["geometricError"].get<double>());
      childFaces += walk(c, depth + 1);
    }
    EXPECT_GT(t["geometricError"].get<double>(), 0.0) << uri;
    // A quarter of the children's faces (the locked seams may keep a few more).
    EXPECT_LT(faces[uri], childFaces / 2) << uri;
    EXPECT_GE(faces[uri], childFaces / 5) << uri;
    return faces[uri];
  };
  walk(doc["root"], 0);
  EXPECT_EQ(tiles, 9u);
  EXPECT_EQ(leafCount, 6u);

  // Seams are welded: no parent has an open edge inside its cell; the two level-1 parents share
  // every vertex on their common border x = 20 (no crack between them when both are drawn).
  const auto node = [&](int level, int i, int j)
  {
    return um::glbread::readGlbFile(dir + "/t" + std::to_string(level) + "_" + std::to_string(i) +
      "_" + std::to_string(j) + ".glb");
  };
  const double margin = 1e-3;
  const auto west = node(1, 0, 0), east = node(1, 1, 0), root = node(2, 0, 0);
  EXPECT_EQ(innerBoundaryEdges(west, -15, 5, -10, 10, margin), 0u);
  EXPECT_EQ(innerBoundaryEdges(east, 5, 15, -10, 10, margin), 0u);
  EXPECT_EQ(innerBoundaryEdges(root, -15, 15, -10, 10, margin), 0u);
  std::set<std::pair<long, long>> westSeam, eastSeam;
  const auto seamOf = [](const um::glbread::ReadGlb& g, std::set<std::pair<long, long>>& out)
  {
    for (const Vec3& p : g.points)
      if (std::abs(p.x() - 5) < 1e-4)
        out.insert({ std::lround(p.y() * 1e3), std::lround(p.z() * 1e3) });
  };
  seamOf(west, westSeam);
  seamOf(east, eastSeam);
  EXPECT_GE(westSeam.size(), static_cast<std::size_t>(2 * kCells));
  EXPECT_EQ(westSeam, eastSeam);

  // The measured errors are real distances: the root is further from the leaves than a parent.
  double parentMax = 0;
  for (const um::DistrictNode& n : r.nodes)
    if (n.level == 1)
      parentMax = std::max(parentMax, n.geometricError);
  EXPECT_GE(r.nodes.back().geometricError, parentMax);
  EXPECT_LT(r.nodes.back().geometricError, 4.0); // below the block's height
  fs::remove_all(dir);
}

TEST(DistrictTileset, FreeSeamsAreDecimatedOnBothSides)
{
  // Without the locks each level-1 parent simplifies its side of x = 5 on its own: fewer seam
  // vertices than the leaves had, and the two sides no longer match.
  const std::string dir = scratch("free");
  um::DistrictOptions o;
  o.lockSeams = false;
  um::buildDistrictTileset(grid(3, 2), o, dir);
  std::set<std::pair<long, long>> west, east;
  for (const auto& [file, out] : { std::make_pair(std::string("/t1_0_0.glb"), &west),
         std::make_pair(std::string("/t1_1_0.glb"), &east) })
    for (const Vec3& p : um::glbread::readGlbFile(dir + file).points)
      if (std::abs(p.x() - 5) < 1e-4)
        out->insert({ std::lround(p.y() * 1e3), std::lround(p.z() * 1e3) });
  EXPECT_LT(west.size(), static_cast<std::size_t>(2 * kCells + 1));
  EXPECT_NE(west, east);
  fs::remove_all(dir);
}

TEST(DistrictTileset, DropPiecesLeavesSmallPiecesOutOfParents)
{
  // A 0.1 m closed tetrahedron floating 20 m above leaf (0, 0): the decimator keeps it (topology
  // is preserved) unless dropPieces leaves it out of the parent; the leaf always keeps it.
  std::vector<um::DistrictLeaf> leaves = grid(2, 1);
  um::TriangleMesh& m = leaves[0].mesh;
  const auto base = static_cast<std::int32_t>(m.points.size());
  for (const Vec3& d : { Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, 0.1, 0), Vec3(0, 0, 0.1) })
    m.points.push_back(Vec3(kOffsetX + 5, kOffsetY + 5, 20) + d);
  for (const um::Tri& t :
    { um::Tri{ 0, 2, 1 }, um::Tri{ 0, 1, 3 }, um::Tri{ 1, 2, 3 }, um::Tri{ 0, 3, 2 } })
    m.triangles.push_back({ base + t[0], base + t[1], base + t[2] });
  const auto floating = [](const std::string& file)
  {
    std::size_t n = 0;
    for (const Vec3& p : um::glbread::readGlbFile(file).points)
      n += std::abs(p.z() - 20) < 1 ? 1 : 0;
    return n;
  };
  for (const double drop : { 0.0, 2.0 })
  {
    const std::string dir = scratch("drop");
    um::DistrictOptions o;
    o.origin = Vec3(kOffsetX, kOffsetY, 0);
    o.dropPieces = drop;
    const um::DistrictResult r = um::buildDistrictTileset(leaves, o, dir);
    EXPECT_EQ(floating(dir + "/t0_0_0.glb"), 4u);
    EXPECT_EQ(floating(dir + "/t1_0_0.glb"), drop > 0 ? 0u : 4u) << "dropPieces " << drop;
    // The error measured from the leaves sees the missing piece (about 14.5 m to the ground).
    if (drop > 0)
      EXPECT_GT(r.nodes.back().measuredError, 10.0);
    else
      EXPECT_LT(r.nodes.back().measuredError, 4.0);
    fs::remove_all(dir);
  }
}

TEST(DistrictTileset, StalledParentsAreRetried)
{
  // 400 closed 5 cm tetrahedra 0.5 m above each tile (leaves, fragments): with the topology rule
  // each keeps its 4 faces, more than a quarter of the children's faces, so the parent stalls
  // with its ground decimated as far as it goes; relaxed, the tetrahedra may vanish and the
  // ground keeps the budget.
  std::vector<um::DistrictLeaf> leaves = grid(2, 1);
  for (um::DistrictLeaf& l : leaves)
    for (int k = 0; k < 400; ++k)
    {
      const double x = l.i * kTile + 0.25 + 0.45 * (k % 20), y = 0.25 + 0.45 * (k / 20);
      const Vec3 at(x + kOffsetX, y + kOffsetY, height(x, y) + 0.5);
      const auto base = static_cast<std::int32_t>(l.mesh.points.size());
      for (const Vec3& d : { Vec3(0, 0, 0), Vec3(0.05, 0, 0), Vec3(0, 0.05, 0), Vec3(0, 0, 0.05) })
        l.mesh.points.push_back(at + d);
      for (const um::Tri& t :
        { um::Tri{ 0, 2, 1 }, um::Tri{ 0, 1, 3 }, um::Tri{ 1, 2, 3 }, um::Tri{ 0, 3, 2 } })
        l.mesh.triangles.push_back({ base + t[0], base + t[1], base + t[2] });
    }
  std::size_t childFaces = 0;
  for (const um::DistrictLeaf& l : leaves)
    childFaces += l.mesh.triangles.size();
  const auto target = static_cast<double>(childFaces) / 4;
  const auto parent = [&](bool relax, double backoff)
  {
    const std::string dir = scratch("relax");
    um::DistrictOptions o;
    o.relaxStalled = relax;
    o.stallBackoff = backoff;
    const um::DistrictNode n = um::buildDistrictTileset(leaves, o, dir).nodes.back();
    fs::remove_all(dir);
    return n;
  };
  const um::DistrictNode stalled = parent(false, 0), relaxed = parent(true, 0),
                         backedOff = parent(false, 1.25), chosen = parent(true, 1.25);
  EXPECT_GT(static_cast<double>(stalled.faces), 1.2 * target);
  EXPECT_LT(static_cast<double>(relaxed.faces), 1.02 * target);
  EXPECT_LE(relaxed.measuredError, stalled.measuredError);
  EXPECT_NEAR(static_cast<double>(backedOff.faces), 1.25 * static_cast<double>(stalled.faces),
    0.02 * static_cast<double>(stalled.faces));
  EXPECT_LE(backedOff.measuredError, stalled.measuredError);
  // Level 1: the leaves' error is 0, so no retry is within the budget: the most accurate wins.
  EXPECT_DOUBLE_EQ(chosen.measuredError, std::min(relaxed.measuredError, backedOff.measuredError));
}

TEST(DistrictTileset, OneTileIsTheRoot)
{
  const std::string dir = scratch("one");
  const um::DistrictResult r = um::buildDistrictTileset({ tile(0, 0) }, um::DistrictOptions(), dir);
  EXPECT_EQ(r.levels, 1);
  ASSERT_EQ(r.nodes.size(), 1u);
  EXPECT_TRUE(r.root.children.empty());
  EXPECT_EQ(r.root.contentUri, "t0_0_0.glb");
  EXPECT_TRUE(fs::exists(dir + "/tileset.json"));
  fs::remove_all(dir);
}

TEST(DistrictTileset, BadInputThrowsAndWritesNoTileset)
{
  const std::string dir = scratch("bad");
  EXPECT_THROW(um::buildDistrictTileset({}, um::DistrictOptions(), dir), um::Error);
  EXPECT_THROW(
    um::buildDistrictTileset({ tile(0, 0), tile(0, 0) }, um::DistrictOptions(), dir), um::Error);
  um::DistrictLeaf empty = tile(1, 0);
  empty.mesh.triangles.clear();
  EXPECT_THROW(
    um::buildDistrictTileset({ tile(0, 0), empty }, um::DistrictOptions(), dir), um::Error);
  EXPECT_FALSE(fs::exists(dir + "/tileset.json"));
  fs::remove_all(dir);
}

void writeDoublePly(const std::string& path, const um::TriangleMesh& m)
{
  std::ofstream f(path, std::ios::binary);
  f << "ply\nformat binary_little_endian 1.0\nelement vertex " << m.points.size()
    << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\n"
    << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\n"
    << "end_header\n";
  for (const Vec3& p : m.points)
  {
    f.write(reinterpret_cast<const char*>(p.data()), 24);
    f.put(7);
  }
  for (const um::Tri& t : m.triangles)
  {
    f.put(3);
    f.write(reinterpret_cast<const char*>(t.data()), 12);
  }
}

TEST(DistrictTileset, ReadsTilePlysWithDoubleCoordinates)
{
  const std::string dir = scratch("read");
  writeDoublePly(dir + "/tile_1_0.ply", tile(1, 0).mesh);
  writeDoublePly(dir + "/tile_0_0.ply", tile(0, 0).mesh);
  std::ofstream(dir + "/notes.txt") << "not a tile";
  const std::vector<um::DistrictLeaf> leaves = um::readDistrictTiles(dir);
  ASSERT_EQ(leaves.size(), 2u);
  EXPECT_EQ(leaves[0].i, 0);
  EXPECT_EQ(leaves[1].i, 1);
  const um::TriangleMesh expected = tile(1, 0).mesh;
  ASSERT_EQ(leaves[1].mesh.points.size(), expected.points.size());
  EXPECT_EQ(leaves[1].mesh.points[5], expected.points[5]); // bit for bit: doubles kept
  EXPECT_EQ(leaves[1].mesh.triangles, expected.triangles);
  std::ofstream(dir + "/tile_2_0.ply") << "ply\nformat ascii 1.0\nend_header\n";
  EXPECT_THROW(um::readDistrictTiles(dir), um::Error);
  fs::remove_all(dir + "/tile_2_0.ply");
  EXPECT_THROW(um::readDistrictTiles(dir + "/none"), um::Error);
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_THROW(um::readDistrictTiles(dir), um::Error);
  fs::remove_all(dir);
}
} // namespace
