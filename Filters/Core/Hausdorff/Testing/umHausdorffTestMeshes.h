// Meshes generated in code for the Hausdorff tests (known answers).
#pragma once

#include "umGridMesh.h"
#include "umIcosphere.h"
#include "umTypes.h"

#include <cmath>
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
  return um::makeGrid(n, n, [&](int i, int j) { return Vec3(size * i / n, size * j / n, z); });
}

/// The shared test icosphere (Common/umIcosphere.h): the regular icosahedron on the unit sphere.
inline TriangleMesh icosahedron()
{
  return um::makeIcosphere(0);
}

/// The icosahedron subdivided `levels` times on the unit sphere (20 * 4^levels triangles).
inline TriangleMesh sphere(int levels)
{
  return um::makeIcosphere(levels);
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
