// The glb container, the JSON and the uncompressed/quantised layouts (Draco: umGlbDraco.cxx).
#include "umGlb.h"
#include "umGlbInternal.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace um
{
namespace
{
using nlohmann::json;

constexpr int FLOAT = 5126, UBYTE = 5121, BYTE = 5120, USHORT = 5123, UINT = 5125;
constexpr int ARRAY_BUFFER = 34962, ELEMENT_ARRAY_BUFFER = 34963;

/// The binary chunk, bufferViews 4-byte aligned (glTF requires it for vertex attributes).
struct Bin
{
  std::vector<std::uint8_t> bytes;
  json views = json::array();

  int add(const void* data, std::size_t size, int stride, int target)
  {
    while (bytes.size() % 4)
    {
      bytes.push_back(0);
    }
    json v = { { "buffer", 0 }, { "byteOffset", bytes.size() }, { "byteLength", size } };
    if (stride > 0)
    {
      v["byteStride"] = stride;
    }
    if (target > 0)
    {
      v["target"] = target;
    }
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + size);
    views.push_back(v);
    return static_cast<int>(views.size()) - 1;
  }
};

/// Elements of `components` values of T, each padded to a 4-byte stride.
template <class T>
std::vector<std::uint8_t> strided(const std::vector<T>& values, int components, int& stride)
{
  const int raw = components * static_cast<int>(sizeof(T));
  stride = (raw + 3) / 4 * 4;
  const std::size_t n = values.size() / components;
  std::vector<std::uint8_t> out(n * stride, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    std::memcpy(out.data() + i * stride, values.data() + i * components, raw);
  }
  return out;
}

void check(const GlbMesh& in)
{
  const TriangleMesh& m = in.mesh;
  if (m.points.empty() || m.triangles.empty())
  {
    throw Error("glb: the mesh has no points or no triangles");
  }
  if (m.points.size() > 0xFFFFFFFEu)
  {
    throw Error("glb: too many points");
  }
  if (!allFinite(m.points))
  {
    throw Error("glb: the mesh has NaN or infinite coordinates");
  }
  for (const Tri& t : m.triangles)
  {
    for (std::int32_t i : t)
    {
      if (i < 0 || static_cast<std::size_t>(i) >= m.points.size())
      {
        throw Error("glb: a triangle index is out of range");
      }
    }
  }
  if (!in.normals.empty() && in.normals.size() != m.points.size())
  {
    throw Error("glb: " + std::to_string(in.normals.size()) + " normals for " +
      std::to_string(m.points.size()) + " points");
  }
  if (!in.colors.empty() && in.colors.size() != m.points.size())
  {
    throw Error("glb: " + std::to_string(in.colors.size()) + " colours for " +
      std::to_string(m.points.size()) + " points");
  }
}

glb::LocalData localData(const GlbMesh& in, const Vec3& o)
{
  glb::LocalData d;
  // Points no kept triangle uses are left out (a glTF accessor should hold only used data);
  // the others keep their order.
  std::vector<std::uint32_t> remap(in.mesh.points.size(), 0xFFFFFFFFu);
  for (const Tri& t : in.mesh.triangles)
  {
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
    {
      for (std::int32_t i : t)
      {
        remap[i] = 0;
      }
    }
  }
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < remap.size(); ++i)
  {
    if (remap[i] == 0)
    {
      remap[i] = static_cast<std::uint32_t>(kept.size());
      kept.push_back(i);
    }
  }
  if (kept.empty())
  {
    throw Error("glb: every triangle has a repeated index");
  }
  const std::size_t n = kept.size();
  d.positions.resize(3 * n);
  for (std::size_t j = 0; j < n; ++j)
  {
    const std::size_t i = kept[j];
    const Vec3 l = in.mesh.points[i] - o;
    d.positions[3 * j + 0] = static_cast<float>(l.x());
    d.positions[3 * j + 1] = static_cast<float>(l.z());
    d.positions[3 * j + 2] = static_cast<float>(-l.y());
  }
  if (!in.normals.empty())
  {
    d.normals.resize(3 * n);
    for (std::size_t j = 0; j < n; ++j)
    {
      const auto& v = in.normals[kept[j]];
      float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      // glTF wants unit normals; a zero normal becomes +z (up) rather than an invalid file.
      const bool ok = std::isfinite(len) && len > 0;
      const float x = ok ? v[0] / len : 0, y = ok ? v[1] / len : 0, z = ok ? v[2] / len : 1;
      d.normals[3 * j + 0] = x;
      d.normals[3 * j + 1] = z;
      d.normals[3 * j + 2] = -y;
    }
  }
  if (!in.colors.empty())
  {
    d.colors.resize(3 * n);
    for (std::size_t j = 0; j < n; ++j)
    {
      std::copy(in.colors[kept[j]].begin(), in.colors[kept[j]].end(), d.colors.begin() + 3 * j);
    }
  }
  d.indices.reserve(3 * in.mesh.triangles.size());
  for (const Tri& t : in.mesh.triangles)
  {
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
    {
      d.indices.insert(d.indices.end(), { remap[t[0]], remap[t[1]], remap[t[2]] });
    }
  }
  return d;
}

