// um::surfaceTopology on meshes with known topology, and what it says about the floor of a
// decimation that keeps the topology.
#include "umDecimate.h"
#include "umDecimateTestUtil.h"
#include "umDecimateTopology.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace
{
// Torus (radii R, r) as an n x m grid wrapped both ways: closed, genus 1.
um::TriangleMesh torus(int n, int m, double R = 2.0, double r = 0.6, um::Vec3 offset = { 0, 0, 0 })
{
  um::TriangleMesh t;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < m; ++j)
    {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      t.points.push_back(offset +
        um::Vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
          r * std::sin(v)));
    }
  }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>((i % n) * m + (j % m)); };
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < m; ++j)
    {
      t.triangles.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      t.triangles.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  return t;
}

// Flat n x n grid of the unit square: a disk.
um::TriangleMesh grid(int n)
{
  um::TriangleMesh g;
  for (int i = 0; i <= n; ++i)
  {
    for (int j = 0; j <= n; ++j)
    {
      g.points.emplace_back(double(i) / n, double(j) / n, 0.0);
    }
  }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      g.triangles.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      g.triangles.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  return g;
}

void append(um::TriangleMesh& to, const um::TriangleMesh& m, const um::Vec3& shift)
{
  const auto base = static_cast<std::int32_t>(to.points.size());
  for (const um::Vec3& p : m.points)
  {
    to.points.push_back(p + shift);
  }
  for (const um::Tri& t : m.triangles)
  {
    to.triangles.push_back({ t[0] + base, t[1] + base, t[2] + base });
  }
}
} // namespace

TEST(DecimateTopology, SphereTorusDiskAndTheirFloors)
{
  const um::SurfaceTopology s = um::surfaceTopology(umtest::icosphere(2));
  EXPECT_EQ(s.components, 1u);
  EXPECT_EQ(s.closedComponents, 1u);
  EXPECT_EQ(s.boundaryLoops, 0u);
  EXPECT_EQ(s.genus, 0);
  EXPECT_EQ(s.minimumFaces, 4u); // tetrahedron
  EXPECT_EQ(s.smallestComponentFaces, 320u);

  const um::SurfaceTopology t = um::surfaceTopology(torus(12, 8));
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.closedComponents, 1u);
  EXPECT_EQ(t.genus, 1);
  EXPECT_EQ(t.minimumFaces, 14u); // Moebius-Kantor / Csaszar torus: 7 vertices, 14 faces

  const um::SurfaceTopology d = um::surfaceTopology(grid(5));
  EXPECT_EQ(d.components, 1u);
  EXPECT_EQ(d.closedComponents, 0u);
  EXPECT_EQ(d.boundaryLoops, 1u);
  EXPECT_EQ(d.genus, 0);
  EXPECT_EQ(d.minimumFaces, 1u);
}

TEST(DecimateTopology, SumsOverComponentsAndIgnoresRepeatedIndices)
{
  um::TriangleMesh m;
  append(m, umtest::icosphere(1), { 0, 0, 0 });
  append(m, torus(10, 6), { 10, 0, 0 });
  append(m, torus(10, 6), { 20, 0, 0 });
  append(m, grid(3), { 0, 10, 0 });
  m.triangles.push_back({ 0, 0, 1 });   // degenerate: ignored
  m.points.emplace_back(100, 100, 100); // unused point: no component
  const um::SurfaceTopology t = um::surfaceTopology(m);
  EXPECT_EQ(t.components, 4u);
  EXPECT_EQ(t.closedComponents, 3u);
  EXPECT_EQ(t.boundaryLoops, 1u);
  EXPECT_EQ(t.genus, 2);
  EXPECT_EQ(t.minimumFaces, 4u + 14u + 14u + 1u);
  EXPECT_EQ(t.smallestComponentFaces, 18u); // the 3 x 3 grid
  EXPECT_EQ(um::surfaceTopology(um::TriangleMesh{}).components, 0u);
}

// A decimation that keeps the topology stops above the floor, with the genus and components
// of the input; without the link condition the handles may close and it goes lower.
TEST(DecimateTopology, DecimationKeepsHandlesAndStopsAboveTheFloor)
{
  um::TriangleMesh m;
  append(m, torus(40, 20), { 0, 0, 0 });
  append(m, torus(40, 20), { 10, 0, 0 });
  append(m, umtest::icosphere(3), { 0, 10, 0 });
  const um::SurfaceTopology in = um::surfaceTopology(m);
  ASSERT_EQ(in.genus, 2);
  ASSERT_EQ(in.components, 3u);
  um::DecimateOptions opt;
  opt.targetFaces = 8;
  const um::DecimateResult r = um::decimate(m, opt);
  EXPECT_TRUE(r.targetNotReached);
  const um::SurfaceTopology out = um::surfaceTopology(r.mesh);
  EXPECT_EQ(out.genus, 2);
  EXPECT_EQ(out.components, 3u);
  EXPECT_GE(r.mesh.triangles.size(), out.minimumFaces);
  EXPECT_EQ(out.minimumFaces, in.minimumFaces);
}

