// Meshes generated in code for the Hausdorff tests (known answers).
#pragma once

#include "umTypes.h"

#include <cmath>
#include <map>
#include <random>
#include <utility>

namespace umtest
{
using um::Tri;
using um::TriangleMesh;
using um::Vec3;

/// n x n quads (2n^2 triangles) covering [0,size]^2 at height z.
inline TriangleMesh grid(int n, double z, double size = 1.0)
{
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
  {
    for (int i = 0; i <= n; ++i)
    {
      m.points.emplace_back(size * i / n, size * j / n, z);
    }
  }
  auto id = [n](int i, int j) { return static_cast<std::int32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      m.triangles.push_back(Tri{ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      m.triangles.push_back(Tri{ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  return m;
}

/// Regular icosahedron with its 12 vertices on the unit sphere, outward-oriented faces.
inline TriangleMesh icosahedron()
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  const double v[12][3] = { { -1, t, 0 }, { 1, t, 0 }, { -1, -t, 0 }, { 1, -t, 0 }, { 0, -1, t },
    { 0, 1, t }, { 0, -1, -t }, { 0, 1, -t }, { t, 0, -1 }, { t, 0, 1 }, { -t, 0, -1 },
    { -t, 0, 1 } };
  for (const auto& p : v)
  {
    m.points.push_back(Vec3(p[0], p[1], p[2]).normalized());
  }
  const int f[20][3] = { { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 }, { 0, 10, 11 },
    { 1, 5, 9 }, { 5, 11, 4 }, { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 }, { 3, 4, 2 },
    { 3, 2, 6 }, { 3, 6, 8 }, { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 }, { 8, 6, 7 },
    { 9, 8, 1 } };
  for (const auto& t3 : f)
  {
    m.triangles.push_back(Tri{ t3[0], t3[1], t3[2] });
  }
  return m;
}

/// One 1-to-4 subdivision; new midpoints are projected onto the unit sphere when `project`.
inline TriangleMesh subdivide(const TriangleMesh& in, bool project = true)
{
  TriangleMesh m;
  m.points = in.points;
  std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> mids;
  auto mid = [&](std::int32_t a, std::int32_t b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = mids.find(key);
    if (it != mids.end())
    {
      return it->second;
    }
    Vec3 p = 0.5 * (m.points[a] + m.points[b]);
    if (project)
    {
      p.normalize();
    }
    m.points.push_back(p);
    const auto id = static_cast<std::int32_t>(m.points.size() - 1);
    mids.emplace(key, id);
    return id;
  };
  for (const Tri& t : in.triangles)
  {
    const std::int32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    m.triangles.push_back(Tri{ t[0], ab, ca });
    m.triangles.push_back(Tri{ ab, t[1], bc });
    m.triangles.push_back(Tri{ ca, bc, t[2] });
    m.triangles.push_back(Tri{ ab, bc, ca });
  }
  return m;
}

inline TriangleMesh sphere(int levels)
{
  TriangleMesh m = icosahedron();
  for (int i = 0; i < levels; ++i)
  {
    m = subdivide(m, true);
  }
  return m;
}

inline TriangleMesh translated(TriangleMesh m, const Vec3& t)
{
  for (Vec3& p : m.points)
  {
    p += t;
  }
  return m;
}

/// Points (no triangles) uniformly on the unit sphere, plus the given extra directions.
inline TriangleMesh spherePoints(std::size_t n, unsigned seed, const std::vector<Vec3>& extra = {})
{
  TriangleMesh m;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  for (std::size_t i = 0; i < n; ++i)
  {
    m.points.push_back(Vec3(g(rng), g(rng), g(rng)).normalized());
  }
  for (const Vec3& e : extra)
  {
    m.points.push_back(e.normalized());
  }
  return m;
}

/// Random triangle soup in [-1,1]^3 with triangles of size about `size`.
inline TriangleMesh randomSoup(std::size_t n, double size, unsigned seed)
{
  TriangleMesh m;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec3 c(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k)
    {
      m.points.push_back(c + size * Vec3(u(rng), u(rng), u(rng)));
    }
    const auto b = static_cast<std::int32_t>(3 * i);
    m.triangles.push_back(Tri{ b, b + 1, b + 2 });
  }
  return m;
}
} // namespace umtest
