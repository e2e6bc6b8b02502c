// One-sided / symmetric distances with known answers, determinism, sampling, bad input.
#include "umHausdorff.h"
#include "umHausdorffTestMeshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace
{
using um::DistanceOptions;
using um::TriangleMesh;
using um::Vec3;

/// 1 - inradius of the icosahedron with circumradius 1:
/// r/R = sqrt(3) (3 + sqrt 5) / (3 sqrt(10 + 2 sqrt 5)).
double icosahedronGap()
{
  const double s5 = std::sqrt(5.0);
  return 1.0 - std::sqrt(3.0) * (3.0 + s5) / (3.0 * std::sqrt(10.0 + 2.0 * s5));
}

/// Unit normals of the faces and the smallest distance from the origin to a face plane.
double minPlaneDistance(const TriangleMesh& m, std::vector<Vec3>* normals)
{
  double best = std::numeric_limits<double>::infinity();
  for (const um::Tri& t : m.triangles)
  {
    const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
    Vec3 n = (b - a).cross(c - a).normalized();
    if (n.dot(a) < 0)
    {
      n = -n;
    }
    normals->push_back(n);
    best = std::min(best, n.dot(a));
  }
  return best;
}

DistanceOptions opts(int threads = 0)
{
  DistanceOptions o;
  o.threads = threads;
  return o;
}
} // namespace

TEST(Hausdorff, OffsetPlaneGivesTheOffsetEverywhere)
{
  const double d = 0.25;
  const TriangleMesh a = umtest::grid(40, 0.0), b = umtest::grid(25, d);
  DistanceOptions o = opts();
  o.faceSamples = 5000;
  for (const auto& r : { um::oneSidedDistance(a, b, o), um::oneSidedDistance(b, a, o) })
  {
    EXPECT_EQ(r.samples.size(), r.vertexSamples + 5000);
    for (double x : r.distances)
    {
      ASSERT_NEAR(x, d, 1e-15);
    }
    EXPECT_NEAR(r.stats.min, d, 1e-15);
    EXPECT_NEAR(r.stats.max, d, 1e-15);
    EXPECT_NEAR(r.stats.mean, d, 1e-14);
    EXPECT_NEAR(r.stats.rms, d, 1e-14);
  }
}

TEST(Hausdorff, SphereToIcosahedronIsOneMinusInradius)
{
  const TriangleMesh ico = umtest::icosahedron();
  std::vector<Vec3> normals;
  const double inradius = minPlaneDistance(ico, &normals);
  EXPECT_NEAR(1.0 - inradius, icosahedronGap(), 1e-15); // the analytic value, 0.2053...
  EXPECT_NEAR(icosahedronGap(), 0.2053455277, 1e-10);
  // Points on the exact sphere, including the face-centre directions (the farthest points).
  const TriangleMesh s = umtest::spherePoints(20000, 1, normals);
  const auto r = um::oneSidedDistance(s, ico, opts());
  EXPECT_NEAR(r.stats.max, icosahedronGap(), 1e-14);
  EXPECT_GE(r.argMax, 20000); // one of the face centres
  EXPECT_GE(r.stats.min, 0.0);
  EXPECT_LT(r.stats.min, 1e-2); // random points close to the 12 vertices
}

TEST(Hausdorff, SphereToSubdividedIcosahedron)
{
  // Level-1 subdivision with midpoints pushed to the sphere: the farthest sphere point lies along
  // the normal of the face whose plane is closest to the centre, at distance 1 - that plane's
  // distance (the ray from the centre meets every face plane at >= its distance).
  const TriangleMesh sub = umtest::sphere(1);
  std::vector<Vec3> normals;
  const double dmin = minPlaneDistance(sub, &normals);
  const TriangleMesh s = umtest::spherePoints(20000, 2, normals);
  const auto r = um::oneSidedDistance(s, sub, opts());
  EXPECT_NEAR(r.stats.max, 1.0 - dmin, 1e-14);
  EXPECT_LT(r.stats.max, icosahedronGap());
  // Closed form: the closest plane is that of a central face (three projected midpoints, an
  // equilateral triangle with 36-degree arcs, chord 2 sin 18 = 1/phi), at distance
  // sqrt(1 - chord^2 / 3) from the centre.
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const double expected = 1.0 - std::sqrt(1.0 - 1.0 / (3.0 * phi * phi));
  EXPECT_NEAR(expected, 0.0658276410, 1e-10);
  EXPECT_NEAR(r.stats.max, expected, 1e-14);
}

