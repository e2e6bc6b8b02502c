// Point-triangle distance: Voronoi regions, degenerate triangles, random cases vs an
// independent long-double reference (plane projection + inside test, else the three edges).
#include "umPointTriangle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using um::Vec3;
using V3L = Eigen::Matrix<long double, 3, 1>;

long double segDist2L(const V3L& p, const V3L& a, const V3L& b)
{
  const V3L ab = b - a;
  const long double l2 = ab.squaredNorm();
  long double t = l2 > 0 ? (p - a).dot(ab) / l2 : 0;
  t = std::min<long double>(1, std::max<long double>(0, t));
  return (p - (a + t * ab)).squaredNorm();
}

/// Independent reference: if the orthogonal projection is inside (all three edge tests agree
/// with the normal), the plane distance; otherwise the nearest of the three edges.
double referenceDistance(const Vec3& pd, const Vec3& ad, const Vec3& bd, const Vec3& cd)
{
  const V3L p = pd.cast<long double>(), a = ad.cast<long double>(), b = bd.cast<long double>(),
            c = cd.cast<long double>();
  const V3L n = (b - a).cross(c - a);
  const long double nn = n.squaredNorm();
  long double best = std::min(segDist2L(p, a, b), std::min(segDist2L(p, b, c), segDist2L(p, c, a)));
  if (nn > 0)
  {
    const V3L q = p - n * (n.dot(p - a) / nn);
    const bool inside = n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 &&
      n.dot((a - c).cross(q - c)) >= 0;
    if (inside)
    {
      best = std::min(best, (p - q).squaredNorm());
    }
  }
  return static_cast<double>(std::sqrt(best));
}

double dist(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3* q = nullptr)
{
  Vec3 cp;
  const double d2 = um::closestPointOnTriangle(p, a, b, c, cp);
  EXPECT_TRUE(std::isfinite(d2));
  EXPECT_TRUE(cp.allFinite());
  EXPECT_NEAR(d2, (p - cp).squaredNorm(), 1e-12 * (1 + d2));
  if (q)
  {
    *q = cp;
  }
  return std::sqrt(d2);
}

const Vec3 A(0, 0, 0), B(1, 0, 0), C(0, 1, 0);
} // namespace

TEST(HausdorffPointTriangle, FaceRegion)
{
  Vec3 q;
  EXPECT_DOUBLE_EQ(dist(Vec3(0.2, 0.3, 0.5), A, B, C, &q), 0.5);
  EXPECT_NEAR((q - Vec3(0.2, 0.3, 0)).norm(), 0, 1e-15);
  EXPECT_DOUBLE_EQ(dist(Vec3(0.2, 0.3, -2), A, B, C), 2.0);
  EXPECT_EQ(dist(Vec3(0.25, 0.25, 0), A, B, C), 0.0); // on the triangle
}

TEST(HausdorffPointTriangle, VertexRegions)
{
  Vec3 q;
  EXPECT_DOUBLE_EQ(dist(Vec3(-1, -1, 0), A, B, C, &q), std::sqrt(2.0));
  EXPECT_EQ(q, A);
  EXPECT_DOUBLE_EQ(dist(Vec3(2, -1, 1), A, B, C, &q), std::sqrt(3.0));
  EXPECT_EQ(q, B);
  EXPECT_DOUBLE_EQ(dist(Vec3(-0.5, 2, 1), A, B, C, &q), 1.5);
  EXPECT_EQ(q, C);
}

