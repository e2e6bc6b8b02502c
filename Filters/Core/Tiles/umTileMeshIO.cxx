#include "umTileMeshIO.h"

#include <cerrno>
#include <cstring>
#include <limits>
#include <sstream>

namespace um
{
namespace tiles
{
namespace
{
std::FILE* openOrThrow(const std::string& path, const char* mode)
{
  std::FILE* f = std::fopen(path.c_str(), mode);
  if (!f)
    throw Error("'" + path + "': cannot open (" + std::strerror(errno) + ")");
  return f;
}

void writeAll(std::FILE* f, const void* data, std::size_t bytes, const std::string& path)
{
  if (bytes && std::fwrite(data, 1, bytes, f) != bytes)
    throw Error("'" + path + "': write failed (" + std::strerror(errno) + ")");
}

void readAll(std::FILE* f, void* data, std::size_t bytes, const std::string& path)
{
  if (bytes && std::fread(data, 1, bytes, f) != bytes)
    throw Error("'" + path + "': truncated file");
}

void closeOrThrow(std::FILE* f, const std::string& path)
{
  if (std::fclose(f) != 0)
    throw Error("'" + path + "': write failed (" + std::strerror(errno) + ")");
}

void append(std::FILE* out, const std::string& from, const std::string& outPath)
{
  std::FILE* in = openOrThrow(from, "rb");
  std::vector<char> buf(1 << 20);
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), in)) > 0)
  {
    if (std::fwrite(buf.data(), 1, n, out) != n)
    {
      std::fclose(in);
      throw Error("'" + outPath + "': write failed (" + std::strerror(errno) + ")");
    }
  }
  std::fclose(in);
}
} // namespace

void writePiece(const std::string& path, const Piece& p)
{
  std::FILE* f = openOrThrow(path, "wb");
  const std::uint64_t n[2] = { p.mesh.points.size(), p.mesh.triangles.size() };
  try
  {
    writeAll(f, n, sizeof(n), path);
    writeAll(f, p.mesh.points.data(), n[0] * sizeof(Vec3), path);
    writeAll(f, p.mesh.triangles.data(), n[1] * sizeof(Tri), path);
    writeAll(f, p.tag.data(), p.tag.size() * sizeof(std::int32_t), path);
  }
  catch (...)
  {
    std::fclose(f);
    throw;
  }
  closeOrThrow(f, path);
}

Piece readPiece(const std::string& path)
{
  std::FILE* f = openOrThrow(path, "rb");
  Piece p;
  try
  {
    std::uint64_t n[2];
    readAll(f, n, sizeof(n), path);
    if (n[0] > (1ull << 31) || n[1] > (1ull << 32))
      throw Error("'" + path + "': not a piece file");
    p.mesh.points.resize(n[0]);
    p.mesh.triangles.resize(n[1]);
    p.tag.resize(n[0]);
    readAll(f, p.mesh.points.data(), n[0] * sizeof(Vec3), path);
    readAll(f, p.mesh.triangles.data(), n[1] * sizeof(Tri), path);
    readAll(f, p.tag.data(), n[0] * sizeof(std::int32_t), path);
  }
  catch (...)
  {
    std::fclose(f);
    throw;
  }
  std::fclose(f);
  return p;
}

PlyStreamWriter::PlyStreamWriter(const std::string& path)
  : Path(path)
{
  this->V = openOrThrow(path + ".vertices.part", "wb");
  try
  {
    this->F = openOrThrow(path + ".faces.part", "wb");
  }
  catch (...)
  {
    std::fclose(this->V);
    std::remove((path + ".vertices.part").c_str());
    throw;
  }
}

PlyStreamWriter::~PlyStreamWriter()
{
  if (this->V)
    std::fclose(this->V);
  if (this->F)
    std::fclose(this->F);
  std::remove((this->Path + ".vertices.part").c_str());
  std::remove((this->Path + ".faces.part").c_str());
  if (!this->Done)
    std::remove((this->Path + ".part").c_str());
}

std::int64_t PlyStreamWriter::addVertex(const Vec3& p)
{
  writeAll(this->V, p.data(), 3 * sizeof(double), this->Path);
  return this->NumVertices++;
}

