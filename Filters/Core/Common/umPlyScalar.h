// PLY scalar property types: their byte sizes and little-endian values as double. Shared by the
// streaming point reader of the tiled pipeline and the district tileset's mesh reader.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

namespace um
{
/// Bytes of a PLY scalar type (char ... double, also the int8 ... float64 spellings); 0: unknown.
inline int plyTypeSize(const std::string& t)
{
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8")
    return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16")
    return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32")
    return 4;
  if (t == "double" || t == "float64")
    return 8;
  return 0;
}

/// The value at `p` of PLY type `t` (host byte order = little-endian files), as double.
inline double plyValue(const unsigned char* p, const std::string& t)
{
  switch (plyTypeSize(t))
  {
    case 1:
      return (t == "char" || t == "int8")
        ? static_cast<double>(*reinterpret_cast<const std::int8_t*>(p))
        : static_cast<double>(*p);
    case 2:
    {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return (t == "short" || t == "int16") ? static_cast<double>(static_cast<std::int16_t>(v)) : v;
    }
    case 4:
    {
      if (t == "float" || t == "float32")
      {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return (t == "int" || t == "int32") ? static_cast<double>(static_cast<std::int32_t>(v)) : v;
    }
    default:
    {
      double d;
      std::memcpy(&d, p, 8);
      return d;
    }
  }
}
} // namespace um
