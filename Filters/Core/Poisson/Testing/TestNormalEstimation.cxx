#include "umNormalEstimation.h"
#include "umOrientationScenes.h"
#include "umPoissonTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace
{
umtest::Cloud fromScene(const umscene::Scene& s)
{
  umtest::Cloud c;
  for (std::size_t i = 0; i < s.points.size(); ++i)
  {
    c.points.emplace_back(s.points[i][0], s.points[i][1], s.points[i][2]);
    c.normals.emplace_back(s.normals[i][0], s.normals[i][1], s.normals[i][2]);
  }
  return c;
}

// fraction of the normals on the same side as the true ones
double fractionOriented(const std::vector<um::Vec3>& n, const std::vector<um::Vec3>& truth)
{
  std::size_t ok = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
  {
    ok += n[i].dot(truth[i]) > 0;
  }
  return static_cast<double>(ok) / static_cast<double>(n.size());
}

// a tilted plane patch with slight deterministic jitter in-plane
umtest::Cloud plane(const um::Vec3& n, const um::Vec3& offset, int m, double step)
{
  umtest::Cloud c;
  const um::Vec3 nn = n.normalized();
  const um::Vec3 u = nn.unitOrthogonal(), v = nn.cross(u);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jit(-0.3, 0.3);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
    {
      c.points.push_back(offset + (i + jit(rng)) * step * u + (j + jit(rng)) * step * v);
      c.normals.push_back(nn);
    }
  return c;
}

// a flat-roofed "building": roof z = 10 on [0,20]x[0,10], four walls down to z = 0
umtest::Cloud building(double step)
{
  umtest::Cloud c;
  const double W = 20, H = 10, Z = 10;
  for (double x = 0; x <= W + 1e-9; x += step)
    for (double y = 0; y <= H + 1e-9; y += step)
    {
      c.points.push_back({ x, y, Z });
      c.normals.push_back({ 0, 0, 1 });
    }
  for (double z = step; z < Z - 1e-9; z += step)
  {
    for (double x = 0; x <= W + 1e-9; x += step)
    {
      c.points.push_back({ x, -0.0, z });
      c.normals.push_back({ 0, -1, 0 });
      c.points.push_back({ x, H, z });
      c.normals.push_back({ 0, 1, 0 });
    }
    for (double y = step; y < H - 1e-9; y += step)
    {
      c.points.push_back({ 0, y, z });
      c.normals.push_back({ -1, 0, 0 });
      c.points.push_back({ W, y, z });
      c.normals.push_back({ 1, 0, 0 });
    }
  }
  return c;
}

// estimateNormals() with 1 and with `threads` threads: the same normals, bit for bit.
void expectThreadIndependent(const std::vector<um::Vec3>& points, um::NormalOptions o, int threads)
{
  o.threads = 1;
  const std::vector<um::Vec3> a = um::estimateNormals(points, o);
  o.threads = threads;
  const std::vector<um::Vec3> b = um::estimateNormals(points, o);
  EXPECT_EQ(a, b);
}
} // namespace

TEST(PoissonNormals, PlaneAgreesWithTruth)
{
  const um::Vec3 n(0.3, -0.2, 1.0);
  const umtest::Cloud c = plane(n, um::Vec3(5e5, 5e6, 30), 40, 0.25); // UTM-sized offset
  const std::vector<um::Vec3> est = um::estimateNormals(c.points, um::NormalOptions{});
  ASSERT_EQ(est.size(), c.points.size());
  for (std::size_t i = 0; i < est.size(); ++i)
  {
    EXPECT_NEAR(est[i].norm(), 1.0, 1e-12);
    EXPECT_GT(est[i].dot(n.normalized()), std::cos(1.0 * M_PI / 180)) << i; // < 1 degree, up
  }
}

TEST(PoissonNormals, SphereAgreesWithTruthWhenPropagated)
{
  const umtest::Cloud c = umtest::sphere(5000, um::Vec3(1, 2, 3), 2.0);
  um::NormalOptions o;
  o.orientation = um::NormalOrientation::Propagate;
  const std::vector<um::Vec3> est = um::estimateNormals(c.points, o);
  double worst = 1;
  for (std::size_t i = 0; i < est.size(); ++i)
  {
    worst = std::min(worst, est[i].dot(c.normals[i]));
  }
  EXPECT_GT(worst, std::cos(3.0 * M_PI / 180)); // consistent outward, within 3 degrees
}

TEST(PoissonNormals, ViewpointOrientation)
{
  const umtest::Cloud c = umtest::sphere(2000, um::Vec3(0, 0, 0), 1.0);
  um::NormalOptions o;
  o.orientation = um::NormalOrientation::Viewpoint;
  o.viewpoint = um::Vec3(0, 0, 0); // the centre: every normal must point inward
  const std::vector<um::Vec3> est = um::estimateNormals(c.points, o);
  for (std::size_t i = 0; i < est.size(); ++i)
  {
    ASSERT_LT(est[i].dot(c.normals[i]), -0.99);
  }
}