TEST(Hausdorff, IcosahedronToFineSphere)
{
  // Icosahedron face samples against a fine inscribed tessellation of the sphere: the largest
  // gap is the face centre, 1 - inradius, minus at most the sagitta of the tessellation.
  const TriangleMesh ico = umtest::icosahedron();
  const TriangleMesh fine = umtest::sphere(5); // 20480 triangles, sagitta < 1e-3
  DistanceOptions o = opts();
  o.faceSamples = 20000;
  const auto r = um::oneSidedDistance(ico, fine, o);
  EXPECT_NEAR(r.stats.max, icosahedronGap(), 1e-3);
  EXPECT_LT(r.stats.max, icosahedronGap() + 1e-12);
  // The vertices are vertices of the fine sphere too.
  for (std::size_t i = 0; i < r.vertexSamples; ++i)
  {
    EXPECT_EQ(r.distances[i], 0.0);
  }
}

TEST(Hausdorff, SymmetricIsTheLargerOneSidedMaximum)
{
  const TriangleMesh a = umtest::icosahedron();
  const TriangleMesh b = umtest::translated(umtest::sphere(3), Vec3(0.1, 0, 0));
  DistanceOptions o = opts();
  o.faceSamples = 3000;
  const auto h = um::hausdorffDistance(a, b, o);
  const auto ab = um::oneSidedDistance(a, b, o);
  const auto ba = um::oneSidedDistance(b, a, o);
  EXPECT_EQ(h.aToB.distances, ab.distances);
  EXPECT_EQ(h.bToA.distances, ba.distances);
  EXPECT_NE(ab.stats.max, ba.stats.max);
  EXPECT_EQ(h.hausdorff, std::max(ab.stats.max, ba.stats.max));
}

TEST(Hausdorff, IdenticalMeshesGiveZero)
{
  const TriangleMesh m = umtest::sphere(3);
  DistanceOptions o = opts();
  o.faceSamples = 10000;
  const auto h = um::hausdorffDistance(m, m, o);
  for (std::size_t i = 0; i < h.aToB.vertexSamples; ++i)
  {
    ASSERT_EQ(h.aToB.distances[i], 0.0); // vertices: exactly zero
  }
  EXPECT_LT(h.aToB.stats.max, 1e-15); // face samples: rounding only
  EXPECT_LT(h.hausdorff, 1e-15);
}

TEST(Hausdorff, InvariantUnderTranslationBy1e6)
{
  const TriangleMesh a = umtest::icosahedron(), b = umtest::sphere(4);
  const Vec3 t(1e6, 1e6, -1e6);
  DistanceOptions o = opts();
  o.faceSamples = 5000;
  const auto r0 = um::oneSidedDistance(a, b, o);
  const auto r1 = um::oneSidedDistance(umtest::translated(a, t), umtest::translated(b, t), o);
  const double diag = 2.0 * std::sqrt(3.0);
  const double tol = 1e-9 * diag; // stated tolerance: 1e-9 of the bounding-box diagonal
  ASSERT_EQ(r0.distances.size(), r1.distances.size());
  for (std::size_t i = 0; i < r0.distances.size(); ++i)
  {
    ASSERT_NEAR(r0.distances[i], r1.distances[i], tol) << i;
    ASSERT_NEAR((r0.samples[i] + t - r1.samples[i]).norm(), 0, tol) << i;
  }
  EXPECT_NEAR(r0.stats.max, r1.stats.max, tol);
  EXPECT_NEAR(r0.stats.mean, r1.stats.mean, tol);
}