json accessor(int view, int componentType, std::size_t count, const char* type)
{
  json a = { { "componentType", componentType }, { "count", count }, { "type", type } };
  if (view >= 0)
  {
    a["bufferView"] = view;
  }
  return a;
}

std::vector<std::uint8_t> container(const json& doc, const std::vector<std::uint8_t>& bin)
{
  std::string text = doc.dump();
  while (text.size() % 4)
  {
    text.push_back(' ');
  }
  std::vector<std::uint8_t> binPadded = bin;
  while (binPadded.size() % 4)
  {
    binPadded.push_back(0);
  }
  const std::size_t total = 12 + 8 + text.size() + (binPadded.empty() ? 0 : 8 + binPadded.size());
  if (total > 0xFFFFFFFFu)
  {
    throw Error("glb: the file would exceed 4 GiB");
  }
  std::vector<std::uint8_t> out;
  out.reserve(total);
  auto u32 = [&out](std::uint32_t v)
  {
    for (int k = 0; k < 4; ++k)
    {
      out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
    }
  };
  u32(0x46546C67); // "glTF"
  u32(2);
  u32(static_cast<std::uint32_t>(total));
  u32(static_cast<std::uint32_t>(text.size()));
  u32(0x4E4F534A); // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  if (!binPadded.empty())
  {
    u32(static_cast<std::uint32_t>(binPadded.size()));
    u32(0x004E4942); // "BIN\0"
    out.insert(out.end(), binPadded.begin(), binPadded.end());
  }
  return out;
}
} // namespace

