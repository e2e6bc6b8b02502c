// Exact closest point on a triangle / segment (plain C++17 + Eigen, header-only, no VTK).
//
// Used by um::TriangleBVH for every leaf test; kept inline so the query loop can inline it.
#pragma once

#include "umTypes.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace um
{
/// Closest point on the segment [a,b] to p. A zero-length segment is the point a.
///
/// @param[in] p  query point
/// @param[in] a  first end
/// @param[in] b  second end
/// @return the closest point, never NaN for finite input
inline Vec3 closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b)
{
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  if (!(l2 > 0.0))
  {
    return a;
  }
  double t = (p - a).dot(ab) / l2;
  t = std::min(1.0, std::max(0.0, t));
  return a + t * ab;
}

/// Closest point on the boundary (three edges) of the triangle (a,b,c) to p.
/// @return squared distance; `closest` receives the point
inline double closestPointOnTriangleEdges(
  const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& closest)
{
  Vec3 best = closestPointOnSegment(p, a, b);
  double bestD2 = (p - best).squaredNorm();
  const Vec3 q1 = closestPointOnSegment(p, b, c);
  const double d1 = (p - q1).squaredNorm();
  if (d1 < bestD2)
  {
    bestD2 = d1;
    best = q1;
  }
  const Vec3 q2 = closestPointOnSegment(p, c, a);
  const double d2 = (p - q2).squaredNorm();
  if (d2 < bestD2)
  {
    bestD2 = d2;
    best = q2;
  }
  closest = best;
  return bestD2;
}

/// Closest point on the (closed, filled) triangle (a,b,c) to p, with its squared distance.
///
/// Voronoi-region method of Ericson (Real-Time Collision Detection, 5.1.5), with every division
/// guarded. A degenerate triangle (zero or near-zero area: |ab x ac|^2 <= 1e-24 * (longest
/// edge)^4, i.e. height below about 1e-12 of its length) is treated as the union of its three
/// edges, so a segment-like triangle gives segment distances and a point-like one the point
/// distance. Never returns NaN for finite input.
///
/// @param[in] p  query point
/// @param[in] a,b,c  triangle corners
/// @param[out] closest  the closest point of the triangle
/// @return squared distance |p - closest|^2
///
/// \bug Interior-region results of slivers just above the degeneracy threshold carry the
/// conditioning of the barycentric solve (error grows like eps * length^2 / area); the
/// returned point is still on the triangle, so the distance is never underestimated by more
/// than rounding.
inline double closestPointOnTriangle(
  const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3& closest)
{
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 n = ab.cross(ac);
  const double nn = n.squaredNorm();
  const double lmax = std::max(ab.squaredNorm(), std::max(ac.squaredNorm(), (c - b).squaredNorm()));
  if (!(nn > 1e-24 * lmax * lmax))
  {
    // Degenerate: the triangle is (numerically) a segment or a point.
    return closestPointOnTriangleEdges(p, a, b, c, closest);
  }

  auto ratio = [](double num, double den)
  {
    const double t = den > 0.0 ? num / den : 0.0;
    return std::min(1.0, std::max(0.0, t));
  };

  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    closest = a; // vertex region A
    return ap.squaredNorm();
  }
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
  {
    closest = b; // vertex region B
    return bp.squaredNorm();
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    closest = a + ratio(d1, d1 - d3) * ab; // edge region AB
    return (p - closest).squaredNorm();
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
  {
    closest = c; // vertex region C
    return cp.squaredNorm();
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    closest = a + ratio(d2, d2 - d6) * ac; // edge region AC
    return (p - closest).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
  {
    closest = b + ratio(d4 - d3, (d4 - d3) + (d5 - d6)) * (c - b); // edge region BC
    return (p - closest).squaredNorm();
  }
  // Face region: orthogonal projection onto the plane.
  const double denom = va + vb + vc;
  if (!(denom > 0.0))
  {
    return closestPointOnTriangleEdges(p, a, b, c, closest); // only reachable through rounding
  }
  double v = vb / denom;
  double w = vc / denom;
  v = std::min(1.0, std::max(0.0, v));
  w = std::min(1.0 - v, std::max(0.0, w));
  closest = a + v * ab + w * ac;
  return (p - closest).squaredNorm();
}

/// Squared distance from p to the triangle (a,b,c); see closestPointOnTriangle().
inline double pointTriangleDistanceSquared(
  const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
  Vec3 q;
  return closestPointOnTriangle(p, a, b, c, q);
}
} // namespace um
