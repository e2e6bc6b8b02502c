// Byte-level helpers of the LAS reader and writer: little-endian loads/stores and a FILE wrapper
// whose every short read or failed write becomes one LasError naming the file.
// \bug Loads and stores assume a little-endian host (x86, ARM as configured by Debian).
#pragma once

#include "umLas.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace um
{
namespace las
{
namespace io
{
template <typename T>
inline T get(const unsigned char* p)
{
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

template <typename T>
inline void put(unsigned char* p, T v)
{
  std::memcpy(p, &v, sizeof(T));
}

class File
{
public:
  File(const std::string& path, const char* mode)
    : Path(path)
  {
    this->F = std::fopen(path.c_str(), mode);
    if (!this->F)
    {
      throw LasError("'" + path + "': cannot open (" + std::strerror(errno) + ")");
    }
    if (mode[0] == 'r')
    {
      if (fseeko(this->F, 0, SEEK_END) != 0)
      {
        std::fclose(this->F);
        throw LasError("'" + path + "': cannot seek (not a regular file?)");
      }
      this->Size = static_cast<std::uint64_t>(ftello(this->F));
      fseeko(this->F, 0, SEEK_SET);
    }
  }
  ~File()
  {
    if (this->F)
    {
      std::fclose(this->F);
    }
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  const std::string& path() const { return this->Path; }
  std::uint64_t size() const { return this->Size; }

  void readAt(std::uint64_t at, void* dst, std::size_t bytes, const std::string& what)
  {
    if (at != this->Pos && fseeko(this->F, static_cast<off_t>(at), SEEK_SET) != 0)
    {
      throw LasError("'" + this->Path + "': cannot seek to " + what);
    }
    const std::size_t got = bytes ? std::fread(dst, 1, bytes, this->F) : 0;
    this->Pos = at + got;
    if (got != bytes)
    {
      throw LasError("'" + this->Path + "': truncated: the file ends inside " + what);
    }
  }

  void write(const void* src, std::size_t bytes)
  {
    if (bytes && std::fwrite(src, 1, bytes, this->F) != bytes)
    {
      throw LasError("'" + this->Path + "': write failed (" + std::strerror(errno) + ")");
    }
  }

  /// Closes, reporting a failed flush (disk full) as an error.
  void close()
  {
    std::FILE* f = this->F;
    this->F = nullptr;
    if (std::fclose(f) != 0)
    {
      throw LasError("'" + this->Path + "': write failed (" + std::strerror(errno) + ")");
    }
  }

private:
  std::string Path;
  std::FILE* F = nullptr;
  std::uint64_t Size = 0;
  std::uint64_t Pos = 0;
};
} // namespace io
} // namespace las
} // namespace um
