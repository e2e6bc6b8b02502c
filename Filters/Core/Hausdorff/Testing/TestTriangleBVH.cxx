// TriangleBVH: closest-point queries against brute force, the bounded and hinted variants,
// degenerate layouts, translation invariance, bad input.
#include "umHausdorffTestMeshes.h"
#include "umPointTriangle.h"
#include "umTriangleBVH.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace
{
using um::TriangleBVH;
using um::TriangleMesh;
using um::Vec3;

double bruteForce(const TriangleMesh& m, const Vec3& p)
{
  double best = std::numeric_limits<double>::infinity();
  for (const um::Tri& t : m.triangles)
  {
    best = std::min(
      best, um::pointTriangleDistanceSquared(p, m.points[t[0]], m.points[t[1]], m.points[t[2]]));
  }
  return std::sqrt(best);
}

std::vector<Vec3> randomPoints(std::size_t n, double r, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-r, r);
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i)
  {
    pts.emplace_back(u(rng), u(rng), u(rng));
  }
  return pts;
}

void checkAgainstBruteForce(const TriangleMesh& m, const std::vector<Vec3>& pts, int leafSize,
  um::BVHBuild method = um::BVHBuild::SAH)
{
  const TriangleBVH bvh(m, leafSize, 0, method);
  EXPECT_EQ(bvh.triangleCount(), m.triangles.size());
  std::int32_t hint = -1;
  for (const Vec3& p : pts)
  {
    const double want = bruteForce(m, p);
    const TriangleBVH::Hit h = bvh.closest(p);
    ASSERT_GE(h.triangle, 0);
    EXPECT_NEAR(h.distance, want, 1e-12) << "leafSize " << leafSize;
    EXPECT_NEAR((h.point - p).norm(), h.distance, 1e-12);
    EXPECT_NEAR(bvh.distanceToTriangle(p, h.triangle), h.distance, 1e-12);
    const TriangleBVH::Hit hh = bvh.closestWithHint(p, hint);
    EXPECT_NEAR(hh.distance, want, 1e-12);
    hint = hh.triangle;
  }
}
} // namespace

TEST(HausdorffBVH, RandomSoupMatchesBruteForce)
{
  const TriangleMesh m = umtest::randomSoup(3000, 0.05, 11);
  const auto pts = randomPoints(500, 1.5, 5);
  for (int leaf : { 1, 4, 8, 32 })
  {
    checkAgainstBruteForce(m, pts, leaf);
  }
}

TEST(HausdorffBVH, SphereMatchesBruteForce)
{
  const TriangleMesh m = umtest::sphere(3); // 1280 triangles
  checkAgainstBruteForce(m, randomPoints(500, 1.3, 9), 4);
  // Points very close to the surface.
  std::vector<Vec3> near;
  for (const Vec3& p : randomPoints(300, 1, 10))
  {
    near.push_back(p.normalized() * (1 + 1e-7));
  }
  checkAgainstBruteForce(m, near, 4);
}

TEST(HausdorffBVH, CoincidentAndDegenerateTriangles)
{
  // 1000 copies of the same triangle (all centroids equal: median splits), plus slivers and
  // point-triangles.
  TriangleMesh m;
  m.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(2, 2, 2), Vec3(3, 2, 2) };
  for (int i = 0; i < 1000; ++i)
  {
    m.triangles.push_back(um::Tri{ 0, 1, 2 });
  }
  m.triangles.push_back(um::Tri{ 3, 3, 3 });
  m.triangles.push_back(um::Tri{ 3, 4, 3 });
  const TriangleBVH bvh(m);
  EXPECT_LT(bvh.depth(), 64);
  EXPECT_DOUBLE_EQ(bvh.closest(Vec3(0.1, 0.1, 1)).distance, 1.0);
  EXPECT_DOUBLE_EQ(bvh.closest(Vec3(2.5, 2, 3)).distance, 1.0);
  EXPECT_DOUBLE_EQ(bvh.closest(Vec3(2, 2, 1.5)).distance, 0.5);
  checkAgainstBruteForce(m, randomPoints(200, 3, 2), 4);
}

TEST(HausdorffBVH, SingleTriangle)
{
  TriangleMesh m;
  m.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0) };
  m.triangles = { um::Tri{ 0, 1, 2 } };
  const TriangleBVH bvh(m);
  const auto h = bvh.closest(Vec3(0.25, 0.25, -3));
  EXPECT_EQ(h.triangle, 0);
  EXPECT_DOUBLE_EQ(h.distance, 3.0);
  EXPECT_NEAR((h.point - Vec3(0.25, 0.25, 0)).norm(), 0, 1e-15);
}

TEST(HausdorffBVH, UpperBoundVariant)
{
  const TriangleMesh m = umtest::sphere(2);
  const TriangleBVH bvh(m);
  for (const Vec3& p : randomPoints(200, 2, 3))
  {
    const auto full = bvh.closest(p);
    const auto above = bvh.closestWithin(p, full.distance * 1.01 + 1e-12);
    EXPECT_EQ(above.triangle >= 0, true);
    EXPECT_DOUBLE_EQ(above.distance, full.distance);
    const auto below = bvh.closestWithin(p, full.distance * 0.99);
    EXPECT_EQ(below.triangle, -1);
    EXPECT_TRUE(std::isinf(below.distance));
    // Any hint gives the same distance.
    EXPECT_DOUBLE_EQ(bvh.closestWithHint(p, 17).distance, full.distance);
    EXPECT_DOUBLE_EQ(bvh.closestWithHint(p, -5).distance, full.distance);
  }
}

