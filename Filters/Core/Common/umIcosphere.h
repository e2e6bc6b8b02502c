// The icosphere of the tests: one mesh generator for every test that needs a closed, smooth,
// evenly meshed surface with known answers (radius 1, centre 0).
#pragma once

#include "umTypes.h"

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace um
{
/// The regular icosahedron with its 12 vertices on the unit sphere, subdivided `levels` times
/// 1-to-4 with the new edge midpoints pushed onto the sphere: 20 * 4^levels outward-facing
/// triangles, 10 * 4^levels + 2 vertices. Deterministic (vertex and triangle order included).
/// @param levels number of subdivisions (0: the icosahedron)
inline TriangleMesh makeIcosphere(int levels)
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.points = { { -1, t, 0 }, { 1, t, 0 }, { -1, -t, 0 }, { 1, -t, 0 }, { 0, -1, t }, { 0, 1, t },
    { 0, -1, -t }, { 0, 1, -t }, { t, 0, -1 }, { t, 0, 1 }, { -t, 0, -1 }, { -t, 0, 1 } };
  for (Vec3& p : m.points)
  {
    p.normalize();
  }
  m.triangles = { { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 }, { 0, 10, 11 }, { 1, 5, 9 },
    { 5, 11, 4 }, { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 }, { 3, 4, 2 }, { 3, 2, 6 },
    { 3, 6, 8 }, { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 }, { 8, 6, 7 }, { 9, 8, 1 } };
  for (int l = 0; l < levels; ++l)
  {
    std::unordered_map<std::uint64_t, std::int32_t> mid;
    auto midpoint = [&](std::int32_t a, std::int32_t b)
    {
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
        static_cast<std::uint32_t>(std::max(a, b));
      const auto it = mid.find(key);
      if (it != mid.end())
      {
        return it->second;
      }
      const auto i = static_cast<std::int32_t>(m.points.size());
      m.points.push_back((m.points[a] + m.points[b]).normalized());
      mid.emplace(key, i);
      return i;
    };
    std::vector<Tri> next;
    next.reserve(4 * m.triangles.size());
    for (const Tri& f : m.triangles)
    {
      const std::int32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]),
                         c = midpoint(f[2], f[0]);
      next.push_back({ f[0], a, c });
      next.push_back({ f[1], b, a });
      next.push_back({ f[2], c, b });
      next.push_back({ a, b, c });
    }
    m.triangles.swap(next);
  }
  return m;
}
} // namespace um
