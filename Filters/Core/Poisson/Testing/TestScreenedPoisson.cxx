#include "umNormalEstimation.h"
#include "umPoissonTestUtil.h"
#include "umScreenedPoisson.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using umtest::Cloud;

namespace
{
const um::Vec3 kCentre(0.3, -0.2, 0.1);

um::PoissonResult run(const Cloud& c, int depth, int threads = 0, double spn = 1.5)
{
  um::PoissonOptions o;
  o.depth = depth;
  o.threads = threads;
  o.samplesPerNode = spn;
  o.outputNormals = true;
  return um::reconstructScreenedPoisson(c.points, c.normals, o);
}

void expectWatertight(const um::TriangleMesh& m)
{
  const umtest::Topology t = umtest::topology(m);
  EXPECT_TRUE(t.closed) << "boundary edges " << t.boundaryEdges << ", non-manifold edges "
                        << t.nonManifoldEdges;
  EXPECT_TRUE(t.oriented) << "inconsistent face orientation";
  EXPECT_TRUE(t.vertexManifold) << "a vertex with more than one fan";
  EXPECT_EQ(t.degenerate, 0u);
  EXPECT_GT(t.signedVolume, 0.0) << "faces must be oriented outward";
}

double maxSphereError(const um::TriangleMesh& m, const um::Vec3& c, double r)
{
  double e = 0;
  for (const um::Vec3& p : m.points)
  {
    e = std::max(e, std::abs((p - c).norm() - r));
  }
  return e;
}

// distance from p to the surface of the box [lo, hi]
double boxDistance(const um::Vec3& p, const um::Vec3& lo, const um::Vec3& hi)
{
  const um::Vec3 c = 0.5 * (lo + hi), e = 0.5 * (hi - lo);
  const um::Vec3 q = (p - c).cwiseAbs() - e;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return std::abs(outside + inside);
}
} // namespace

TEST(Poisson, SphereExactNormalsIsCloseClosedManifold)
{
  const Cloud c = umtest::sphere(12000, kCentre, 1.0);
  for (int depth : { 6, 7 })
  {
    // 12000 samples on the unit sphere in a cube of edge 2.2: a depth-6 node holds about 0.8
    // samples (samples per node as PCL counts them), so depth 7 needs samplesPerNode below that
    const um::PoissonResult r = run(c, depth, 0, 0.5);
    EXPECT_EQ(r.maxDepthUsed, depth);
    ASSERT_GT(r.mesh.triangles.size(), 1000u);
    expectWatertight(r.mesh);
    // cube edge 2.2: a depth-6 cell is 0.034, a depth-7 cell 0.017 (radius 1)
    const double err = maxSphereError(r.mesh, kCentre, 1.0);
    EXPECT_LT(err, depth == 6 ? 0.02 : 0.012) << "depth " << depth;
    ASSERT_EQ(r.normals.size(), r.mesh.points.size());
    ASSERT_EQ(r.sampleDistance.size(), r.mesh.points.size());
    ASSERT_EQ(r.sampleDensity.size(), r.mesh.points.size());
    double minDot = 1, meanDot = 0;
    for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    {
      const double dot = r.normals[i].dot((r.mesh.points[i] - kCentre).normalized());
      minDot = std::min(minDot, dot);
      meanDot += dot / r.mesh.points.size();
    }
    // outward everywhere; within a few degrees on average (depth changes between islands of
    // dense samples cost up to ~30 degrees locally)
    EXPECT_GT(minDot, 0.8);
    EXPECT_GT(meanDot, 0.99);
  }
}

TEST(Poisson, SphereEstimatedNormals)
{
  const Cloud c0 = umtest::sphere(8000, kCentre, 1.0);
  Cloud c = c0;
  um::NormalOptions no;
  no.orientation = um::NormalOrientation::Propagate;
  c.normals = um::estimateNormals(c.points, no);
  const um::PoissonResult r = run(c, 6);
  expectWatertight(r.mesh);
  EXPECT_LT(maxSphereError(r.mesh, kCentre, 1.0), 0.025);
}