// A sphere cut along a jagged (sawtooth) rim, like the trimmed boundary of an airborne
// reconstruction. The boundary planes of every rim vertex make a rim collapse dear; weighted
// 1000 (the old default) the rim kept its faces and the rest of the surface paid for the whole
// reduction: the default weight (1) must leave the input vertices closer to the output, and
// still keep the rim (a boundary loop, no hole closed).
TEST(DecimateTopology, DefaultBoundaryWeightLetsJaggedRimsShrink)
{
  const um::TriangleMesh sphere = umtest::icosphere(4);
  um::TriangleMesh cut;
  cut.points = sphere.points;
  for (const um::Tri& t : sphere.triangles)
  {
    const um::Vec3 c = (sphere.points[t[0]] + sphere.points[t[1]] + sphere.points[t[2]]) / 3.0;
    const double saw = std::sin(24.0 * std::atan2(c.y(), c.x())) > 0 ? 0.12 : 0.0;
    if (c.z() < 0.3 + saw)
    {
      cut.triangles.push_back(t);
    }
  }
  std::vector<char> used(cut.points.size(), 0);
  for (const um::Tri& t : cut.triangles)
  {
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  auto meanDistance = [&](const um::TriangleMesh& out)
  {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t v = 0; v < cut.points.size(); ++v)
    {
      if (!used[v])
      {
        continue;
      }
      double best = 1e300;
      for (const um::Tri& t : out.triangles)
      {
        best = std::min(best,
          umtest::pointTriangleDist2(
            cut.points[v], out.points[t[0]], out.points[t[1]], out.points[t[2]]));
      }
      sum += std::sqrt(best);
      ++n;
    }
    return sum / static_cast<double>(n);
  };
  ASSERT_EQ(um::surfaceTopology(cut).boundaryLoops, 1u);
  um::DecimateOptions opt;
  EXPECT_EQ(opt.boundaryWeight, 1.0);
  // boundaryWeight weights GH's boundary planes (LT has its own boundary term): written for
  // the Garland-Heckbert cost, the default until 20 December 2026.
  opt.cost = um::DecimateCost::GarlandHeckbert;
  opt.penalty = um::FeaturePenalty::Additive;
  opt.targetFaces = static_cast<std::int64_t>(cut.triangles.size() / 30);
  const um::DecimateResult soft = um::decimate(cut, opt);
  opt.boundaryWeight = 1000;
  const um::DecimateResult stiff = um::decimate(cut, opt);
  ASSERT_FALSE(soft.targetNotReached);
  ASSERT_FALSE(stiff.targetNotReached);
  const double dSoft = meanDistance(soft.mesh), dStiff = meanDistance(stiff.mesh);
  EXPECT_LT(dSoft, dStiff);
  const um::SurfaceTopology t = um::surfaceTopology(soft.mesh);
  EXPECT_EQ(t.boundaryLoops, 1u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(umtest::edgeStats(soft.mesh).nonManifold, 0u);
}

// Small closed pieces each keep 4 faces when the topology is kept; removing them first leaves
// the budget to the main piece. The points (and so the indices) stay.
TEST(DecimateTopology, DropSmallComponentsFreesTheBudget)
{
  um::TriangleMesh m;
  append(m, umtest::icosphere(3), { 0, 0, 0 }); // 1280 faces
  for (int i = 0; i < 10; ++i)
  {
    append(m, umtest::icosphere(1), { 5.0 + 3 * i, 0, 0 }); // 80 faces each
  }
  append(m, grid(2), { 0, 5, 0 }); // 8 faces, a disk
  const std::size_t points = m.points.size();
  um::TriangleMesh kept = m;
  EXPECT_EQ(um::dropSmallComponents(kept, 0), 0u);
  EXPECT_EQ(um::dropSmallComponents(kept, 8), 0u); // the grid has exactly 8
  EXPECT_EQ(kept.triangles.size(), m.triangles.size());
  EXPECT_EQ(um::dropSmallComponents(kept, 81), 11u);
  EXPECT_EQ(kept.triangles.size(), 1280u);
  EXPECT_EQ(kept.points.size(), points);
  EXPECT_EQ(um::surfaceTopology(kept).components, 1u);
  um::TriangleMesh bad = m;
  bad.triangles.push_back({ 0, 1, static_cast<std::int32_t>(points) });
  EXPECT_EQ(um::dropSmallComponents(bad, 81), 0u); // out-of-range index: left to decimate()
  EXPECT_EQ(bad.triangles.size(), m.triangles.size() + 1);

  // 40 faces: with the small pieces kept the 10 small spheres need 40 at least, the main one 4
  // and the disk 1 (45); without them the main sphere gets all 40.
  um::DecimateOptions opt;
  opt.targetFaces = 40;
  const um::DecimateResult all = um::decimate(m, opt);
  EXPECT_TRUE(all.targetNotReached);
  const um::DecimateResult main = um::decimate(kept, opt);
  EXPECT_FALSE(main.targetNotReached);
  EXPECT_LE(main.mesh.triangles.size(), 40u);
  EXPECT_GE(main.mesh.triangles.size(), 39u);
  EXPECT_EQ(um::surfaceTopology(main.mesh).components, 1u);
}