TEST(HausdorffPointTriangle, EdgeRegions)
{
  Vec3 q;
  EXPECT_DOUBLE_EQ(dist(Vec3(0.5, -1, 0.3), A, B, C, &q), std::sqrt(1.09)); // AB
  EXPECT_NEAR((q - Vec3(0.5, 0, 0)).norm(), 0, 1e-15);
  EXPECT_DOUBLE_EQ(dist(Vec3(-2, 0.25, 0), A, B, C, &q), 2.0); // AC
  EXPECT_NEAR((q - Vec3(0, 0.25, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(dist(Vec3(1, 1, 0), A, B, C, &q), std::sqrt(0.5), 1e-15); // BC
  EXPECT_NEAR((q - Vec3(0.5, 0.5, 0)).norm(), 0, 1e-15);
}

TEST(HausdorffPointTriangle, DegenerateTriangles)
{
  // Collinear: a segment from (0,0,0) to (2,0,0).
  const Vec3 s0(0, 0, 0), s1(1, 0, 0), s2(2, 0, 0);
  EXPECT_DOUBLE_EQ(dist(Vec3(1.5, 1, 0), s0, s1, s2), 1.0);
  EXPECT_DOUBLE_EQ(dist(Vec3(1.5, 1, 0), s2, s0, s1), 1.0);
  EXPECT_DOUBLE_EQ(dist(Vec3(3, 0, 0), s1, s2, s0), 1.0);
  EXPECT_DOUBLE_EQ(dist(Vec3(-3, 4, 0), s0, s2, s1), 5.0);
  // Two equal corners: a segment.
  EXPECT_DOUBLE_EQ(dist(Vec3(0.5, 0, 2), s0, s0, s1), 2.0);
  EXPECT_DOUBLE_EQ(dist(Vec3(0.5, 0, 2), s1, s0, s0), 2.0);
  // A point.
  const Vec3 p(1, 1, 1);
  EXPECT_DOUBLE_EQ(dist(Vec3(1, 1, 3), p, p, p), 2.0);
  EXPECT_EQ(dist(p, p, p, p), 0.0);
  // Needle: third corner 1e-14 off the segment.
  EXPECT_NEAR(dist(Vec3(0.5, 1, 0), s0, s1, Vec3(0.5, 1e-14, 0)), 1.0, 1e-13);
  EXPECT_NEAR(dist(Vec3(0.5, 0, 1), s0, s1, Vec3(0.5, 1e-14, 0)), 1.0, 1e-13);
  // Tiny but well-shaped triangles are not degenerate.
  const double e = 1e-9;
  EXPECT_NEAR(dist(Vec3(0.2 * e, 0.2 * e, e), A, e * B, e * C), e, 1e-22);
}

TEST(HausdorffPointTriangle, RandomAgainstReference)
{
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int i = 0; i < 200000; ++i)
  {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p = 2.0 * Vec3(u(rng), u(rng), u(rng));
    worst = std::max(worst, std::abs(dist(p, a, b, c) - referenceDistance(p, a, b, c)));
  }
  EXPECT_LT(worst, 1e-13);
}

TEST(HausdorffPointTriangle, RandomDegenerateAgainstReference)
{
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int i = 0; i < 100000; ++i)
  {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const Vec3 p = 2.0 * Vec3(u(rng), u(rng), u(rng));
    Vec3 c;
    switch (i % 4)
    {
      case 0:
        c = a + u(rng) * (b - a);
        break; // collinear (up to rounding)
      case 1:
        c = a;
        break; // repeated corner
      case 2:
        c = b + 1e-15 * Vec3(u(rng), u(rng), u(rng));
        break; // near-repeated
      default:
        c = a + 1e-13 * (b - a).unitOrthogonal();
        break; // needle
    }
    const double got = dist(p, a, b, c);
    const double want = referenceDistance(p, a, b, c);
    worst = std::max(worst, std::abs(got - want));
    const double pointCase = dist(p, a, a, a);
    EXPECT_DOUBLE_EQ(pointCase, (p - a).norm());
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(HausdorffPointTriangle, ClosestPointIsOnTheTriangle)
{
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 20000; ++i)
  {
    const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    const Vec3 p = 3.0 * Vec3(u(rng), u(rng), u(rng));
    Vec3 q;
    um::closestPointOnTriangle(p, a, b, c, q);
    EXPECT_LT(referenceDistance(q, a, b, c), 1e-14);
  }
}