TEST(Poisson, BoxExactAndEstimatedNormals)
{
  const um::Vec3 lo(-1, -0.5, -0.25), hi(1, 0.5, 0.75);
  const Cloud c = umtest::box(lo, hi, 0.02);
  Cloud ce = c;
  um::NormalOptions no;
  no.orientation = um::NormalOrientation::Propagate;
  ce.normals = um::estimateNormals(ce.points, no);
  for (const Cloud* cl : std::vector<const Cloud*>{ &c, &ce })
  {
    const um::PoissonResult r = run(*cl, 7);
    expectWatertight(r.mesh);
    // Poisson rounds the edges and corners of the box; away from them it is tight.
    // cube edge 2.2: a depth-7 cell is 0.017
    double maxErr = 0, maxFlat = 0;
    for (const um::Vec3& p : r.mesh.points)
    {
      const double d = boxDistance(p, lo, hi);
      maxErr = std::max(maxErr, d);
      const um::Vec3 m = (p - 0.5 * (lo + hi)).cwiseAbs() - 0.5 * (hi - lo);
      int near = 0;
      for (int a = 0; a < 3; ++a)
      {
        near += m[a] > -0.1;
      }
      if (near == 1)
      {
        maxFlat = std::max(maxFlat, d);
      }
    }
    EXPECT_LT(maxErr, 0.08);
    EXPECT_LT(maxFlat, 0.012);
  }
}

TEST(Poisson, UnitAndOffsetInvariance)
{
  const Cloud c = umtest::sphere(6000, kCentre, 1.0);
  const um::PoissonResult ref = run(c, 6);
  Cloud big = c, utm = c;
  const um::Vec3 offset(5e5, 5e6, 12.0);
  for (std::size_t i = 0; i < c.points.size(); ++i)
  {
    big.points[i] = 1000.0 * c.points[i];
    utm.points[i] = c.points[i] + offset;
  }
  const um::PoissonResult rb = run(big, 6);
  const um::PoissonResult ru = run(utm, 6);
  ASSERT_EQ(rb.mesh.points.size(), ref.mesh.points.size());
  ASSERT_EQ(ru.mesh.points.size(), ref.mesh.points.size());
  ASSERT_EQ(rb.mesh.triangles, ref.mesh.triangles);
  ASSERT_EQ(ru.mesh.triangles, ref.mesh.triangles);
  double eb = 0, eu = 0;
  for (std::size_t i = 0; i < ref.mesh.points.size(); ++i)
  {
    eb = std::max(eb, (rb.mesh.points[i] / 1000.0 - ref.mesh.points[i]).norm());
    eu = std::max(eu, (ru.mesh.points[i] - offset - ref.mesh.points[i]).norm());
  }
  EXPECT_LT(eb, 1e-9);
  EXPECT_LT(eu, 1e-6);
  expectWatertight(ru.mesh);
}

TEST(Poisson, ThreadCountGivesIdenticalOutput)
{
  const Cloud c = umtest::sphere(6000, kCentre, 1.0);
  const um::PoissonResult a = run(c, 7, 1);
  const um::PoissonResult b = run(c, 7, 2);
  const um::PoissonResult d = run(c, 7, 3);
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.triangles, d.mesh.triangles);
  for (std::size_t i = 0; i < a.mesh.points.size(); ++i)
  {
    ASSERT_EQ(a.mesh.points[i], b.mesh.points[i]); // bit-identical
    ASSERT_EQ(a.mesh.points[i], d.mesh.points[i]);
    ASSERT_EQ(a.normals[i], b.normals[i]);
    ASSERT_EQ(a.sampleDistance[i], b.sampleDistance[i]);
  }
  EXPECT_EQ(a.isoValue, b.isoValue);
}

TEST(Poisson, DuplicatesAndZeroNormalsTolerated)
{
  Cloud c = umtest::sphere(4000, kCentre, 1.0);
  const std::size_t n = c.points.size();
  for (std::size_t i = 0; i < n; i += 2)
  {
    c.points.push_back(c.points[i]);
    c.normals.push_back(c.normals[i]);
  }
  c.points.push_back(c.points[0]);
  c.normals.push_back(um::Vec3::Zero());
  const um::PoissonResult r = run(c, 6);
  expectWatertight(r.mesh);
  EXPECT_LT(maxSphereError(r.mesh, kCentre, 1.0), 0.03);
}

