// Triangle meshes made in code for the feature-line tests: the surface of a voxel solid (a box
// with recessed windows: exact creases on mesh edges, known corners), the same rounded and made
// noisy like a Poisson mesh, a noisy flat plane and a smooth sphere.
#pragma once

#include "umFeaturesSyntheticBuilding.h" // Rng, Segment
#include "umTypes.h"

#include <array>
#include <cmath>
#include <functional>
#include <unordered_map>
#include <vector>

namespace umtest
{
/// Boundary of the solid made of the voxels (i, j, k) in [0,n)^3 with solid(i, j, k), voxel size
/// h, origin at 0: two triangles per exposed voxel face, vertices shared, outward oriented.
inline um::TriangleMesh voxelSurface(
  const std::array<int, 3>& n, double h, const std::function<bool(int, int, int)>& solid)
{
  um::TriangleMesh m;
  std::unordered_map<std::int64_t, std::int32_t> ids;
  auto vertex = [&](int i, int j, int k)
  {
    const std::int64_t key = (std::int64_t(i) * (n[1] + 1) + j) * (n[2] + 1) + k;
    auto it = ids.find(key);
    if (it != ids.end())
      return it->second;
    const std::int32_t id = static_cast<std::int32_t>(m.points.size());
    m.points.emplace_back(i * h, j * h, k * h);
    ids.emplace(key, id);
    return id;
  };
  auto at = [&](int i, int j, int k)
  { return i >= 0 && j >= 0 && k >= 0 && i < n[0] && j < n[1] && k < n[2] && solid(i, j, k); };
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k)
      {
        if (!solid(i, j, k))
          continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side)
          {
            int d[3] = { 0, 0, 0 };
            d[axis] = side ? 1 : -1;
            if (at(i + d[0], j + d[1], k + d[2]))
              continue;
            // the face's four corners, counter-clockwise seen from outside
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            std::array<int, 3> c[4];
            for (int q = 0; q < 4; ++q)
            {
              c[q] = { i, j, k };
              c[q][axis] += side;
            }
            c[1][a1] += 1;
            c[2][a1] += 1;
            c[2][a2] += 1;
            c[3][a2] += 1;
            std::int32_t v[4];
            for (int q = 0; q < 4; ++q)
              v[q] = vertex(c[q][0], c[q][1], c[q][2]);
            if (side)
            {
              m.triangles.push_back({ v[0], v[1], v[2] });
              m.triangles.push_back({ v[0], v[2], v[3] });
            }
            else
            {
              m.triangles.push_back({ v[0], v[2], v[1] });
              m.triangles.push_back({ v[0], v[3], v[2] });
            }
          }
      }
  return m;
}

struct BoxWithWindows
{
  um::TriangleMesh mesh;
  std::vector<Segment> creases;
  std::vector<um::Vec3> boxCorners, windowCorners;
  double h = 0;
};

/// Box [0,8]x[0,5]x[0,4] with three windows 1.2 x 1.4, recessed by `recess` into each long wall
/// (y = 0 and y = 5), as a voxel surface of voxel size h (h must divide 0.1).
inline BoxWithWindows makeBoxWithWindows(double h = 0.1, double recess = 0.3)
{
  const double L = 8, W = 5, H = 4, z0 = 1.3, z1 = 2.7;
  const double wx[3][2] = { { 1.0, 2.2 }, { 3.4, 4.6 }, { 5.8, 7.0 } };
  BoxWithWindows b;
  b.h = h;
  const std::array<int, 3> n{ int(std::lround(L / h)), int(std::lround(W / h)),
    int(std::lround(H / h)) };
  b.mesh = voxelSurface(n, h,
    [&](int i, int j, int k)
    {
      const double x = (i + 0.5) * h, y = (j + 0.5) * h, z = (k + 0.5) * h;
      if (z > z0 && z < z1 && (y < recess || y > W - recess))
        for (const auto& w : wx)
          if (x > w[0] && x < w[1])
            return false;
      return true;
    });
  using um::Vec3;
  auto seg = [&](const Vec3& a, const Vec3& c) { b.creases.push_back({ a, c }); };
  for (double x : { 0.0, L })
    for (double y : { 0.0, W })
    {
      seg(Vec3(x, y, 0), Vec3(x, y, H));
      for (double z : { 0.0, H })
        b.boxCorners.emplace_back(x, y, z);
    }
  for (double z : { 0.0, H })
  {
    seg(Vec3(0, 0, z), Vec3(L, 0, z));
    seg(Vec3(0, W, z), Vec3(L, W, z));
    seg(Vec3(0, 0, z), Vec3(0, W, z));
    seg(Vec3(L, 0, z), Vec3(L, W, z));
  }
  for (int side = 0; side < 2; ++side)
  {
    const double y = side ? W : 0.0, yb = side ? W - recess : recess;
    for (const auto& w : wx)
    {
      for (double yy : { y, yb })
      {
        seg(Vec3(w[0], yy, z0), Vec3(w[1], yy, z0));
        seg(Vec3(w[0], yy, z1), Vec3(w[1], yy, z1));
        seg(Vec3(w[0], yy, z0), Vec3(w[0], yy, z1));
        seg(Vec3(w[1], yy, z0), Vec3(w[1], yy, z1));
      }
      for (double x : { w[0], w[1] })
        for (double z : { z0, z1 })
        {
          seg(Vec3(x, y, z), Vec3(x, yb, z));
          b.windowCorners.emplace_back(x, y, z);
          b.windowCorners.emplace_back(x, yb, z);
        }
    }
  }
  return b;
}

