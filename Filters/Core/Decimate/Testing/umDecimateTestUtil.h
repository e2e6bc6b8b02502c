// Test/bench helpers of the decimation core: a minimal binary PLY reader, mesh generators and
// mesh checks. Test code only.
#pragma once

#include "umTypes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace umtest
{
// Binary little-endian PLY: vertex element with float (or double) x y z (other scalar vertex
// properties are skipped), face element with a list (uchar/int count, int/uint indices).
inline um::TriangleMesh readPly(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw um::Error("cannot open " + path);
  }
  std::string line;
  std::size_t nv = 0, nf = 0;
  struct Prop
  {
    std::string type, name, countType, itemType;
    bool list = false;
  };
  std::vector<Prop> vprops, fprops;
  std::vector<Prop>* cur = nullptr;
  bool binaryLE = false;
  while (std::getline(in, line))
  {
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    std::istringstream s(line);
    std::string w;
    s >> w;
    if (w == "format")
    {
      std::string f;
      s >> f;
      binaryLE = f == "binary_little_endian";
    }
    else if (w == "element")
    {
      std::string e;
      std::size_t n;
      s >> e >> n;
      if (e == "vertex")
      {
        nv = n;
        cur = &vprops;
      }
      else if (e == "face")
      {
        nf = n;
        cur = &fprops;
      }
      else
      {
        cur = nullptr;
      }
    }
    else if (w == "property" && cur)
    {
      Prop p;
      s >> p.type;
      if (p.type == "list")
      {
        p.list = true;
        s >> p.countType >> p.itemType >> p.name;
      }
      else
      {
        s >> p.name;
      }
      cur->push_back(p);
    }
    else if (w == "end_header")
    {
      break;
    }
  }
  if (!binaryLE)
  {
    throw um::Error("only binary_little_endian PLY supported: " + path);
  }
  auto size = [](const std::string& t) -> std::size_t
  {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8")
      return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16")
      return 2;
    if (t == "double" || t == "float64")
      return 8;
    return 4;
  };
  std::size_t vstride = 0;
  int off[3] = { -1, -1, -1 };
  bool dbl = false;
  for (const Prop& p : vprops)
  {
    const int axis = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
    if (axis >= 0)
    {
      off[axis] = static_cast<int>(vstride);
      dbl = size(p.type) == 8;
    }
    vstride += size(p.type);
  }
  um::TriangleMesh m;
  m.points.resize(nv);
  std::vector<char> buf(vstride * std::min<std::size_t>(nv, 65536));
  for (std::size_t b = 0; b < nv; b += 65536)
  {
    const std::size_t n = std::min<std::size_t>(65536, nv - b);
    in.read(buf.data(), static_cast<std::streamsize>(n * vstride));
    for (std::size_t i = 0; i < n; ++i)
    {
      for (int a = 0; a < 3; ++a)
      {
        const char* src = buf.data() + i * vstride + off[a];
        if (dbl)
        {
          double d;
          std::memcpy(&d, src, 8);
          m.points[b + i][a] = d;
        }
        else
        {
          float f;
          std::memcpy(&f, src, 4);
          m.points[b + i][a] = f;
        }
      }
    }
  }
  if (fprops.size() != 1 || !fprops[0].list)
  {
    throw um::Error("face element must have exactly one list property: " + path);
  }
  const std::size_t cs = size(fprops[0].countType), is = size(fprops[0].itemType);
  m.triangles.reserve(nf);
  for (std::size_t f = 0; f < nf; ++f)
  {
    std::uint32_t cnt = 0;
    in.read(reinterpret_cast<char*>(&cnt), static_cast<std::streamsize>(cs));
    std::int32_t idx[64];
    if (cnt > 64)
    {
      throw um::Error("polygon too large in " + path);
    }
    for (std::uint32_t k = 0; k < cnt; ++k)
    {
      std::int32_t v = 0;
      in.read(reinterpret_cast<char*>(&v), static_cast<std::streamsize>(is));
      idx[k] = v;
    }
    for (std::uint32_t k = 2; k < cnt; ++k)
    {
      m.triangles.push_back({ idx[0], idx[k - 1], idx[k] });
    }
  }
  if (!in)
  {
    throw um::Error("truncated PLY: " + path);
  }
  return m;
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
template<class H>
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

// Icosphere of radius 1 after `levels` subdivisions (20 * 4^levels faces).
inline um::TriangleMesh icosphere(int levels)
{
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  um::TriangleMesh m;
  m.points = { { -1, t, 0 }, { 1, t, 0 }, { -1, -t, 0 }, { 1, -t, 0 }, { 0, -1, t }, { 0, 1, t },
    { 0, -1, -t }, { 0, 1, -t }, { t, 0, -1 }, { t, 0, 1 }, { -t, 0, -1 }, { -t, 0, 1 } };
  for (auto& p : m.points)
    p.normalize();
  m.triangles = { { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 }, { 0, 10, 11 }, { 1, 5, 9 },
    { 5, 11, 4 }, { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 }, { 3, 4, 2 }, { 3, 2, 6 },
    { 3, 6, 8 }, { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 }, { 8, 6, 7 }, { 9, 8, 1 } };
  for (int l = 0; l < levels; ++l)
  {
    std::unordered_map<std::uint64_t, std::int32_t> mid;
    auto midpoint = [&](std::int32_t a, std::int32_t b)
    {
      const std::uint64_t k = edgeKey(a, b);
      auto it = mid.find(k);
      if (it != mid.end())
        return it->second;
      const auto i = static_cast<std::int32_t>(m.points.size());
      m.points.push_back((m.points[a] + m.points[b]).normalized());
      mid.emplace(k, i);
      return i;
    };
    std::vector<um::Tri> next;
    for (const auto& f : m.triangles)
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
} // namespace umtest
