// A small .glb reader of our own (tests, export --verify, benchmark): the accessors this writer
// uses (float, uint16/int8/uint8 normalised or not, uint16/uint32 indices), node translation and
// scale, KHR_draco_mesh_compression through Draco's decoder. Returns z-up world coordinates.
#pragma once

#include "umTypes.h"

#include <nlohmann/json.hpp>

#ifdef UM_WEB_HAVE_DRACO
#include <draco/compression/decode.h>
#endif

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace um
{
namespace glbread
{
struct ReadGlb
{
  nlohmann::json doc;
  std::vector<Vec3> points; // world, z up
  std::vector<std::uint32_t> indices;
  std::vector<Vec3> normals; // z up
  std::vector<std::array<std::uint8_t, 3>> colors;
};

inline std::uint32_t u32(const std::vector<std::uint8_t>& b, std::size_t at)
{
  if (at + 4 > b.size())
  {
    throw Error("glb reader: truncated");
  }
  return b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) |
    (static_cast<std::uint32_t>(b[at + 3]) << 24);
}

/// Values of an accessor as doubles (normalised integer types mapped to [0,1] / [-1,1]).
inline std::vector<double> accessorValues(
  const nlohmann::json& doc, const std::vector<std::uint8_t>& bin, int index, int& components)
{
  const nlohmann::json& a = doc["accessors"][index];
  const std::string type = a["type"];
  components = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : 4;
  const std::size_t count = a["count"];
  const int ct = a["componentType"];
  const bool normalized = a.value("normalized", false);
  const int size = ct == 5126 || ct == 5125 ? 4 : ct == 5123 || ct == 5122 ? 2 : 1;
  const nlohmann::json& v = doc["bufferViews"][a["bufferView"].get<int>()];
  const std::size_t offset = v.value("byteOffset", 0) + a.value("byteOffset", 0);
  const std::size_t stride = v.value("byteStride", components * size);
  std::vector<double> out(count * components);
  for (std::size_t i = 0; i < count; ++i)
  {
    for (int k = 0; k < components; ++k)
    {
      const std::size_t at = offset + i * stride + k * size;
      if (at + size > bin.size())
      {
        throw Error("glb reader: accessor beyond the buffer");
      }
      const std::uint8_t* p = bin.data() + at;
      double x = 0;
      switch (ct)
      {
        case 5126:
        {
          float f;
          std::memcpy(&f, p, 4);
          x = f;
          break;
        }
        case 5125:
        {
          std::uint32_t u;
          std::memcpy(&u, p, 4);
          x = u;
          break;
        }
        case 5123:
        {
          std::uint16_t u;
          std::memcpy(&u, p, 2);
          x = normalized ? u / 65535.0 : u;
          break;
        }
        case 5122:
        {
          std::int16_t s;
          std::memcpy(&s, p, 2);
          x = normalized ? std::max(s / 32767.0, -1.0) : s;
          break;
        }
        case 5121:
          x = normalized ? p[0] / 255.0 : p[0];
          break;
        case 5120:
        {
          std::int8_t s;
          std::memcpy(&s, p, 1);
          x = normalized ? std::max(s / 127.0, -1.0) : s;
          break;
        }
        default:
          throw Error("glb reader: unknown component type");
      }
      out[i * components + k] = x;
    }
  }
  return out;
}

inline ReadGlb readGlb(const std::vector<std::uint8_t>& b)
{
  if (u32(b, 0) != 0x46546C67 || u32(b, 4) != 2 || u32(b, 8) != b.size())
  {
    throw Error("glb reader: bad header");
  }
  const std::uint32_t jsonLength = u32(b, 12);
  if (u32(b, 16) != 0x4E4F534A || 20 + jsonLength > b.size())
  {
    throw Error("glb reader: no JSON chunk");
  }
  ReadGlb r;
  r.doc = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + jsonLength);
  std::vector<std::uint8_t> bin;
  const std::size_t binAt = 20 + jsonLength;
  if (binAt < b.size())
  {
    const std::uint32_t binLength = u32(b, binAt);
    if (u32(b, binAt + 4) != 0x004E4942 || binAt + 8 + binLength > b.size())
    {
      throw Error("glb reader: bad BIN chunk");
    }
    bin.assign(b.begin() + binAt + 8, b.begin() + binAt + 8 + binLength);
  }
  const nlohmann::json& node = r.doc["nodes"][0];
  std::array<double, 3> t = node.value("translation", std::array<double, 3>{ 0, 0, 0 });
  std::array<double, 3> s = node.value("scale", std::array<double, 3>{ 1, 1, 1 });
  const nlohmann::json& prim = r.doc["meshes"][0]["primitives"][0];
  std::vector<double> pos, nor, col;
  if (prim.contains("extensions") && prim["extensions"].contains("KHR_draco_mesh_compression"))
  {
#ifdef UM_WEB_HAVE_DRACO
    const nlohmann::json& ext = prim["extensions"]["KHR_draco_mesh_compression"];
    const nlohmann::json& v = r.doc["bufferViews"][ext["bufferView"].get<int>()];
    draco::DecoderBuffer in;
    in.Init(reinterpret_cast<const char*>(bin.data()) + v.value("byteOffset", 0),
      v["byteLength"].get<std::size_t>());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    if (!decoded.ok())
    {
      throw Error("glb reader: Draco decoding failed");
    }
    const auto& m = decoded.value();
    auto grab = [&](const char* name, std::vector<double>& out)
    {
      if (!ext["attributes"].contains(name))
      {
        return;
      }
      const draco::PointAttribute* att = m->GetAttributeByUniqueId(ext["attributes"][name]);
      if (!att)
      {
        throw Error("glb reader: Draco attribute missing");
      }
      out.resize(3 * m->num_points());
      for (std::uint32_t i = 0; i < m->num_points(); ++i)
      {
        std::array<float, 3> f;
        att->ConvertValue<float, 3>(att->mapped_index(draco::PointIndex(i)), f.data());
        for (int k = 0; k < 3; ++k)
        {
          out[3 * i + k] = f[k];
        }
      }
    };
    grab("POSITION", pos);
    grab("NORMAL", nor);
    grab("COLOR_0", col);
    for (std::uint32_t f = 0; f < m->num_faces(); ++f)
    {
      for (int k = 0; k < 3; ++k)
      {
        r.indices.push_back(m->face(draco::FaceIndex(f))[k].value());
      }
    }
#else
    throw Error("glb reader: built without Draco");
#endif
  }
  else
  {
    int c = 0;
    pos = accessorValues(r.doc, bin, prim["attributes"]["POSITION"], c);
    if (prim["attributes"].contains("NORMAL"))
    {
      nor = accessorValues(r.doc, bin, prim["attributes"]["NORMAL"], c);
    }
    if (prim["attributes"].contains("COLOR_0"))
    {
      col = accessorValues(r.doc, bin, prim["attributes"]["COLOR_0"], c);
    }
    for (double x : accessorValues(r.doc, bin, prim["indices"], c))
    {
      r.indices.push_back(static_cast<std::uint32_t>(x));
    }
  }
  for (std::size_t i = 0; i < pos.size() / 3; ++i)
  {
    const double gx = pos[3 * i] * s[0] + t[0], gy = pos[3 * i + 1] * s[1] + t[1],
                 gz = pos[3 * i + 2] * s[2] + t[2];
    r.points.emplace_back(gx, -gz, gy); // y up -> z up
  }
  for (std::size_t i = 0; i < nor.size() / 3; ++i)
  {
    r.normals.emplace_back(nor[3 * i], -nor[3 * i + 2], nor[3 * i + 1]);
  }
  // Colours from Draco come back as floats in [0,1] (ConvertValue normalises): same scale.
  for (std::size_t i = 0; i < col.size() / 3; ++i)
  {
    std::array<std::uint8_t, 3> c;
    for (int k = 0; k < 3; ++k)
    {
      c[k] = static_cast<std::uint8_t>(std::lround(col[3 * i + k] * 255.0));
    }
    r.colors.push_back(c);
  }
  return r;
}

inline ReadGlb readGlbFile(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  std::vector<std::uint8_t> b(
    (std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return readGlb(b);
}
} // namespace glbread
} // namespace um
