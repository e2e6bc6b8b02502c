#include "umSyntheticBuilding.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

namespace um
{
namespace
{
struct Builder
{
  TriangleMesh mesh;
  std::int32_t add(const Vec3& p)
  {
    mesh.points.push_back(p);
    return static_cast<std::int32_t>(mesh.points.size() - 1);
  }
  // Quad a-b-c-d counter-clockwise seen from outside.
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
  {
    const std::int32_t ia = add(a), ib = add(b), ic = add(c), id = add(d);
    mesh.triangles.push_back({ ia, ib, ic });
    mesh.triangles.push_back({ ia, ic, id });
  }
  void tri(const Vec3& a, const Vec3& b, const Vec3& c)
  {
    const std::int32_t ia = add(a), ib = add(b), ic = add(c);
    mesh.triangles.push_back({ ia, ib, ic });
  }
};

// Window intervals along a wall of length `length`: `count` windows evenly spread.
std::vector<std::pair<double, double>> windowSpans(double length, int count, double size)
{
  std::vector<std::pair<double, double>> spans;
  const double pitch = length / count;
  for (int i = 0; i < count; ++i)
  {
    const double c = (i + 0.5) * pitch;
    spans.emplace_back(c - size / 2, c + size / 2);
  }
  return spans;
}

// A long wall in local (u along the wall, v up) coordinates; `origin`, `uDir`, `outward` place it.
// The wall is cut by the window lines into a grid; window cells are recessed boxes.
void wallWithWindows(
  Builder& b, const BuildingShape& s, const Vec3& origin, const Vec3& uDir, const Vec3& outward)
{
  const Vec3 up(0, 0, 1);
  auto P = [&](double u, double v, double w)
  { return Vec3(origin + u * uDir + v * up - w * outward); };
  const auto cols = windowSpans(s.width, s.windowColumns, s.windowWidth);
  const auto rows = windowSpans(s.wallHeight, s.windowRows, s.windowHeight);
  std::vector<double> us{ 0.0 }, vs{ 0.0 };
  for (const auto& c : cols)
  {
    us.push_back(c.first);
    us.push_back(c.second);
  }
  us.push_back(s.width);
  for (const auto& r : rows)
  {
    vs.push_back(r.first);
    vs.push_back(r.second);
  }
  vs.push_back(s.wallHeight);
  // Cell (i, j) is a window when i and j are odd (between a span's start and end).
  for (std::size_t i = 0; i + 1 < us.size(); ++i)
  {
    for (std::size_t j = 0; j + 1 < vs.size(); ++j)
    {
      const double u0 = us[i], u1 = us[i + 1], v0 = vs[j], v1 = vs[j + 1];
      // Counter-clockwise seen from outside: u x v must point along `outward`.
      const bool ccw = uDir.cross(up).dot(outward) > 0;
      auto face = [&](const Vec3& a, const Vec3& bb, const Vec3& c, const Vec3& d)
      {
        if (ccw)
          b.quad(a, bb, c, d);
        else
          b.quad(a, d, c, bb);
      };
      if (i % 2 == 1 && j % 2 == 1)
      {
        const double r = s.recess;
        face(P(u0, v0, r), P(u1, v0, r), P(u1, v1, r), P(u0, v1, r)); // window back
        face(P(u0, v0, 0), P(u1, v0, 0), P(u1, v0, r), P(u0, v0, r)); // sill
        face(P(u1, v0, 0), P(u1, v1, 0), P(u1, v1, r), P(u1, v0, r)); // right reveal
        face(P(u1, v1, 0), P(u0, v1, 0), P(u0, v1, r), P(u1, v1, r)); // lintel
        face(P(u0, v1, 0), P(u0, v0, 0), P(u0, v0, r), P(u0, v1, r)); // left reveal
      }
      else
      {
        face(P(u0, v0, 0), P(u1, v0, 0), P(u1, v1, 0), P(u0, v1, 0));
      }
    }
  }
}
} // namespace

TriangleMesh makeSyntheticBuilding(const BuildingShape& s)
{
  if (!(s.width > 0 && s.depth > 0 && s.wallHeight > 0 && s.roofHeight >= 0) ||
    s.windowColumns < 0 || s.windowRows < 0 || s.windowColumns * s.windowWidth >= s.width ||
    s.windowRows * s.windowHeight >= s.wallHeight || !(s.recess > 0 && s.recess < s.depth / 2))
  {
    throw Error("makeSyntheticBuilding: inconsistent building shape");
  }
  Builder b;
  const double W = s.width, D = s.depth, H = s.wallHeight, R = H + s.roofHeight;
  // Long walls: front (y = 0, outward -y) and back (y = D, outward +y).
  wallWithWindows(b, s, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0));
  wallWithWindows(b, s, Vec3(W, D, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0));
  // Gable walls (x = 0 outward -x, x = W outward +x): rectangle plus roof triangle.
  b.quad(Vec3(0, D, 0), Vec3(0, 0, 0), Vec3(0, 0, H), Vec3(0, D, H));
  b.tri(Vec3(0, D, H), Vec3(0, 0, H), Vec3(0, D / 2, R));
  b.quad(Vec3(W, 0, 0), Vec3(W, D, 0), Vec3(W, D, H), Vec3(W, 0, H));
  b.tri(Vec3(W, 0, H), Vec3(W, D, H), Vec3(W, D / 2, R));
  // Roof planes.
  b.quad(Vec3(0, 0, H), Vec3(W, 0, H), Vec3(W, D / 2, R), Vec3(0, D / 2, R));
  b.quad(Vec3(W, D, H), Vec3(0, D, H), Vec3(0, D / 2, R), Vec3(W, D / 2, R));
  if (s.floor)
  {
    b.quad(Vec3(0, 0, 0), Vec3(0, D, 0), Vec3(W, D, 0), Vec3(W, 0, 0)); // facing -z
  }
  return b.mesh;
}

