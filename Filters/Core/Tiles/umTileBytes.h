// Bytes in, bytes out for the files the tiled pipeline's processes hand each other (tile
// results, prepared seam windows): plain values and vectors of them, host byte order (the
// processes of one run share a machine or an architecture). Internal to the Tiles module.
#pragma once

#include "umTypes.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace um
{
namespace tiles
{
class ByteWriter
{
public:
  template <class T>
  void put(const T& v)
  {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    this->Bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void putVector(const std::vector<T>& v)
  {
    this->put<std::uint64_t>(v.size());
    if (!v.empty())
      this->Bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void putString(const std::string& s)
  {
    this->put<std::uint64_t>(s.size());
    this->Bytes += s;
  }
  std::string Bytes;
};

class ByteReader
{
public:
  ByteReader(std::string bytes, std::string what)
    : Bytes(std::move(bytes))
    , What(std::move(what))
  {
  }
  template <class T>
  T get()
  {
    T v;
    this->take(&v, sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> getVector()
  {
    const auto n = this->get<std::uint64_t>();
    if (n > (this->Bytes.size() - this->Pos) / sizeof(T))
      throw Error(this->What + ": truncated");
    std::vector<T> v(n);
    this->take(v.data(), n * sizeof(T));
    return v;
  }
  std::string getString()
  {
    const auto n = this->get<std::uint64_t>();
    if (n > this->Bytes.size() - this->Pos)
      throw Error(this->What + ": truncated");
    std::string s = this->Bytes.substr(this->Pos, n);
    this->Pos += n;
    return s;
  }
  /// Reads the leading magic number; throws "<What>: not <kind>" when it differs.
  void expectMagic(std::uint32_t magic, const std::string& kind)
  {
    if (this->get<std::uint32_t>() != magic)
      throw Error(this->What + ": not " + kind);
  }
  void expectEnd() const
  {
    if (this->Pos != this->Bytes.size())
      throw Error(this->What + ": trailing bytes");
  }

private:
  void take(void* out, std::size_t n)
  {
    if (n > this->Bytes.size() - this->Pos)
      throw Error(this->What + ": truncated");
    if (n)
      std::memcpy(out, this->Bytes.data() + this->Pos, n);
    this->Pos += n;
  }
  std::string Bytes;
  std::string What;
  std::size_t Pos = 0;
};

/// The file at `path` to read, its magic number checked ("'<path>': not <kind>" otherwise).
ByteReader readByteFile(const std::string& path, std::uint32_t magic, const std::string& kind);

/// Writes `bytes` to `path` atomically (a .part file renamed). Throws um::Error on failure.
void writeBytes(const std::string& path, const std::string& bytes);
/// The whole file; throws um::Error ("cannot open <what>") when it cannot be read.
std::string readBytes(const std::string& path, const std::string& what);
} // namespace tiles
} // namespace um
