// Test/bench helpers of the decimation core: a PLY reader (the shared one), mesh generators and
// mesh checks. Test code only.
#pragma once

#include "umIcosphere.h"
#include "umTestPly.h"
#include "umTypes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace umtest
{
// The shared bench/test PLY reader (Common/Testing/umTestPly.h): points and fanned faces.
inline um::TriangleMesh readPly(const std::string& path)
{
  return um::readTestPlyMesh(path);
}

inline void writePlyAscii(const std::string& path, const um::TriangleMesh& m)
{
  std::ofstream o(path);
  o << "ply\nformat ascii 1.0\nelement vertex " << m.points.size()
    << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
    << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  o.precision(17);
  for (const auto& p : m.points)
    o << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& t : m.triangles)
    o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

inline std::uint64_t edgeKey(std::int32_t a, std::int32_t b)
{
  if (a > b)
    std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
    static_cast<std::uint32_t>(b);
}

struct EdgeStats
{
  std::size_t edges = 0, boundary = 0, nonManifold = 0;
};

inline EdgeStats edgeStats(const um::TriangleMesh& m)
{
  std::vector<std::uint64_t> keys;
  keys.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      keys.push_back(edgeKey(t[k], t[(k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  EdgeStats s;
  for (std::size_t i = 0; i < keys.size();)
  {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i])
      ++j;
    ++s.edges;
    if (j - i == 1)
      ++s.boundary;
    else if (j - i > 2)
      ++s.nonManifold;
    i = j;
  }
  return s;
}

// Euler characteristic V - E + F of the used part of a mesh.
inline long euler(const um::TriangleMesh& m)
{
  std::set<std::int32_t> used;
  for (const auto& t : m.triangles)
    used.insert(t.begin(), t.end());
  const auto st = edgeStats(m);
  return static_cast<long>(used.size()) - static_cast<long>(st.edges) +
    static_cast<long>(m.triangles.size());
}

// Directed edges used twice in the same direction (inconsistent orientation / folds).
inline std::size_t orientationConflicts(const um::TriangleMesh& m)
{
  std::vector<std::uint64_t> keys;
  keys.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      keys.push_back((static_cast<std::uint64_t>(static_cast<std::uint32_t>(t[k])) << 32) |
        static_cast<std::uint32_t>(t[(k + 1) % 3]));
  std::sort(keys.begin(), keys.end());
  std::size_t n = 0;
  for (std::size_t i = 1; i < keys.size(); ++i)
    n += keys[i] == keys[i - 1];
  return n;
}

inline um::Vec3 faceNormal(const um::TriangleMesh& m, const um::Tri& t)
{
  return (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]);
}

// Squared distance from p to triangle abc (closest point by Voronoi regions).
inline double pointTriangleDist2(
  const um::Vec3& p, const um::Vec3& a, const um::Vec3& b, const um::Vec3& c)
{
  const um::Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0)
    return ap.squaredNorm();
  const um::Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3)
    return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
  {
    const double v = d1 / (d1 - d3);
    return (ap - v * ab).squaredNorm();
  }
  const um::Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6)
    return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
  {
    const double w = d2 / (d2 - d6);
    return (ap - w * ac).squaredNorm();
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
  {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return (bp - w * (c - b)).squaredNorm();
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return (ap - ab * v - ac * w).squaredNorm();
}

// Welded vertex table for generators.
struct Welder
{
  um::TriangleMesh mesh;
  std::map<std::array<long long, 3>, std::int32_t> index;
  double quant = 1e9;
  std::int32_t add(const um::Vec3& p)
  {
    const std::array<long long, 3> k{ std::llround(p.x() * quant), std::llround(p.y() * quant),
      std::llround(p.z() * quant) };
    auto it = index.find(k);
    if (it != index.end())
      return it->second;
    const auto i = static_cast<std::int32_t>(mesh.points.size());
    mesh.points.push_back(p);
    index.emplace(k, i);
    return i;
  }
};

// Cube [-1,1]^3, each face an n x n grid of quads split in two; outward orientation.
inline um::TriangleMesh subdividedCube(int n)
{
  Welder w;
  for (int axis = 0; axis < 3; ++axis)
    for (int sgn = -1; sgn <= 1; sgn += 2)
    {
      const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
      auto pt = [&](int i, int j)
      {
        um::Vec3 p;
        p[axis] = sgn;
        p[ua] = -1.0 + 2.0 * i / n;
        p[va] = -1.0 + 2.0 * j / n;
        return w.add(p);
      };
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
        {
          const std::int32_t a = pt(i, j), b = pt(i + 1, j), c = pt(i + 1, j + 1), d = pt(i, j + 1);
          // (ua x va) = axis direction; flip for negative side
          if (sgn > 0)
          {
            w.mesh.triangles.push_back({ a, b, c });
            w.mesh.triangles.push_back({ a, c, d });
          }
          else
          {
            w.mesh.triangles.push_back({ a, c, b });
            w.mesh.triangles.push_back({ a, d, c });
          }
        }
    }
  return w.mesh;
}

// Grid over [0,sx]x[0,sy] with nx x ny cells, z = height(x,y).
template <class H>
um::TriangleMesh grid(int nx, int ny, double sx, double sy, H&& height)
{
  um::TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
    {
      const double x = sx * i / nx, y = sy * j / ny;
      m.points.emplace_back(x, y, height(x, y));
    }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
    {
      if ((i + j) % 2)
      {
        m.triangles.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
        m.triangles.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
      }
      else
      {
        m.triangles.push_back({ id(i, j), id(i + 1, j), id(i, j + 1) });
        m.triangles.push_back({ id(i + 1, j), id(i + 1, j + 1), id(i, j + 1) });
      }
    }
  return m;
}

// The shared test icosphere (Common/umIcosphere.h): radius 1, 20 * 4^levels faces.
inline um::TriangleMesh icosphere(int levels)
{
  return um::makeIcosphere(levels);
}
} // namespace umtest
