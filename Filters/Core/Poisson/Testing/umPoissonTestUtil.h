// Helpers of the Poisson tests: synthetic clouds and mesh topology checks.
#pragma once

#include "umTypes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace umtest
{
struct Cloud
{
  std::vector<um::Vec3> points, normals;
};

/// Fibonacci sphere (deterministic, near-uniform).
inline Cloud sphere(std::size_t n, const um::Vec3& c, double r)
{
  Cloud cl;
  const double ga = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i)
  {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double rr = std::sqrt(std::max(0.0, 1 - z * z));
    const double th = ga * i;
    const um::Vec3 d(rr * std::cos(th), rr * std::sin(th), z);
    cl.points.push_back(c + r * d);
    cl.normals.push_back(d);
  }
  return cl;
}

/// Axis-aligned box surface sampled on a regular grid of spacing `step` per face.
inline Cloud box(const um::Vec3& lo, const um::Vec3& hi, double step)
{
  Cloud cl;
  for (int a = 0; a < 3; ++a)
  {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const int nu = static_cast<int>(std::round((hi[u] - lo[u]) / step));
    const int nv = static_cast<int>(std::round((hi[v] - lo[v]) / step));
    for (int side = 0; side < 2; ++side)
    {
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j)
        {
          um::Vec3 p;
          p[a] = side ? hi[a] : lo[a];
          p[u] = lo[u] + (hi[u] - lo[u]) * i / nu;
          p[v] = lo[v] + (hi[v] - lo[v]) * j / nv;
          um::Vec3 n = um::Vec3::Zero();
          n[a] = side ? 1 : -1;
          cl.points.push_back(p);
          cl.normals.push_back(n);
        }
    }
  }
  return cl;
}

struct Topology
{
  bool closed = true;         ///< every undirected edge in exactly two faces
  bool oriented = true;       ///< every directed edge exactly once
  bool vertexManifold = true; ///< the faces around each vertex form one fan
  std::size_t boundaryEdges = 0, nonManifoldEdges = 0, degenerate = 0;
  double signedVolume = 0;
};

inline Topology topology(const um::TriangleMesh& m)
{
  Topology t;
  std::map<std::pair<int, int>, int> directed;
  for (const um::Tri& f : m.triangles)
  {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2])
    {
      ++t.degenerate;
    }
    for (int k = 0; k < 3; ++k)
    {
      ++directed[{ f[k], f[(k + 1) % 3] }];
    }
    const um::Vec3 &a = m.points[f[0]], &b = m.points[f[1]], &c = m.points[f[2]];
    t.signedVolume += a.dot(b.cross(c)) / 6.0;
  }
  for (const auto& e : directed)
  {
    if (e.second != 1)
    {
      t.oriented = false;
    }
    const auto rev = directed.find({ e.first.second, e.first.first });
    const int total = e.second + (rev == directed.end() ? 0 : rev->second);
    if (total == 1)
    {
      ++t.boundaryEdges;
      t.closed = false;
    }
    else if (total != 2)
    {
      ++t.nonManifoldEdges;
      t.closed = false;
    }
  }
  // vertex manifoldness: around each vertex, the opposite edges form a single cycle
  std::vector<std::vector<std::pair<int, int>>> ring(m.points.size());
  for (const um::Tri& f : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ring[f[k]].push_back({ f[(k + 1) % 3], f[(k + 2) % 3] });
    }
  }
  for (auto& r : ring)
  {
    if (r.empty())
    {
      continue;
    }
    std::map<int, int> next;
    for (auto& e : r)
    {
      next[e.first] = e.second;
    }
    int start = r[0].first, cur = start;
    std::size_t steps = 0;
    do
    {
      auto it = next.find(cur);
      if (it == next.end())
      {
        break;
      }
      cur = it->second;
      ++steps;
    } while (cur != start && steps <= r.size());
    if (steps != r.size())
    {
      t.vertexManifold = false;
    }
  }
  return t;
}
} // namespace umtest