void PlyStreamWriter::addFace(std::int64_t a, std::int64_t b, std::int64_t c)
{
  if (a < 0 || b < 0 || c < 0 || a >= this->NumVertices || b >= this->NumVertices ||
    c >= this->NumVertices || this->NumVertices > std::numeric_limits<std::int32_t>::max())
    throw Error("'" + this->Path + "': face index out of range");
  unsigned char rec[13];
  rec[0] = 3;
  const std::int32_t ids[3] = { static_cast<std::int32_t>(a), static_cast<std::int32_t>(b),
    static_cast<std::int32_t>(c) };
  std::memcpy(rec + 1, ids, 12);
  writeAll(this->F, rec, sizeof(rec), this->Path);
  ++this->NumFaces;
}

void PlyStreamWriter::finish()
{
  closeOrThrow(this->V, this->Path);
  this->V = nullptr;
  closeOrThrow(this->F, this->Path);
  this->F = nullptr;
  const std::string part = this->Path + ".part";
  std::FILE* out = openOrThrow(part, "wb");
  try
  {
    const std::string header = "ply\nformat binary_little_endian 1.0\ncomment UrbanMesh tiled "
                               "pipeline\n"
                               "element vertex " +
      std::to_string(this->NumVertices) +
      "\nproperty double x\nproperty double y\nproperty double z\nelement "
      "face " +
      std::to_string(this->NumFaces) + "\nproperty list uchar int vertex_indices\nend_header\n";
    writeAll(out, header.data(), header.size(), part);
    append(out, this->Path + ".vertices.part", part);
    append(out, this->Path + ".faces.part", part);
  }
  catch (...)
  {
    std::fclose(out);
    throw;
  }
  closeOrThrow(out, part);
  if (std::rename(part.c_str(), this->Path.c_str()) != 0)
    throw Error("'" + this->Path + "': cannot rename into place (" + std::strerror(errno) + ")");
  this->Done = true;
}

void writePly(const std::string& path, const TriangleMesh& mesh)
{
  PlyStreamWriter w(path);
  for (const Vec3& p : mesh.points)
    w.addVertex(p);
  for (const Tri& t : mesh.triangles)
    w.addFace(t[0], t[1], t[2]);
  w.finish();
}
TriangleMesh readPly(const std::string& path)
{
  std::FILE* f = openOrThrow(path, "rb");
  TriangleMesh mesh;
  try
  {
    auto line = [&]() -> std::string
    {
      std::string s;
      int ch;
      while ((ch = std::fgetc(f)) != EOF && ch != '\n')
        s += static_cast<char>(ch);
      if (ch == EOF)
        throw Error("'" + path + "': truncated PLY header");
      return s;
    };
    // The exact header PlyStreamWriter::finish() writes, comments aside.
    const char* expected[] = { "ply", "format binary_little_endian 1.0", nullptr,
      "property double x", "property double y", "property double z", nullptr,
      "property list uchar int vertex_indices", "end_header" };
    long long counts[2] = { -1, -1 };
    int count = 0;
    for (const char* want : expected)
    {
      std::string s = line();
      while (s.rfind("comment", 0) == 0)
        s = line();
      if (want)
      {
        if (s != want)
          throw Error("'" + path + "': not a PLY of the tiled pipeline (header line '" + s + "')");
        continue;
      }
      std::istringstream in(s);
      std::string element, name;
      in >> element >> name >> counts[count];
      if (element != "element" || name != (count == 0 ? "vertex" : "face") || !in ||
        counts[count] < 0 || counts[count] > std::numeric_limits<std::int32_t>::max())
        throw Error("'" + path + "': not a PLY of the tiled pipeline (header line '" + s + "')");
      ++count;
    }
    mesh.points.resize(static_cast<std::size_t>(counts[0]));
    std::vector<double> xyz(3 * static_cast<std::size_t>(counts[0]));
    readAll(f, xyz.data(), xyz.size() * sizeof(double), path);
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
      mesh.points[i] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    mesh.triangles.resize(static_cast<std::size_t>(counts[1]));
    std::vector<unsigned char> rec(13 * static_cast<std::size_t>(counts[1]));
    readAll(f, rec.data(), rec.size(), path);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    {
      const unsigned char* r = &rec[13 * i];
      Tri& t = mesh.triangles[i];
      std::memcpy(t.data(), r + 1, 12);
      if (r[0] != 3)
        throw Error("'" + path + "': face " + std::to_string(i) + " is not a triangle");
      for (std::int32_t v : t)
        if (v < 0 || v >= counts[0])
          throw Error("'" + path + "': face " + std::to_string(i) + " has an index out of range");
    }
  }
  catch (...)
  {
    std::fclose(f);
    throw;
  }
  std::fclose(f);
  return mesh;
}
} // namespace tiles
} // namespace um