TEST(HausdorffBVH, TranslationBy1e6)
{
  const TriangleMesh m = umtest::sphere(3);
  const Vec3 t(1e6, -2e6, 1e6);
  const TriangleMesh mt = umtest::translated(m, t);
  const TriangleBVH a(m), b(mt);
  const double diag = a.bounds().diagonal().norm();
  EXPECT_NEAR((b.origin() - t).norm(), 0, 1e-9);
  for (const Vec3& p : randomPoints(1000, 1.5, 4))
  {
    const double da = a.closest(p).distance;
    const double db = b.closest(p + t).distance;
    EXPECT_NEAR(da, db, 1e-9 * diag);
  }
}

TEST(HausdorffBVH, BadInputThrows)
{
  TriangleMesh m;
  EXPECT_THROW(TriangleBVH{ m }, um::Error); // no points
  m.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0) };
  EXPECT_THROW(TriangleBVH{ m }, um::Error); // no triangles
  m.triangles = { um::Tri{ 0, 1, 3 } };
  EXPECT_THROW(TriangleBVH{ m }, um::Error); // index out of range
  m.triangles = { um::Tri{ 0, -1, 2 } };
  EXPECT_THROW(TriangleBVH{ m }, um::Error); // negative index
  m.triangles = { um::Tri{ 0, 1, 2 } };
  m.points[1].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TriangleBVH{ m }, um::Error);
  m.points[1].y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(TriangleBVH{ m }, um::Error);
  m.points[1].y() = 0;
  const TriangleBVH ok(m);
  EXPECT_THROW(ok.distanceToTriangle(Vec3::Zero(), 1), um::Error);
  try
  {
    m.triangles = { um::Tri{ 0, 1, 7 } };
    TriangleBVH bad(m);
    FAIL();
  }
  catch (const um::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("triangle 0"), std::string::npos) << e.what();
  }
}

TEST(HausdorffBVH, BuildDoesNotDependOnThreadCount)
{
  const TriangleMesh m = umtest::sphere(5); // 20480 triangles: parallel subtrees below depth 4
  const TriangleBVH b1(m, 4, 1), b2(m, 4, 2), b3(m, 4, 5);
  EXPECT_EQ(b1.nodeCount(), b2.nodeCount());
  EXPECT_EQ(b1.nodeCount(), b3.nodeCount());
  EXPECT_EQ(b1.depth(), b2.depth());
  EXPECT_GT(b1.depth(), 4);
  for (const Vec3& p : randomPoints(2000, 1.5, 8))
  {
    const auto h1 = b1.closest(p), h2 = b2.closest(p), h3 = b3.closest(p);
    EXPECT_EQ(h1.distance, h2.distance);
    EXPECT_EQ(h1.triangle, h2.triangle);
    EXPECT_EQ(h1.triangle, h3.triangle);
    EXPECT_EQ(h1.point, h3.point);
  }
  checkAgainstBruteForce(m, randomPoints(200, 1.5, 12), 4);
}

TEST(HausdorffBVH, MortonBuildMatchesBruteForce)
{
  const auto morton = um::BVHBuild::Morton;
  const auto pts = randomPoints(400, 1.5, 21);
  for (int leaf : { 1, 4, 8 })
  {
    checkAgainstBruteForce(umtest::randomSoup(3000, 0.05, 11), pts, leaf, morton);
  }
  checkAgainstBruteForce(umtest::sphere(4), pts, 4, morton);
  // All centroids equal: every split is an object median.
  TriangleMesh same;
  same.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0) };
  same.triangles.assign(500, um::Tri{ 0, 1, 2 });
  const TriangleBVH b(same, 4, 0, morton);
  EXPECT_LT(b.depth(), 20);
  EXPECT_DOUBLE_EQ(b.closest(Vec3(0.2, 0.2, 2)).distance, 2.0);
  // Independent of the thread count, and the same distances as SAH.
  const TriangleMesh m = umtest::sphere(5);
  const TriangleBVH m1(m, 4, 1, morton), m2(m, 4, 2, morton), s(m);
  EXPECT_EQ(m1.nodeCount(), m2.nodeCount());
  for (const Vec3& p : randomPoints(1000, 1.5, 22))
  {
    const auto h1 = m1.closest(p), h2 = m2.closest(p);
    EXPECT_EQ(h1.triangle, h2.triangle);
    EXPECT_EQ(h1.distance, h2.distance);
    EXPECT_NEAR(h1.distance, s.closest(p).distance, 1e-15);
  }
}

TEST(HausdorffBVH, HugeQueryCoordinatesGiveInfinityNotNaN)
{
  TriangleMesh m;
  m.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0) };
  m.triangles = { um::Tri{ 0, 1, 2 } };
  const TriangleBVH bvh(m);
  const auto far = bvh.closest(Vec3(1e200, 0, 0));
  EXPECT_FALSE(std::isnan(far.distance));
  EXPECT_TRUE(std::isinf(far.distance));
  EXPECT_EQ(far.triangle, -1);
  const auto ok = bvh.closest(Vec3(1e100, 0, 0)); // still representable when squared
  EXPECT_EQ(ok.triangle, 0);
  EXPECT_DOUBLE_EQ(ok.distance, 1e100 - 1);
}
