// Quadric error metric of the decimator: the quadric of a set of planes, the optimal placement
// of a pair and the triangle quality bound. Internal to um_decimate (see umDecimate.h).
#pragma once

#include "umTypes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace um
{
namespace detail
{
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Quadric
{
  // xx xy xz xw yy yz yw zz zw ww
  double q[10];

  void setZero()
  {
    for (double& v : q)
    {
      v = 0;
    }
  }
  void addPlane(const Vec3& n, double d, double w)
  {
    const double a = n.x(), b = n.y(), c = n.z();
    q[0] += w * a * a;
    q[1] += w * a * b;
    q[2] += w * a * c;
    q[3] += w * a * d;
    q[4] += w * b * b;
    q[5] += w * b * c;
    q[6] += w * b * d;
    q[7] += w * c * c;
    q[8] += w * c * d;
    q[9] += w * d * d;
  }
  void add(const Quadric& o)
  {
    for (int i = 0; i < 10; ++i)
    {
      q[i] += o.q[i];
    }
  }
  double eval(const Vec3& p) const
  {
    const double x = p.x(), y = p.y(), z = p.z();
    return x * (q[0] * x + 2 * (q[1] * y + q[2] * z + q[3])) +
      y * (q[4] * y + 2 * (q[5] * z + q[6])) + z * (q[7] * z + 2 * q[8]) + q[9];
  }
};

inline Quadric sum(const Quadric& a, const Quadric& b)
{
  Quadric r;
  for (int i = 0; i < 10; ++i)
  {
    r.q[i] = a.q[i] + b.q[i];
  }
  return r;
}

// Optimal placement of a pair with summed quadric Q and endpoint positions pa, pb.
// Returns the cost (>= 0) and writes the placement.
inline double optimalPlacement(const Quadric& Q, const Vec3& pa, const Vec3& pb, Vec3& out)
{
  const double* q = Q.q;
  const double ca = std::max(0.0, Q.eval(pa));
  const double cb = std::max(0.0, Q.eval(pb));
  const Vec3 d = pb - pa;
  const double len2 = d.squaredNorm();
  const double tr = q[0] + q[4] + q[7];
  const double tol = 1e-12 * tr * len2;
  // Endpoint candidate (lower cost, ties -> a).
  const bool preferA = ca <= cb;
  const double cEnd = preferA ? ca : cb;

  // 3x3 solve by cofactors: A p = -b.
  const double a00 = q[0], a01 = q[1], a02 = q[2], a11 = q[4], a12 = q[5], a22 = q[7];
  const double c00 = a11 * a22 - a12 * a12;
  const double c01 = a02 * a12 - a01 * a22;
  const double c02 = a01 * a12 - a02 * a11;
  const double det = a00 * c00 + a01 * c01 + a02 * c02;
  bool haveOpt = false;
  Vec3 p;
  double cOpt = kInf;
  if (tr > 0 && std::abs(det) > 1e-10 * tr * tr * tr)
  {
    const double c11 = a00 * a22 - a02 * a02;
    const double c12 = a01 * a02 - a00 * a12;
    const double c22 = a00 * a11 - a01 * a01;
    const double bx = -q[3], by = -q[6], bz = -q[8];
    const double inv = 1.0 / det;
    p = Vec3((c00 * bx + c01 * by + c02 * bz) * inv, (c01 * bx + c11 * by + c12 * bz) * inv,
      (c02 * bx + c12 * by + c22 * bz) * inv);
    const Vec3 mid = 0.5 * (pa + pb);
    if (p.allFinite() && (p - mid).squaredNorm() <= 16.0 * len2)
    {
      haveOpt = true;
      cOpt = std::max(0.0, Q.eval(p));
    }
  }
  if (!haveOpt)
  {
    // Minimum along the segment.
    const Vec3 Aa(a00 * pa.x() + a01 * pa.y() + a02 * pa.z() + q[3],
      a01 * pa.x() + a11 * pa.y() + a12 * pa.z() + q[6],
      a02 * pa.x() + a12 * pa.y() + a22 * pa.z() + q[8]);
    const Vec3 Ad(a00 * d.x() + a01 * d.y() + a02 * d.z(), a01 * d.x() + a11 * d.y() + a12 * d.z(),
      a02 * d.x() + a12 * d.y() + a22 * d.z());
    const double dAd = d.dot(Ad);
    if (dAd > 1e-14 * tr * len2)
    {
      const double t = -d.dot(Aa) / dAd;
      if (t > 0 && t < 1)
      {
        p = pa + t * d;
        cOpt = std::max(0.0, Q.eval(p));
        haveOpt = true;
      }
    }
  }
  if (!haveOpt || cEnd <= cOpt + tol)
  {
    out = preferA ? pa : pb;
    return cEnd;
  }
  out = p;
  return cOpt;
}

// The point of the segment pa-pb minimising v^T Q v (an endpoint when no interior point is
// cheaper); returns the cost (>= 0) and writes the placement.
inline double segmentPlacement(const Quadric& Q, const Vec3& pa, const Vec3& pb, Vec3& out)
{
  const double* q = Q.q;
  const double ca = std::max(0.0, Q.eval(pa));
  const double cb = std::max(0.0, Q.eval(pb));
  out = ca <= cb ? pa : pb;
  double best = std::min(ca, cb);
  const Vec3 d = pb - pa;
  const Vec3 Aa(q[0] * pa.x() + q[1] * pa.y() + q[2] * pa.z() + q[3],
    q[1] * pa.x() + q[4] * pa.y() + q[5] * pa.z() + q[6],
    q[2] * pa.x() + q[5] * pa.y() + q[7] * pa.z() + q[8]);
  const Vec3 Ad(q[0] * d.x() + q[1] * d.y() + q[2] * d.z(),
    q[1] * d.x() + q[4] * d.y() + q[5] * d.z(), q[2] * d.x() + q[5] * d.y() + q[7] * d.z());
  const double dAd = d.dot(Ad);
  const double tr = q[0] + q[4] + q[7];
  if (dAd > 1e-14 * tr * d.squaredNorm())
  {
    const double t = -d.dot(Aa) / dAd;
    if (t > 0 && t < 1)
    {
      const Vec3 p = pa + t * d;
      const double c = std::max(0.0, Q.eval(p));
      if (c < best - 1e-12 * tr * d.squaredNorm())
      {
        out = p;
        best = c;
      }
    }
  }
  return best;
}

inline double triQuality(const Vec3& a, const Vec3& b, const Vec3& c, double area2)
{
  const double s = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return s > 0 ? 2.0 * std::sqrt(3.0) * area2 / s : 0.0; // area2 = 2*area
}
} // namespace detail
} // namespace um
