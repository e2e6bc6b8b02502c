// Meshes generated in code for the feature-measure tests (known creases, normals, offsets).
#pragma once

#include "umGridMesh.h"
#include "umTypes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>

namespace umtest
{
using um::Tri;
using um::TriangleMesh;
using um::Vec3;

/// Options of box(): the surface of [lo, hi]^3 as a welded n x n grid per side.
struct BoxOptions
{
  int n = 10;                 ///< quads per side of each face
  double lo = 0, hi = 1;      ///< the box is [lo, hi]^3
  bool flipDiagonals = false; ///< the other diagonal in every quad (a re-tessellation)
  bool openTop = false;       ///< no face at z = hi (an open box: its rim is a boundary)
  double fillet = 0;          ///< > 0: edges and corners rounded with this radius (model units)
};

/// A box with outward-oriented triangles. With a fillet, every lattice point p of the surface
/// moves to c + fillet * (p - c) / |p - c|, c its closest point of the inner box shrunk by the
/// fillet: the faces stay flat, the edges become quarter cylinders, the corners eighth spheres.
inline TriangleMesh box(const BoxOptions& o)
{
  TriangleMesh m;
  const int n = o.n;
  std::map<long, std::int32_t> ids;
  auto point = [&](int i, int j, int k)
  {
    const long key = (static_cast<long>(i) * (n + 1) + j) * (n + 1) + k;
    auto it = ids.find(key);
    if (it != ids.end())
    {
      return it->second;
    }
    const double d = o.hi - o.lo;
    Vec3 p(o.lo + d * i / n, o.lo + d * j / n, o.lo + d * k / n);
    if (o.fillet > 0)
    {
      const Vec3 c =
        p.cwiseMax(Vec3::Constant(o.lo + o.fillet)).cwiseMin(Vec3::Constant(o.hi - o.fillet));
      const Vec3 r = p - c;
      if (r.norm() > 0)
      {
        p = c + o.fillet * r.normalized();
      }
    }
    const std::int32_t id = static_cast<std::int32_t>(m.points.size());
    m.points.push_back(p);
    ids[key] = id;
    return id;
  };
  for (int axis = 0; axis < 3; ++axis)
  {
    for (int side = 0; side < 2; ++side)
    {
      if (o.openTop && axis == 2 && side == 1)
      {
        continue;
      }
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      // e_u x e_v = e_axis: counter-clockwise seen from outside when side == 1.
      const bool reverse = side == 0;
      for (int a = 0; a < n; ++a)
      {
        for (int b = 0; b < n; ++b)
        {
          auto corner = [&](int da, int db)
          {
            int c[3];
            c[axis] = side * n;
            c[u] = a + da;
            c[v] = b + db;
            return point(c[0], c[1], c[2]);
          };
          const std::int32_t p00 = corner(0, 0), p10 = corner(1, 0), p11 = corner(1, 1),
                             p01 = corner(0, 1);
          Tri t1{ p00, p10, p11 }, t2{ p00, p11, p01 };
          if (o.flipDiagonals)
          {
            t1 = Tri{ p00, p10, p01 };
            t2 = Tri{ p10, p11, p01 };
          }
          if (reverse)
          {
            std::swap(t1[1], t1[2]);
            std::swap(t2[1], t2[2]);
          }
          m.triangles.push_back(t1);
          m.triangles.push_back(t2);
        }
      }
    }
  }
  return m;
}

/// n x n quads over [0,1]^2 in the plane z = 0, normal +z, turned by `degrees` about the line
/// y = 0.5, z = 0 (the x direction).
inline TriangleMesh tiltedPlane(int n, double degrees)
{
  const double a = degrees * 3.14159265358979323846 / 180.0;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
  return um::makeGrid(n, n,
    [&](int i, int j)
    {
      const Vec3 p(static_cast<double>(i) / n, static_cast<double>(j) / n - 0.5, 0.0);
      return Vec3(rot * p + Vec3(0, 0.5, 0));
    });
}

/// Flags of the points of a box() that lie on its edges (two coordinates at lo or hi).
inline std::vector<std::uint8_t> boxEdgeFlags(const TriangleMesh& m, double lo, double hi)
{
  std::vector<std::uint8_t> f(m.points.size(), 0);
  for (std::size_t i = 0; i < m.points.size(); ++i)
  {
    int onSide = 0;
    for (int k = 0; k < 3; ++k)
    {
      onSide += (std::abs(m.points[i][k] - lo) < 1e-12 || std::abs(m.points[i][k] - hi) < 1e-12);
    }
    f[i] = onSide >= 2;
  }
  return f;
}
/// Distance of p to the nearest of the 12 edges of the unit cube [0,1]^3.
inline double unitCubeEdgeDistance(const Vec3& p)
{
  double d = 1e30;
  for (int a = 0; a < 3; ++a)
  {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (double cu : { 0.0, 1.0 })
    {
      for (double cv : { 0.0, 1.0 })
      {
        d = std::min(d, std::hypot(p[u] - cu, p[v] - cv));
      }
    }
  }
  return d;
}
} // namespace umtest