/// Uniform Laplacian smoothing (iterations x lambda), then Gaussian noise of sigma noise*h along
/// the vertex normal: rounds each crease over about one or two edges, like a Poisson mesh.
inline void roundAndRoughen(
  um::TriangleMesh& m, double h, int iterations, double noise, std::uint64_t seed = 7)
{
  const std::size_t nv = m.points.size();
  std::vector<std::vector<std::int32_t>> nb(nv);
  for (const um::Tri& t : m.triangles)
    for (int a = 0; a < 3; ++a)
    {
      nb[t[a]].push_back(t[(a + 1) % 3]);
      nb[t[(a + 1) % 3]].push_back(t[a]);
    }
  for (auto& l : nb)
  {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  for (int it = 0; it < iterations; ++it)
  {
    std::vector<um::Vec3> next(nv);
    for (std::size_t v = 0; v < nv; ++v)
    {
      um::Vec3 c = um::Vec3::Zero();
      for (std::int32_t w : nb[v])
        c += m.points[w];
      c /= double(nb[v].size());
      next[v] = m.points[v] + 0.5 * (c - m.points[v]);
    }
    m.points.swap(next);
  }
  if (noise > 0)
  {
    std::vector<um::Vec3> normal(nv, um::Vec3::Zero());
    for (const um::Tri& t : m.triangles)
    {
      const um::Vec3 n = (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]);
      for (std::int32_t v : t)
        normal[v] += n;
    }
    Rng rng(seed);
    for (std::size_t v = 0; v < nv; ++v)
      m.points[v] += rng.normal() * noise * h * normal[v].normalized();
  }
}

/// A flat square grid mesh of (n x n) cells of size h in z = 0, with Gaussian noise of sigma
/// noise*h along z and in-plane jitter of +-jitter*h.
inline um::TriangleMesh makeNoisyPlane(
  int n, double h, double noise, double jitter, std::uint64_t seed = 3)
{
  um::TriangleMesh m;
  Rng rng(seed);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      m.points.emplace_back((i + (2 * rng.uniform() - 1) * jitter) * h,
        (j + (2 * rng.uniform() - 1) * jitter) * h, rng.normal() * noise * h);
  auto id = [&](int i, int j) { return std::int32_t(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
    {
      m.triangles.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      m.triangles.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  return m;
}

/// A sphere of radius R: the surface of an n^3 voxel cube projected on the sphere (edge length
/// about 2 R / n).
inline um::TriangleMesh makeSphere(int n, double R)
{
  um::TriangleMesh m = voxelSurface({ n, n, n }, 1.0, [](int, int, int) { return true; });
  const um::Vec3 c(0.5 * n, 0.5 * n, 0.5 * n);
  for (um::Vec3& p : m.points)
    p = R * (p - c).normalized();
  return m;
}

/// Distance from p to the nearest crease segment.
inline double distanceToCreases(const um::Vec3& p, const std::vector<Segment>& creases)
{
  return distanceToEdges(p, creases);
}
} // namespace umtest