TEST(PoissonNormals, UpFlipsDownPointingRoofNormals)
{
  umtest::Cloud c = plane(um::Vec3(0.1, 0.05, 1), um::Vec3(100, 200, 10), 30, 0.3);
  std::vector<um::Vec3> n = c.normals;
  for (std::size_t i = 0; i < n.size(); i += 3)
  {
    n[i] = -n[i]; // a third of the roof normals point down
  }
  n[4] *= 7.0;                                                     // not unit
  n[5] = um::Vec3::Zero();                                         // missing
  n[6] = um::Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0); // invalid
  um::orientNormals(c.points, n, um::NormalOptions{});
  for (std::size_t i = 0; i < n.size(); ++i)
  {
    EXPECT_NEAR(n[i].norm(), 1.0, 1e-12);
    EXPECT_GT(n[i].dot(c.normals[i]), 0.999) << i;
  }
}

TEST(PoissonNormals, UpOrientsWallsOutward)
{
  const umtest::Cloud c = building(0.5);
  std::vector<um::Vec3> n = c.normals;
  for (std::size_t i = 0; i < n.size(); i += 2)
  {
    n[i] = -n[i];
  }
  um::orientNormals(c.points, n, um::NormalOptions{});
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
  {
    wrong += n[i].dot(c.normals[i]) < 0.9;
  }
  // corners/edges (where roof and wall meet) may be ambiguous; the walls are outward
  EXPECT_LT(wrong, n.size() / 100) << wrong << " of " << n.size();
}

TEST(PoissonNormals, DeterministicAcrossThreads)
{
  const umtest::Cloud c = umtest::sphere(3000, um::Vec3(0, 0, 0), 1.0);
  um::NormalOptions o;
  o.orientation = um::NormalOrientation::Propagate;
  expectThreadIndependent(c.points, o, 2);
}

TEST(PoissonNormals, BadInputThrows)
{
  const umtest::Cloud c = umtest::sphere(100, um::Vec3(0, 0, 0), 1.0);
  std::vector<um::Vec3> n(c.points.size() - 1, um::Vec3(0, 0, 1));
  EXPECT_THROW(um::orientNormals(c.points, n, um::NormalOptions{}), um::Error);
  std::vector<um::Vec3> p = c.points;
  p[3].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(um::estimateNormals(p, um::NormalOptions{}), um::Error);
  EXPECT_THROW(
    um::estimateNormals({ um::Vec3(0, 0, 0), um::Vec3(1, 0, 0) }, um::NormalOptions{}), um::Error);
  um::NormalOptions o;
  o.neighbours = 2;
  EXPECT_THROW(um::estimateNormals(c.points, o), um::Error);
}

// ---- The defaults must keep correct normals and orient estimated ones outward (issue 20) ----

// Repair with the defaults keeps exact normals bit for bit: the old Up rule flipped the lower
// half of a sphere (37% of the normals).
TEST(PoissonNormalsDefaults, SphereGivenNormalsAreKept)
{
  const umtest::Cloud c = umtest::sphere(40000, um::Vec3(0, 0, 0), 1.0);
  std::vector<um::Vec3> n = c.normals;
  um::NormalReport rep;
  um::orientNormals(c.points, n, um::NormalOptions{}, &rep);
  EXPECT_EQ(fractionOriented(n, c.normals), 1.0);
  EXPECT_EQ(rep.flipped, 0u);
  EXPECT_EQ(rep.kept, c.points.size());
  for (std::size_t i = 0; i < n.size(); ++i)
  {
    ASSERT_NEAR((n[i] - c.normals[i]).norm(), 0.0, 1e-15) << i;
  }
}

TEST(PoissonNormalsDefaults, SphereEstimatedNormalsPointOutward)
{
  const umtest::Cloud c = umtest::sphere(40000, um::Vec3(3, -2, 50), 1.0);
  um::NormalReport rep;
  const std::vector<um::Vec3> n = um::estimateNormals(c.points, um::NormalOptions{}, &rep);
  EXPECT_EQ(rep.replaced, c.points.size());
  EXPECT_EQ(rep.rule, um::NormalOrientation::Up);
  EXPECT_GE(fractionOriented(n, c.normals), 0.9999) << fractionOriented(n, c.normals);
}

// A sphere whose given normals are flipped at random for 10%: those disagree with their
// neighbourhood and are repaired, the others are kept.
TEST(PoissonNormalsDefaults, SphereRandomFlipsAreRepaired)
{
  const umtest::Cloud c = umtest::sphere(20000, um::Vec3(0, 0, 0), 1.0);
  std::vector<um::Vec3> n = c.normals;
  std::mt19937 rng(3);
  std::bernoulli_distribution flip(0.1);
  for (um::Vec3& v : n)
  {
    if (flip(rng))
    {
      v = -v;
    }
  }
  um::orientNormals(c.points, n, um::NormalOptions{});
  EXPECT_EQ(fractionOriented(n, c.normals), 1.0);
}