std::vector<std::uint8_t> encodeGlb(
  const GlbMesh& mesh, const GlbOptions& options, GlbResult* result)
{
  check(mesh);
  Vec3 origin = options.origin;
  if (!std::isfinite(origin.x()) || !std::isfinite(origin.y()) || !std::isfinite(origin.z()))
  {
    Vec3 lo = mesh.mesh.points[0], hi = lo;
    for (const Vec3& p : mesh.mesh.points)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    origin = 0.5 * (lo + hi);
  }
  const glb::LocalData d = localData(mesh, origin);
  const std::size_t n = d.positions.size() / 3;
  GlbResult r;
  r.origin = origin;

  json doc;
  doc["asset"] = { { "version", "2.0" }, { "generator", options.generator } };
  json attributes = json::object();
  json accessors = json::array();
  json primitive = { { "mode", 4 }, { "material", 0 } };
  json node = { { "mesh", 0 } };
  std::array<double, 3> translation = { 0, 0, 0 };
  if (options.originMode == GlbOrigin::NodeTranslation)
  {
    translation = { origin.x(), origin.z(), -origin.y() };
  }
  Bin bin;
  const bool smallIndices = n <= 65535;

  if (options.draco)
  {
    const glb::DracoData dr = glb::encodeDraco(d, options);
    const int view = bin.add(dr.bytes.data(), dr.bytes.size(), 0, 0);
    json pos = accessor(-1, FLOAT, dr.points, "VEC3");
    pos["min"] = dr.min;
    pos["max"] = dr.max;
    json dracoAttributes = { { "POSITION", dr.positionId } };
    attributes["POSITION"] = accessors.size();
    accessors.push_back(pos);
    if (dr.normalId >= 0)
    {
      attributes["NORMAL"] = accessors.size();
      accessors.push_back(accessor(-1, FLOAT, dr.points, "VEC3"));
      dracoAttributes["NORMAL"] = dr.normalId;
    }
    if (dr.colorId >= 0)
    {
      attributes["COLOR_0"] = accessors.size();
      json c = accessor(-1, UBYTE, dr.points, "VEC3");
      c["normalized"] = true;
      accessors.push_back(c);
      dracoAttributes["COLOR_0"] = dr.colorId;
    }
    primitive["indices"] = accessors.size();
    accessors.push_back(
      accessor(-1, dr.points <= 65535 ? USHORT : UINT, 3 * dr.triangles, "SCALAR"));
    primitive["extensions"] = { { "KHR_draco_mesh_compression",
      { { "bufferView", view }, { "attributes", dracoAttributes } } } };
    doc["extensionsUsed"] = { "KHR_draco_mesh_compression" };
    doc["extensionsRequired"] = { "KHR_draco_mesh_compression" };
    r.points = dr.points;
    r.triangles = dr.triangles;
    r.positionStep = dr.positionStep;
    r.dracoPositionBits = dr.positionBits;
  }
  else
  {
    std::array<float, 3> lo = { INFINITY, INFINITY, INFINITY };
    std::array<float, 3> hi = { -INFINITY, -INFINITY, -INFINITY };
    for (std::size_t i = 0; i < n; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], d.positions[3 * i + k]);
        hi[k] = std::max(hi[k], d.positions[3 * i + k]);
      }
    }
    int stride = 0;
    if (options.quantize)
    {
      // One step for all axes: a uniform node scale keeps the normals right.
      const double range = std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-9f });
      const double step = range / 65535.0;
      std::vector<std::uint16_t> q(3 * n);
      std::array<std::uint16_t, 3> qlo = { 65535, 65535, 65535 }, qhi = { 0, 0, 0 };
      for (std::size_t i = 0; i < 3 * n; ++i)
      {
        const double v = std::round((d.positions[i] - lo[i % 3]) / step);
        q[i] = static_cast<std::uint16_t>(std::clamp(v, 0.0, 65535.0));
        qlo[i % 3] = std::min(qlo[i % 3], q[i]);
        qhi[i % 3] = std::max(qhi[i % 3], q[i]);
      }
      const std::vector<std::uint8_t> bytes = strided(q, 3, stride);
      json pos =
        accessor(bin.add(bytes.data(), bytes.size(), stride, ARRAY_BUFFER), USHORT, n, "VEC3");
      pos["min"] = qlo;
      pos["max"] = qhi;
      attributes["POSITION"] = accessors.size();
      accessors.push_back(pos);
      node["scale"] = { step, step, step };
      for (int k = 0; k < 3; ++k)
      {
        translation[k] += lo[k];
      }
      r.positionStep = step;
      doc["extensionsUsed"] = { "KHR_mesh_quantization" };
      doc["extensionsRequired"] = { "KHR_mesh_quantization" };
      if (!d.normals.empty())
      {
        std::vector<std::int8_t> qn(d.normals.size());
        for (std::size_t i = 0; i < qn.size(); ++i)
        {
          qn[i] = static_cast<std::int8_t>(std::lround(std::clamp(d.normals[i], -1.f, 1.f) * 127));
        }
        const std::vector<std::uint8_t> nb = strided(qn, 3, stride);
        json a = accessor(bin.add(nb.data(), nb.size(), stride, ARRAY_BUFFER), BYTE, n, "VEC3");
        a["normalized"] = true;
        attributes["NORMAL"] = accessors.size();
        accessors.push_back(a);
      }
    }
    else
    {
      json pos =
        accessor(bin.add(d.positions.data(), d.positions.size() * sizeof(float), 12, ARRAY_BUFFER),
          FLOAT, n, "VEC3");
      pos["min"] = lo;
      pos["max"] = hi;
      attributes["POSITION"] = accessors.size();
      accessors.push_back(pos);
      if (!d.normals.empty())
      {
        attributes["NORMAL"] = accessors.size();
        accessors.push_back(
          accessor(bin.add(d.normals.data(), d.normals.size() * sizeof(float), 12, ARRAY_BUFFER),
            FLOAT, n, "VEC3"));
      }
    }
    if (!d.colors.empty())
    {
      const std::vector<std::uint8_t> cb = strided(d.colors, 3, stride);
      json a = accessor(bin.add(cb.data(), cb.size(), stride, ARRAY_BUFFER), UBYTE, n, "VEC3");
      a["normalized"] = true;
      attributes["COLOR_0"] = accessors.size();
      accessors.push_back(a);
    }
    int view;
    if (smallIndices)
    {
      std::vector<std::uint16_t> idx(d.indices.begin(), d.indices.end());
      view = bin.add(idx.data(), idx.size() * 2, 0, ELEMENT_ARRAY_BUFFER);
    }
    else
    {
      view = bin.add(d.indices.data(), d.indices.size() * 4, 0, ELEMENT_ARRAY_BUFFER);
    }
    primitive["indices"] = accessors.size();
    accessors.push_back(accessor(view, smallIndices ? USHORT : UINT, d.indices.size(), "SCALAR"));
    r.points = n;
    r.triangles = d.indices.size() / 3;
  }
  if (translation != std::array<double, 3>{ 0, 0, 0 })
  {
    node["translation"] = translation;
  }
  primitive["attributes"] = attributes;
  doc["accessors"] = accessors;
  doc["bufferViews"] = bin.views;
  doc["buffers"] = { { { "byteLength", (bin.bytes.size() + 3) / 4 * 4 } } };
  doc["meshes"] = { { { "primitives", { primitive } } } };
  doc["nodes"] = { node };
  doc["scenes"] = { { { "nodes", { 0 } } } };
  doc["scene"] = 0;
  const bool grey = d.colors.empty(); // glTF multiplies COLOR_0 by the base colour
  doc["materials"] = {
    { { "pbrMetallicRoughness",
        { { "baseColorFactor", grey ? json{ 0.8, 0.8, 0.8, 1.0 } : json{ 1.0, 1.0, 1.0, 1.0 } },
          { "metallicFactor", 0.0 }, { "roughnessFactor", 1.0 } } },
      { "doubleSided", true } }
  };
  std::vector<std::uint8_t> out = container(doc, bin.bytes);
  r.bytes = out.size();
  if (result)
  {
    *result = r;
  }
  return out;
}