TEST(Poisson, AdaptiveDepthFollowsDensity)
{
  // dense cap on a sparse sphere: the octree must go deeper only where samples are dense
  Cloud c = umtest::sphere(3000, kCentre, 1.0);
  const Cloud dense = umtest::sphere(60000, kCentre, 1.0);
  for (std::size_t i = 0; i < dense.points.size(); ++i)
  {
    if (dense.normals[i].z() > 0.8)
    {
      c.points.push_back(dense.points[i]);
      c.normals.push_back(dense.normals[i]);
    }
  }
  const um::PoissonResult r = run(c, 8, 0, 1.5);
  expectWatertight(r.mesh);
  EXPECT_LT(maxSphereError(r.mesh, kCentre, 1.0), 0.03);
  // finer triangles on the dense cap than elsewhere
  double capEdge = 0, restEdge = 0;
  std::size_t nc = 0, nr = 0;
  for (const um::Tri& t : r.mesh.triangles)
  {
    const um::Vec3& a = r.mesh.points[t[0]];
    const double e = (a - r.mesh.points[t[1]]).norm();
    if ((a - kCentre).normalized().z() > 0.85)
    {
      capEdge += e;
      ++nc;
    }
    else if ((a - kCentre).normalized().z() < 0.7)
    {
      restEdge += e;
      ++nr;
    }
  }
  ASSERT_GT(nc, 0u);
  ASSERT_GT(nr, 0u);
  EXPECT_LT(capEdge / nc, 0.6 * restEdge / nr);
}

TEST(Poisson, TrimRemovesInventedSurface)
{
  // upper hemisphere only: Poisson closes it underneath; trimming removes the invented part
  const Cloud full = umtest::sphere(16000, kCentre, 1.0);
  Cloud c;
  for (std::size_t i = 0; i < full.points.size(); ++i)
  {
    if (full.normals[i].z() > 0)
    {
      c.points.push_back(full.points[i]);
      c.normals.push_back(full.normals[i]);
    }
  }
  um::PoissonResult r = run(c, 6);
  expectWatertight(r.mesh);
  // the untrimmed surface closes the hemisphere with an invented cap far from the samples
  float farthest = 0;
  for (float d : r.sampleDistance)
  {
    farthest = std::max(farthest, d);
  }
  ASSERT_GT(farthest, 0.3f) << "the untrimmed surface is expected to close the hemisphere";
  const std::size_t before = r.mesh.triangles.size();
  um::trimBySampleDistance(r, 0.05);
  EXPECT_LT(r.mesh.triangles.size(), before);
  EXPECT_GT(r.mesh.triangles.size(), before / 3);
  ASSERT_EQ(r.normals.size(), r.mesh.points.size());
  ASSERT_EQ(r.sampleDistance.size(), r.mesh.points.size());
  ASSERT_EQ(r.sampleDensity.size(), r.mesh.points.size());
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    EXPECT_LE(r.sampleDistance[i], 0.05f);
    EXPECT_GT(r.mesh.points[i].z() - kCentre.z(), -0.06);
  }
  for (const um::Tri& t : r.mesh.triangles)
  {
    for (int v : t)
    {
      ASSERT_GE(v, 0);
      ASSERT_LT(v, static_cast<int>(r.mesh.points.size()));
    }
  }
  // the kept part is the hemisphere (its open rim bends a little toward the invented cap)
  EXPECT_LT(maxSphereError(r.mesh, kCentre, 1.0), 0.04);
  const umtest::Topology t = umtest::topology(r.mesh);
  EXPECT_GT(t.boundaryEdges, 0u);
  EXPECT_EQ(t.nonManifoldEdges, 0u);
}