TEST(Hausdorff, FarApartMeshesGiveLargeFiniteDistances)
{
  const TriangleMesh a = umtest::grid(4, 0.0),
                     b = umtest::translated(umtest::grid(4, 0.0), Vec3(0, 0, 1000));
  const auto r = um::oneSidedDistance(a, b, opts());
  EXPECT_NEAR(r.stats.min, 1000.0, 1e-12);
  EXPECT_NEAR(r.stats.max, 1000.0, 1e-12);
}

TEST(Hausdorff, ThreadCountDoesNotChangeAnything)
{
  const TriangleMesh a = umtest::sphere(5);
  const TriangleMesh b = umtest::translated(umtest::sphere(3), Vec3(0.05, -0.02, 0.01));
  DistanceOptions o = opts(1);
  o.faceSamples = 50000;
  o.storeClosestPoints = true;
  const auto r1 = um::oneSidedDistance(a, b, o);
  for (int threads : { 2, 3, 7 })
  {
    o.threads = threads;
    const auto r = um::oneSidedDistance(a, b, o);
    EXPECT_EQ(r.samples, r1.samples);
    EXPECT_EQ(r.distances, r1.distances);
    EXPECT_EQ(r.closestTriangle, r1.closestTriangle);
    EXPECT_EQ(r.closestPoints, r1.closestPoints);
    EXPECT_EQ(r.stats.mean, r1.stats.mean); // bit-identical
    EXPECT_EQ(r.stats.rms, r1.stats.rms);
    EXPECT_EQ(r.stats.max, r1.stats.max);
    EXPECT_EQ(r.argMax, r1.argMax);
  }
}

TEST(Hausdorff, StatsAreExactAndThreadIndependent)
{
  const auto s = um::computeStats({ 1, 2, 3, 4 });
  EXPECT_EQ(s.samples, 4u);
  EXPECT_EQ(s.min, 1);
  EXPECT_EQ(s.max, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(7.5));
  const auto e = um::computeStats({});
  EXPECT_EQ(e.samples, 0u);
  EXPECT_EQ(e.max, 0);
  std::vector<double> v(123457);
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    v[i] = std::sin(0.001 * i) + 1.0 / (1 + i);
  }
  const auto s1 = um::computeStats(v, 1);
  for (int t : { 2, 5 })
  {
    const auto st = um::computeStats(v, t);
    EXPECT_EQ(st.mean, s1.mean);
    EXPECT_EQ(st.rms, s1.rms);
    EXPECT_EQ(st.min, s1.min);
    EXPECT_EQ(st.max, s1.max);
  }
}

