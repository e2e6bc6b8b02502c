#include "umTileBytes.h"

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <iterator>

namespace um
{
namespace tiles
{
void writeBytes(const std::string& path, const std::string& bytes)
{
  const std::string part = path + ".part";
  std::FILE* f = std::fopen(part.c_str(), "wb");
  if (!f)
    throw Error("'" + part + "': cannot open (" + std::strerror(errno) + ")");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (std::fclose(f) != 0 || !ok || std::rename(part.c_str(), path.c_str()) != 0)
  {
    std::remove(part.c_str());
    throw Error("'" + path + "': write failed (" + std::strerror(errno) + ")");
  }
}

std::string readBytes(const std::string& path, const std::string& what)
{
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw Error("'" + path + "': cannot open " + what);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

ByteReader readByteFile(const std::string& path, std::uint32_t magic, const std::string& kind)
{
  ByteReader in(readBytes(path, kind), "'" + path + "'");
  in.expectMagic(magic, kind);
  return in;
}
} // namespace tiles
} // namespace um
