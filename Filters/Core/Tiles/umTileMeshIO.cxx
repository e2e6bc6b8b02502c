#include "umTileMeshIO.h"

#include "umPlyScalar.h"

#include <cerrno>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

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
namespace
{
struct PlyProperty
{
  std::string name, type, countType; // countType: list properties only
};
struct PlyElement
{
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

// The body of a binary file through a buffer of its own: a value at a time, but no stream call
// per value.
class ByteSource
{
public:
  ByteSource(std::FILE* f, const std::string& path)
    : F(f)
    , Path(path)
    , Buf(1 << 20)
  {
  }
  const unsigned char* take(std::size_t n)
  {
    if (this->End - this->Pos < n)
    {
      std::memmove(this->Buf.data(), this->Buf.data() + this->Pos, this->End - this->Pos);
      this->End -= this->Pos;
      this->Pos = 0;
      this->End +=
        std::fread(this->Buf.data() + this->End, 1, this->Buf.size() - this->End, this->F);
      if (this->End < n)
        throw Error("'" + this->Path + "': truncated file");
    }
    const unsigned char* p = this->Buf.data() + this->Pos;
    this->Pos += n;
    return p;
  }

private:
  std::FILE* F;
  const std::string& Path;
  std::vector<unsigned char> Buf;
  std::size_t Pos = 0, End = 0;
};
} // namespace

TriangleMesh readPly(const std::string& path, const PlyReadOptions& options)
{
  std::FILE* f = openOrThrow(path, "rb");
  TriangleMesh mesh;
  const auto bad = [&](const std::string& why) { return Error("'" + path + "': " + why); };
  try
  {
    auto line = [&]() -> std::string
    {
      std::string s;
      int ch;
      while ((ch = std::fgetc(f)) != EOF && ch != '\n')
        s += static_cast<char>(ch);
      if (ch == EOF)
        throw bad("truncated PLY header");
      if (!s.empty() && s.back() == '\r')
        s.pop_back();
      return s;
    };
    if (line().rfind("ply", 0) != 0)
      throw bad("not a PLY file");
    std::vector<PlyElement> elements;
    std::string format;
    for (std::string s = line(); s != "end_header"; s = line())
    {
      std::istringstream in(s);
      std::string word;
      in >> word;
      if (word == "format")
        in >> format;
      else if (word == "element")
      {
        PlyElement e;
        in >> e.name >> e.count;
        if (!in || e.count < 0 || e.count > std::numeric_limits<std::int32_t>::max())
          throw bad("bad element line '" + s + "'");
        elements.push_back(e);
      }
      else if (word == "property")
      {
        if (elements.empty())
          throw bad("property before any element");
        PlyProperty p;
        in >> p.type;
        if (p.type == "list")
          in >> p.countType >> p.type;
        in >> p.name;
        if (plyTypeSize(p.type) == 0 || (!p.countType.empty() && plyTypeSize(p.countType) == 0))
          throw bad("unknown property type in '" + s + "'");
        elements.back().properties.push_back(p);
      }
    }
    if (format != "binary_little_endian")
      throw bad("only binary little-endian PLY is read (as the tiled pipeline writes it)");
    ByteSource body(f, path);
    long long vertices = -1;
    for (const PlyElement& e : elements)
    {
      const bool vertex = e.name == "vertex", face = e.name == "face";
      int xyz[3] = { -1, -1, -1 };
      for (std::size_t k = 0; k < e.properties.size(); ++k)
        for (int a = 0; a < 3; ++a)
          if (e.properties[k].countType.empty() &&
            e.properties[k].name == std::string(1, static_cast<char>('x' + a)))
            xyz[a] = static_cast<int>(k);
      if (vertex)
      {
        if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
          throw bad("the vertices have no x, y, z");
        mesh.points.resize(static_cast<std::size_t>(e.count));
        vertices = e.count;
      }
      for (long long r = 0; r < e.count; ++r)
        for (std::size_t k = 0; k < e.properties.size(); ++k)
        {
          const PlyProperty& p = e.properties[k];
          const auto size = static_cast<std::size_t>(plyTypeSize(p.type));
          if (p.countType.empty())
          {
            const unsigned char* v = body.take(size);
            if (vertex)
              for (int a = 0; a < 3; ++a)
                if (xyz[a] == static_cast<int>(k))
                  mesh.points[static_cast<std::size_t>(r)][a] = plyValue(v, p.type);
            continue;
          }
          const double n = plyValue(body.take(plyTypeSize(p.countType)), p.countType);
          if (!(n >= 0 && n <= 1e6))
            throw bad("bad list length");
          const auto count = static_cast<std::size_t>(n);
          const bool corners = face && (p.name == "vertex_indices" || p.name == "vertex_index");
          if (corners && count != 3 && !options.triangulate)
            throw bad("face " + std::to_string(r) + " is not a triangle");
          std::int64_t first = 0, previous = 0;
          for (std::size_t c = 0; c < count; ++c)
          {
            const double id = plyValue(body.take(size), p.type);
            if (!corners)
              continue;
            if (vertices < 0 || !(id >= 0 && id < static_cast<double>(vertices)))
              throw bad("face " + std::to_string(r) + " has an index out of range");
            const auto v = static_cast<std::int64_t>(id);
            if (c == 0)
              first = v;
            else if (c >= 2)
              mesh.triangles.push_back({ static_cast<std::int32_t>(first),
                static_cast<std::int32_t>(previous), static_cast<std::int32_t>(v) });
            previous = v;
          }
        }
    }
    if (options.requireFinite)
      for (const Vec3& p : mesh.points)
        if (!p.allFinite())
          throw bad("a vertex is not finite");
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
