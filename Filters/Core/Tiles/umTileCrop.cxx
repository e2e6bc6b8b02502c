#include "umTileCrop.h"

#include <unordered_map>

namespace um
{
namespace tiles
{
namespace
{
struct Pass
{
  int axis;    // 0: x, 1: y
  double c;    // plane coordinate
  double sign; // +1 keeps coord >= c, -1 keeps coord <= c
};

// One clip pass; `source` follows the vertices (-1 for cut vertices).
void clipPass(TriangleMesh& m, std::vector<std::int32_t>& source, const Pass& pass)
{
  std::vector<double> s(m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i)
  {
    s[i] = pass.sign * (m.points[i][pass.axis] - pass.c);
  }
  std::unordered_map<std::uint64_t, std::int32_t> cuts;
  auto cut = [&](std::int32_t a, std::int32_t b)
  {
    if (a > b)
      std::swap(a, b); // the same vertex for both faces of the edge, whatever
                       // their order
    const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
    auto it = cuts.find(key);
    if (it != cuts.end())
      return it->second;
    const double t = s[a] / (s[a] - s[b]);
    Vec3 p = m.points[a] + t * (m.points[b] - m.points[a]);
    p[pass.axis] = pass.c;
    const auto id = static_cast<std::int32_t>(m.points.size());
    m.points.push_back(p);
    source.push_back(-1);
    cuts.emplace(key, id);
    return id;
  };
  std::vector<Tri> out;
  out.reserve(m.triangles.size());
  std::int32_t poly[4];
  for (const Tri& t : m.triangles)
  {
    const bool in0 = s[t[0]] >= 0, in1 = s[t[1]] >= 0, in2 = s[t[2]] >= 0;
    if (in0 && in1 && in2)
    {
      out.push_back(t);
      continue;
    }
    if (!in0 && !in1 && !in2)
      continue;
    int n = 0;
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t a = t[k], b = t[(k + 1) % 3];
      const bool ina = s[a] >= 0, inb = s[b] >= 0;
      if (ina)
        poly[n++] = a;
      // A crossing strictly through the plane; an endpoint on it is already in
      // the polygon.
      if ((ina && s[a] > 0 && !inb) || (!ina && inb && s[b] > 0))
        poly[n++] = cut(a, b);
    }
    for (int k = 1; k + 1 < n; ++k)
    {
      const Tri f{ poly[0], poly[k], poly[k + 1] };
      const Vec3 &p0 = m.points[f[0]], &p1 = m.points[f[1]], &p2 = m.points[f[2]];
      if (p0 == p1 || p1 == p2 || p0 == p2)
        continue;
      out.push_back(f);
    }
  }
  m.triangles.swap(out);
}
} // namespace

CropResult cropToRectangle(
  const TriangleMesh& mesh, double minX, double maxX, double minY, double maxY)
{
  TriangleMesh m = mesh;
  std::vector<std::int32_t> source(m.points.size());
  for (std::size_t i = 0; i < source.size(); ++i)
    source[i] = static_cast<std::int32_t>(i);
  const Pass passes[4] = { { 0, minX, 1 }, { 0, maxX, -1 }, { 1, minY, 1 }, { 1, maxY, -1 } };
  for (const Pass& p : passes)
  {
    clipPass(m, source, p);
  }
  CropResult r;
  std::vector<std::int32_t> remap(m.points.size(), -1);
  // A triangle lying in a max plane belongs to the neighbour across it (whose min plane it is
  // in), so the two tiles never both keep it.
  std::vector<Tri> kept;
  kept.reserve(m.triangles.size());
  for (const Tri& t : m.triangles)
  {
    const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
    if ((a.x() == maxX && b.x() == maxX && c.x() == maxX) ||
      (a.y() == maxY && b.y() == maxY && c.y() == maxY))
      continue;
    kept.push_back(t);
  }
  m.triangles.swap(kept);
  for (Tri& t : m.triangles)
  {
    for (std::int32_t& v : t)
    {
      if (remap[v] < 0)
      {
        remap[v] = static_cast<std::int32_t>(r.mesh.points.size());
        const Vec3& p = m.points[v];
        r.mesh.points.push_back(p);
        r.source.push_back(source[v]);
        r.onPlane.push_back(
          static_cast<std::uint8_t>((p.x() == minX ? OnMinX : 0) | (p.x() == maxX ? OnMaxX : 0) |
            (p.y() == minY ? OnMinY : 0) | (p.y() == maxY ? OnMaxY : 0)));
      }
      v = remap[v];
    }
  }
  r.mesh.triangles = std::move(m.triangles);
  return r;
}
} // namespace tiles
} // namespace um
