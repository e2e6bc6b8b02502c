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

/// A PLY scalar type resolved once (a reader then decodes values without comparing names).
enum class PlyScalar : std::uint8_t
{
  Unknown,
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Float32,
  Float64
};

/// The type named `t` (both spellings); PlyScalar::Unknown for another name.
inline PlyScalar plyScalarOf(const std::string& t)
{
  if (t == "char" || t == "int8")
    return PlyScalar::Int8;
  if (t == "uchar" || t == "uint8")
    return PlyScalar::UInt8;
  if (t == "short" || t == "int16")
    return PlyScalar::Int16;
  if (t == "ushort" || t == "uint16")
    return PlyScalar::UInt16;
  if (t == "int" || t == "int32")
    return PlyScalar::Int32;
  if (t == "uint" || t == "uint32")
    return PlyScalar::UInt32;
  if (t == "float" || t == "float32")
    return PlyScalar::Float32;
  if (t == "double" || t == "float64")
    return PlyScalar::Float64;
  return PlyScalar::Unknown;
}

/// The value at `p` of PLY type `t` (host byte order = little-endian files), as double; an
/// unknown type reads as a double.
inline double plyValue(const unsigned char* p, PlyScalar t)
{
  switch (t)
  {
    case PlyScalar::Int8:
      return static_cast<double>(*reinterpret_cast<const std::int8_t*>(p));
    case PlyScalar::UInt8:
      return static_cast<double>(*p);
    case PlyScalar::Int16:
    case PlyScalar::UInt16:
    {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return t == PlyScalar::Int16 ? static_cast<double>(static_cast<std::int16_t>(v)) : v;
    }
    case PlyScalar::Float32:
    {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case PlyScalar::Int32:
    case PlyScalar::UInt32:
    {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return t == PlyScalar::Int32 ? static_cast<double>(static_cast<std::int32_t>(v)) : v;
    }
    default:
    {
      double d;
      std::memcpy(&d, p, 8);
      return d;
    }
  }
}

/// The value at `p` of PLY type `t` (host byte order = little-endian files), as double.
inline double plyValue(const unsigned char* p, const std::string& t)
{
  return plyValue(p, plyScalarOf(t));
}
} // namespace um