namespace
{
std::vector<std::array<double, 2>> asArrays(const std::vector<std::pair<double, double>>& spans)
{
  std::vector<std::array<double, 2>> out;
  for (const auto& sp : spans)
  {
    out.push_back({ sp.first, sp.second });
  }
  return out;
}
} // namespace

std::vector<std::array<double, 2>> windowColumnSpans(const BuildingShape& s)
{
  return asArrays(windowSpans(s.width, s.windowColumns, s.windowWidth));
}

std::vector<std::array<double, 2>> windowRowSpans(const BuildingShape& s)
{
  return asArrays(windowSpans(s.wallHeight, s.windowRows, s.windowHeight));
}

PointCloud sampleSurface(const TriangleMesh& mesh, double spacing, double noise, std::uint64_t seed)
{
  if (!(spacing > 0))
  {
    throw Error("sampleSurface: spacing must be positive");
  }
  PointCloud cloud;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double carry = 0.0; // fractional samples carried from face to face keep the density uniform
  for (const Tri& t : mesh.triangles)
  {
    const Vec3& a = mesh.points[t[0]];
    const Vec3& b = mesh.points[t[1]];
    const Vec3& c = mesh.points[t[2]];
    const Vec3 cr = (b - a).cross(c - a);
    const double area = 0.5 * cr.norm();
    if (area <= 0)
    {
      continue;
    }
    const Vec3 n = cr.normalized();
    carry += area / (spacing * spacing);
    const int count = static_cast<int>(std::floor(carry));
    carry -= count;
    for (int k = 0; k < count; ++k)
    {
      double r1 = uniform(rng), r2 = uniform(rng);
      if (r1 + r2 > 1)
      {
        r1 = 1 - r1;
        r2 = 1 - r2;
      }
      Vec3 p = a + r1 * (b - a) + r2 * (c - a);
      if (noise > 0)
      {
        p += noise * gauss(rng) * n;
      }
      cloud.points.push_back(p);
      cloud.normals.push_back(n);
    }
  }
  return cloud;
}

std::vector<std::array<Vec3, 2>> syntheticBuildingEdges(const BuildingShape& s)
{
  const double W = s.width, D = s.depth, H = s.wallHeight, R = H + s.roofHeight;
  std::vector<std::array<Vec3, 2>> e;
  auto seg = [&](const Vec3& a, const Vec3& b) { e.push_back({ a, b }); };
  // Building outline: vertical corners, eaves, gables, ridge, ground line.
  for (const Vec3& c : { Vec3(0, 0, 0), Vec3(W, 0, 0), Vec3(W, D, 0), Vec3(0, D, 0) })
  {
    seg(c, c + Vec3(0, 0, H));
  }
  seg(Vec3(0, 0, H), Vec3(W, 0, H));
  seg(Vec3(0, D, H), Vec3(W, D, H));
  seg(Vec3(0, 0, H), Vec3(0, D / 2, R));
  seg(Vec3(0, D, H), Vec3(0, D / 2, R));
  seg(Vec3(W, 0, H), Vec3(W, D / 2, R));
  seg(Vec3(W, D, H), Vec3(W, D / 2, R));
  seg(Vec3(0, D / 2, R), Vec3(W, D / 2, R));
  seg(Vec3(0, 0, 0), Vec3(W, 0, 0));
  seg(Vec3(0, D, 0), Vec3(W, D, 0));
  seg(Vec3(0, 0, 0), Vec3(0, D, 0));
  seg(Vec3(W, 0, 0), Vec3(W, D, 0));
  // Window recesses: the outer and inner rectangles and the four reveal corners.
  const auto cols = windowSpans(W, s.windowColumns, s.windowWidth);
  const auto rows = windowSpans(H, s.windowRows, s.windowHeight);
  for (int wall = 0; wall < 2; ++wall)
  {
    const double y = wall == 0 ? 0.0 : D;
    const double inward = wall == 0 ? 1.0 : -1.0;
    for (const auto& c : cols)
    {
      for (const auto& r : rows)
      {
        for (double depthOff : { 0.0, s.recess * inward })
        {
          const Vec3 p00(c.first, y + depthOff, r.first), p10(c.second, y + depthOff, r.first);
          const Vec3 p11(c.second, y + depthOff, r.second), p01(c.first, y + depthOff, r.second);
          seg(p00, p10);
          seg(p10, p11);
          seg(p11, p01);
          seg(p01, p00);
        }
        for (double u : { c.first, c.second })
        {
          for (double v : { r.first, r.second })
          {
            seg(Vec3(u, y, v), Vec3(u, y + s.recess * inward, v));
          }
        }
      }
    }
  }
  return e;
}
} // namespace um