TEST(Hausdorff, FaceSamplingIsDeterministicAndAreaUniform)
{
  const TriangleMesh m = umtest::sphere(2);
  const auto s1 = um::sampleFaces(m, 10001, 42);
  const auto s2 = um::sampleFaces(m, 10001, 42);
  const auto s3 = um::sampleFaces(m, 10001, 43);
  EXPECT_EQ(s1.size(), 10001u);
  EXPECT_EQ(s1, s2);
  EXPECT_NE(s1, s3);
  // Samples lie on the mesh.
  const auto on = um::pointDistances(s1, um::TriangleBVH(m));
  EXPECT_LT(um::computeStats(on).max, 1e-15);

  // Two triangles of areas 1 and 3 (same plane): the split follows the areas.
  TriangleMesh two;
  two.points = { Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0), Vec3(10, 0, 0), Vec3(16, 0, 0),
    Vec3(10, 1, 0) };
  two.triangles = { um::Tri{ 0, 1, 2 }, um::Tri{ 3, 4, 5 } };
  const auto ts = um::sampleFaces(two, 4000, 1);
  std::size_t inFirst = 0;
  for (const Vec3& p : ts)
  {
    inFirst += p.x() < 5 ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(inFirst), 1000.0, 2.0); // stratified: +-1 of the exact share

  // Counts through the options: total count, and density * area.
  DistanceOptions o = opts();
  o.sampleVertices = false;
  o.faceSamples = 777;
  EXPECT_EQ(um::oneSidedDistance(two, two, o).samples.size(), 777u);
  o.faceSamples = 0;
  o.faceSampleDensity = 10.0; // total area 4
  const auto rd = um::oneSidedDistance(two, two, o);
  EXPECT_EQ(rd.samples.size(), 40u);
  EXPECT_EQ(rd.vertexSamples, 0u);
  o.sampleVertices = true;
  const auto rv = um::oneSidedDistance(two, two, o);
  EXPECT_EQ(rv.vertexSamples, 6u);
  EXPECT_EQ(rv.samples.size(), 46u);
  // Same seed, different thread count: same samples (checked bit-wise above too).
  o.threads = 1;
  const auto r1 = um::oneSidedDistance(two, two, o);
  o.threads = 2;
  EXPECT_EQ(r1.samples, um::oneSidedDistance(two, two, o).samples);
  // Only degenerate triangles: no face samples, no error.
  TriangleMesh flat;
  flat.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0) };
  flat.triangles = { um::Tri{ 0, 1, 2 } };
  EXPECT_TRUE(um::sampleFaces(flat, 10, 1).empty());
}

TEST(Hausdorff, ProgressAndAbort)
{
  const TriangleMesh a = umtest::sphere(5), b = umtest::sphere(2);
  DistanceOptions o = opts();
  o.faceSamples = 200000;
  std::vector<double> seen;
  o.progress = [&](double f)
  {
    seen.push_back(f);
    return true;
  };
  um::oneSidedDistance(a, b, o);
  ASSERT_GE(seen.size(), 3u);
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  for (std::size_t i = 1; i < seen.size(); ++i)
  {
    EXPECT_GE(seen[i], seen[i - 1]);
  }
  o.progress = [](double f) { return f < 0.3; };
  EXPECT_THROW(um::oneSidedDistance(a, b, o), um::Aborted);
}

TEST(Hausdorff, BadInputThrows)
{
  const TriangleMesh good = umtest::grid(2, 0.0);
  TriangleMesh empty;
  EXPECT_THROW(um::oneSidedDistance(empty, good, opts()), um::Error);
  EXPECT_THROW(um::oneSidedDistance(good, empty, opts()), um::Error);
  TriangleMesh pointsOnly;
  pointsOnly.points = { Vec3(0, 0, 1) };
  EXPECT_THROW(um::oneSidedDistance(good, pointsOnly, opts()), um::Error); // `to` needs faces
  EXPECT_NO_THROW(um::oneSidedDistance(pointsOnly, good, opts()));         // vertices only: fine
  DistanceOptions f = opts();
  f.faceSamples = 10;
  EXPECT_THROW(um::oneSidedDistance(pointsOnly, good, f), um::Error); // faces asked, none there
  TriangleMesh nan = good;
  nan.points[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(um::oneSidedDistance(nan, good, opts()), um::Error);
  EXPECT_THROW(um::oneSidedDistance(good, nan, opts()), um::Error);
  TriangleMesh inf = good;
  inf.points[0].z() = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(um::oneSidedDistance(inf, good, opts()), um::Error);
  TriangleMesh bad = good;
  bad.triangles[1][2] = static_cast<std::int32_t>(bad.points.size());
  EXPECT_THROW(um::oneSidedDistance(bad, good, opts()), um::Error);
  EXPECT_THROW(um::oneSidedDistance(good, bad, opts()), um::Error);
  bad.triangles[1][2] = -3;
  EXPECT_THROW(um::hausdorffDistance(good, bad, opts()), um::Error);
  DistanceOptions d = opts();
  d.faceSampleDensity = -1;
  EXPECT_THROW(um::oneSidedDistance(good, good, d), um::Error);
  d.faceSampleDensity = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(um::oneSidedDistance(good, good, d), um::Error);
  EXPECT_THROW(um::pointDistances({ Vec3(0, std::nan(""), 0) }, um::TriangleBVH(good)), um::Error);
  try
  {
    um::oneSidedDistance(good, nan, opts());
  }
  catch (const um::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("`to`"), std::string::npos) << e.what();
  }
}