TEST(PoissonNormalsDefaults, EaveAndBalconyFacesLookingDown)
{
  const umtest::Cloud c = fromScene(umscene::eaveBalconyBuilding(0.1));
  std::size_t down = 0;
  for (const um::Vec3& v : c.normals)
  {
    down += v.z() < -0.5;
  }
  ASSERT_GT(down, 10000u); // floor, eave and balcony undersides
  std::vector<um::Vec3> n = c.normals;
  um::NormalReport rep;
  um::orientNormals(c.points, n, um::NormalOptions{}, &rep);
  EXPECT_EQ(rep.flipped, 0u);
  EXPECT_EQ(fractionOriented(n, c.normals), 1.0);

  const std::vector<um::Vec3> est = um::estimateNormals(c.points, um::NormalOptions{});
  EXPECT_GE(fractionOriented(est, c.normals), 0.995) << fractionOriented(est, c.normals);
}

TEST(PoissonNormalsDefaults, FacadeScanWithViewpoint)
{
  const umscene::P3 vp = umscene::facadeViewpoint();
  const umtest::Cloud c = fromScene(umscene::facadeScan(0.05, vp));
  std::size_t lintel = 0;
  for (const um::Vec3& v : c.normals)
  {
    lintel += v.z() < -0.5;
  }
  ASSERT_GT(lintel, 500u);
  std::vector<um::Vec3> n = c.normals;
  um::NormalReport rep;
  um::orientNormals(c.points, n, um::NormalOptions{}, &rep);
  EXPECT_EQ(rep.flipped, 0u);
  EXPECT_EQ(fractionOriented(n, c.normals), 1.0);

  um::NormalOptions o;
  o.viewpoint = um::Vec3(vp[0], vp[1], vp[2]);
  o.viewpointKnown = true;
  const std::vector<um::Vec3> est = um::estimateNormals(c.points, o, &rep);
  EXPECT_EQ(rep.rule, um::NormalOrientation::Viewpoint);
  EXPECT_GE(fractionOriented(est, c.normals), 0.995) << fractionOriented(est, c.normals);
}

// Explicit Up keeps the given normals too; estimated, it orients the undersides by propagation.
TEST(PoissonNormalsDefaults, ExplicitUpDoesNotFlipUndersides)
{
  const umtest::Cloud c = fromScene(umscene::eaveBalconyBuilding(0.1));
  um::NormalOptions o;
  o.orientation = um::NormalOrientation::Up;
  std::vector<um::Vec3> n = c.normals;
  um::orientNormals(c.points, n, o);
  EXPECT_EQ(fractionOriented(n, c.normals), 1.0);
  const std::vector<um::Vec3> est = um::estimateNormals(c.points, o);
  EXPECT_GE(fractionOriented(est, c.normals), 0.995);
}

TEST(PoissonNormalsDefaults, DeterministicAcrossThreads)
{
  const umtest::Cloud c = fromScene(umscene::eaveBalconyBuilding(0.15));
  expectThreadIndependent(c.points, um::NormalOptions{}, 3);
}

TEST(PoissonNormalsDefaults, BadNormalsGetDefinedResults)
{
  const umtest::Cloud c = umtest::sphere(3000, um::Vec3(0, 0, 0), 1.0);
  // all zero: the same as estimated normals
  std::vector<um::Vec3> zero(c.points.size(), um::Vec3::Zero());
  um::NormalReport rep;
  um::orientNormals(c.points, zero, um::NormalOptions{}, &rep);
  EXPECT_EQ(rep.replaced, c.points.size());
  EXPECT_EQ(zero, um::estimateNormals(c.points, um::NormalOptions{}));
  // all NaN
  std::vector<um::Vec3> nan(c.points.size(), um::Vec3::Constant(std::nan("")));
  um::orientNormals(c.points, nan, um::NormalOptions{});
  EXPECT_EQ(nan, zero);
  // 3 points (fewer than the neighbours), collinear
  std::vector<um::Vec3> three = { { 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 } };
  std::vector<um::Vec3> n3 = um::estimateNormals(three, um::NormalOptions{});
  for (const um::Vec3& v : n3)
  {
    EXPECT_NEAR(v.norm(), 1.0, 1e-12);
  }
  // coincident points
  std::vector<um::Vec3> same(50, um::Vec3(5, 5, 5));
  std::vector<um::Vec3> ns = um::estimateNormals(same, um::NormalOptions{});
  for (const um::Vec3& v : ns)
  {
    EXPECT_NEAR(v.norm(), 1.0, 1e-12);
    EXPECT_TRUE(v.allFinite());
  }
  // a viewpoint on a point: no crash, unit normals
  um::NormalOptions o;
  o.viewpointKnown = true;
  o.viewpoint = c.points[0];
  std::vector<um::Vec3> nv = um::estimateNormals(c.points, o);
  EXPECT_NEAR(nv[0].norm(), 1.0, 1e-12);
}