GlbResult writeGlb(const GlbMesh& mesh, const GlbOptions& options, const std::string& path)
{
  GlbResult r;
  const std::vector<std::uint8_t> bytes = encodeGlb(mesh, options, &r);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f)
    {
      throw Error("glb: cannot write '" + path + "'");
    }
    f.write(
      reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f)
    {
      std::remove(tmp.c_str());
      throw Error("glb: writing '" + path + "' failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    throw Error("glb: cannot rename the temporary to '" + path + "'");
  }
  return r;
}

std::vector<std::array<std::uint8_t, 3>> scalarColors(
  const std::vector<double>& values, double lo, double hi)
{
  if (!(lo < hi))
  {
    lo = INFINITY;
    hi = -INFINITY;
    for (double v : values)
    {
      if (std::isfinite(v))
      {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (!(lo < hi))
    {
      hi = lo + 1;
    }
  }
  std::vector<std::array<std::uint8_t, 3>> out(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    if (!std::isfinite(values[i]))
    {
      out[i] = { 128, 128, 128 };
      continue;
    }
    const double t = std::clamp((values[i] - lo) / (hi - lo), 0.0, 1.0);
    // blue (59,76,192) -> white (221,221,221) -> red (180,4,38), piecewise linear
    const double a[3] = { 59, 76, 192 }, w[3] = { 221, 221, 221 }, b[3] = { 180, 4, 38 };
    for (int k = 0; k < 3; ++k)
    {
      const double v =
        t < 0.5 ? a[k] + (w[k] - a[k]) * (t / 0.5) : w[k] + (b[k] - w[k]) * ((t - 0.5) / 0.5);
      out[i][k] = static_cast<std::uint8_t>(std::lround(v));
    }
  }
  return out;
}
} // namespace um