TEST(Hausdorff, OptionsForSampleMode)
{
  const auto v = um::optionsFor(um::SampleMode::Vertices, 100);
  EXPECT_TRUE(v.sampleVertices);
  EXPECT_EQ(v.faceSamples, 0u);
  const auto f = um::optionsFor(um::SampleMode::VerticesAndFaces, 100);
  EXPECT_TRUE(f.sampleVertices);
  EXPECT_EQ(f.faceSamples, 100u);
}

TEST(Hausdorff, ClosestPointsAndTrianglesAreConsistent)
{
  const TriangleMesh a = umtest::sphere(3);
  const TriangleMesh b = umtest::translated(umtest::icosahedron(), Vec3(0.2, 0.1, 0));
  DistanceOptions o = opts();
  o.faceSamples = 2000;
  o.storeClosestPoints = true;
  const auto r = um::oneSidedDistance(a, b, o);
  const um::TriangleBVH bvh(b);
  ASSERT_EQ(r.closestPoints.size(), r.samples.size());
  for (std::size_t i = 0; i < r.samples.size(); ++i)
  {
    EXPECT_NEAR((r.closestPoints[i] - r.samples[i]).norm(), r.distances[i], 1e-14);
    EXPECT_NEAR(bvh.distanceToTriangle(r.samples[i], r.closestTriangle[i]), r.distances[i], 1e-14);
    EXPECT_NEAR(bvh.closest(r.samples[i]).distance, r.distances[i], 1e-15);
  }
  std::vector<std::int32_t> tri;
  const auto d = um::pointDistances(r.samples, bvh, 2, &tri);
  EXPECT_EQ(d, r.distances);
  EXPECT_EQ(tri, r.closestTriangle);
}

TEST(Hausdorff, DistancesDoNotDependOnTheOrderOfThePoints)
{
  // Queries run in Morton order with hints; a permuted input gives the permuted distances.
  const TriangleMesh a = umtest::sphere(4);
  const TriangleMesh b = umtest::translated(umtest::sphere(2), Vec3(0.05, 0, 0));
  TriangleMesh p = a;
  std::mt19937_64 rng(3);
  std::vector<std::size_t> perm(a.points.size());
  for (std::size_t i = 0; i < perm.size(); ++i)
  {
    perm[i] = i;
  }
  std::shuffle(perm.begin(), perm.end(), rng);
  for (std::size_t i = 0; i < perm.size(); ++i)
  {
    p.points[perm[i]] = a.points[i];
  }
  const auto ra = um::oneSidedDistance(a, b, opts());
  const auto rp = um::oneSidedDistance(p, b, opts());
  for (std::size_t i = 0; i < perm.size(); ++i)
  {
    ASSERT_NEAR(ra.distances[i], rp.distances[perm[i]], 1e-15);
  }
  EXPECT_NEAR(ra.stats.max, rp.stats.max, 1e-15);
}

TEST(Hausdorff, SymmetricProgressIsMonotone)
{
  const TriangleMesh a = umtest::sphere(4), b = umtest::sphere(3);
  DistanceOptions o = opts();
  std::vector<double> seen;
  o.progress = [&](double f)
  {
    seen.push_back(f);
    return true;
  };
  um::hausdorffDistance(a, b, o);
  ASSERT_GE(seen.size(), 4u);
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  for (std::size_t i = 1; i < seen.size(); ++i)
  {
    EXPECT_GE(seen[i], seen[i - 1]);
    EXPECT_LE(seen[i], 1.0);
  }
}