TEST(Poisson, BadInputThrows)
{
  const Cloud c = umtest::sphere(100, kCentre, 1.0);
  um::PoissonOptions o;
  o.depth = 5;
  std::vector<um::Vec3> few(c.points.begin(), c.points.begin() + 9);
  std::vector<um::Vec3> fewN(c.normals.begin(), c.normals.begin() + 9);
  EXPECT_THROW(um::reconstructScreenedPoisson(few, fewN, o), um::Error);
  std::vector<um::Vec3> shortN(c.normals.begin(), c.normals.end() - 1);
  EXPECT_THROW(um::reconstructScreenedPoisson(c.points, shortN, o), um::Error);
  std::vector<um::Vec3> nanP = c.points;
  nanP[5].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(um::reconstructScreenedPoisson(nanP, c.normals, o), um::Error);
  std::vector<um::Vec3> infP = c.points;
  infP[7].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(um::reconstructScreenedPoisson(infP, c.normals, o), um::Error);
  std::vector<um::Vec3> nanN = c.normals;
  nanN[3].z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(um::reconstructScreenedPoisson(c.points, nanN, o), um::Error);
  for (int depth : { 0, -1, 13 })
  {
    um::PoissonOptions bad = o;
    bad.depth = depth;
    EXPECT_THROW(um::reconstructScreenedPoisson(c.points, c.normals, bad), um::Error);
  }
  um::PoissonOptions bad = o;
  bad.samplesPerNode = 0;
  EXPECT_THROW(um::reconstructScreenedPoisson(c.points, c.normals, bad), um::Error);
  bad = o;
  bad.scale = 0.5;
  EXPECT_THROW(um::reconstructScreenedPoisson(c.points, c.normals, bad), um::Error);
  std::vector<um::Vec3> same(20, um::Vec3(1, 2, 3)), sameN(20, um::Vec3(0, 0, 1));
  EXPECT_THROW(um::reconstructScreenedPoisson(same, sameN, o), um::Error);
  um::PoissonResult r;
  r.mesh.points.resize(3);
  EXPECT_THROW(um::trimBySampleDistance(r, 1.0), um::Error);
}

TEST(Poisson, ProgressAbortThrowsAborted)
{
  const Cloud c = umtest::sphere(2000, kCentre, 1.0);
  um::PoissonOptions o;
  o.depth = 5;
  int calls = 0;
  o.progress = [&](double f)
  {
    ++calls;
    return f < 0.5;
  };
  EXPECT_THROW(um::reconstructScreenedPoisson(c.points, c.normals, o), um::Aborted);
  EXPECT_GT(calls, 1);
}

TEST(Poisson, ShallowDepthsAndOpenSurfacesStayWatertight)
{
  const Cloud c = umtest::sphere(3000, kCentre, 1.0);
  for (int depth : { 1, 2, 4 })
  {
    const um::PoissonResult r = run(c, depth);
    ASSERT_GT(r.mesh.triangles.size(), 0u) << depth;
    expectWatertight(r.mesh);
  }
  // an open planar patch (an airborne flat roof) closes, with either boundary condition
  Cloud p;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j)
    {
      p.points.push_back({ 0.1 * i, 0.1 * j, 0.0 });
      p.normals.push_back({ 0, 0, 1 });
    }
  for (bool neumann : { false, true })
  {
    um::PoissonOptions o;
    o.depth = 6;
    o.neumannBoundary = neumann;
    const um::PoissonResult r = um::reconstructScreenedPoisson(p.points, p.normals, o);
    ASSERT_GT(r.mesh.triangles.size(), 0u);
    const umtest::Topology t = umtest::topology(r.mesh);
    EXPECT_TRUE(t.closed && t.oriented && t.vertexManifold) << "neumann " << neumann;
    // the top of the patch is reproduced
    std::size_t onPatch = 0;
    for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    {
      const um::Vec3& q = r.mesh.points[i];
      if (q.x() > 0.5 && q.x() < 4.4 && q.y() > 0.5 && q.y() < 4.4 && std::abs(q.z()) < 0.05)
      {
        ++onPatch;
      }
    }
    EXPECT_GT(onPatch, 100u);
  }
}
