#include "umTestPly.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

namespace um
{
namespace
{
enum class Type
{
  I8,
  U8,
  I16,
  U16,
  I32,
  U32,
  F32,
  F64
};

Type parseType(const std::string& t)
{
  if (t == "char" || t == "int8")
    return Type::I8;
  if (t == "uchar" || t == "uint8")
    return Type::U8;
  if (t == "short" || t == "int16")
    return Type::I16;
  if (t == "ushort" || t == "uint16")
    return Type::U16;
  if (t == "int" || t == "int32")
    return Type::I32;
  if (t == "uint" || t == "uint32")
    return Type::U32;
  if (t == "float" || t == "float32")
    return Type::F32;
  if (t == "double" || t == "float64")
    return Type::F64;
  throw Error("PLY: unknown property type '" + t + "'");
}

std::size_t sizeOf(Type t)
{
  switch (t)
  {
    case Type::I8:
    case Type::U8:
      return 1;
    case Type::I16:
    case Type::U16:
      return 2;
    case Type::I32:
    case Type::U32:
    case Type::F32:
      return 4;
    default:
      return 8;
  }
}

template <class T>
double as(const char* p)
{
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

/// The value of type t at p, bytes reversed first when swap (file and host endian differ).
double decode(const char* p, Type t, bool swap)
{
  char b[8];
  if (swap)
  {
    const std::size_t n = sizeOf(t);
    for (std::size_t i = 0; i < n; ++i)
      b[i] = p[n - 1 - i];
    p = b;
  }
  switch (t)
  {
    case Type::I8:
      return as<std::int8_t>(p);
    case Type::U8:
      return as<std::uint8_t>(p);
    case Type::I16:
      return as<std::int16_t>(p);
    case Type::U16:
      return as<std::uint16_t>(p);
    case Type::I32:
      return as<std::int32_t>(p);
    case Type::U32:
      return as<std::uint32_t>(p);
    case Type::F32:
      return as<float>(p);
    default:
      return as<double>(p);
  }
}

bool hostIsLittleEndian()
{
  const std::uint16_t one = 1;
  char c;
  std::memcpy(&c, &one, 1);
  return c == 1;
}

// Slots a property value can go to: x y z, nx ny nz, then the extra names in order.
constexpr int kNoSlot = -1;
constexpr int kFirstExtra = 6;

struct Property
{
  std::string name;
  Type type = Type::F32;
  bool list = false;
  Type countType = Type::U8;
  int slot = kNoSlot;
  bool indices = false; ///< the face's corner list
};

struct Element
{
  std::string name;
  std::size_t count = 0;
  std::vector<Property> props;
};

/// Values of the body, one at a time, from binary records or ascii words.
class Body
{
public:
  Body(std::istream& in, bool ascii, bool swap, const std::string& path)
    : In(in)
    , Ascii(ascii)
    , Swap(swap)
    , Path(path)
    , Buffer(ascii ? 0 : 1 << 20)
  {
  }

  double value(Type t)
  {
    if (Ascii)
      return word();
    return decode(take(sizeOf(t)), t, Swap);
  }

  /// n contiguous bytes of the binary body.
  const char* take(std::size_t n)
  {
    if (End - Pos < n)
      refill(n);
    const char* p = Buffer.data() + Pos;
    Pos += n;
    return p;
  }

private:
  void refill(std::size_t n)
  {
    std::memmove(Buffer.data(), Buffer.data() + Pos, End - Pos);
    End -= Pos;
    Pos = 0;
    if (Buffer.size() < n)
      Buffer.resize(n);
    In.read(Buffer.data() + End, static_cast<std::streamsize>(Buffer.size() - End));
    End += static_cast<std::size_t>(In.gcount());
    if (End < n)
      throw Error("PLY: truncated body in " + Path);
  }

  double word()
  {
    if (!(In >> Word))
      throw Error("PLY: truncated body in " + Path);
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(Word.c_str(), &end);
    if (end == Word.c_str() || *end != '\0' || errno == ERANGE)
      throw Error("PLY: bad number '" + Word + "' in " + Path);
    return v;
  }

  std::istream& In;
  bool Ascii;
  bool Swap;
  const std::string& Path;
  std::vector<char> Buffer;
  std::size_t Pos = 0, End = 0;
  std::string Word;
};

std::vector<Element> readHeader(std::istream& in, const std::string& path, bool& ascii, bool& big)
{
  std::string line;
  auto next = [&]()
  {
    if (!std::getline(in, line))
      throw Error("PLY: no end_header in " + path);
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
  };
  next();
  if (line != "ply")
    throw Error("PLY: not a PLY file: " + path);
  std::vector<Element> elements;
  bool haveFormat = false;
  for (next(); line != "end_header"; next())
  {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "format")
    {
      std::string f;
      s >> f;
      ascii = f == "ascii";
      big = f == "binary_big_endian";
      if (!ascii && !big && f != "binary_little_endian")
        throw Error("PLY: unknown format '" + f + "' in " + path);
      haveFormat = true;
    }
    else if (key == "element")
    {
      Element e;
      long long n = -1;
      if (!(s >> e.name >> n) || n < 0)
        throw Error("PLY: bad element line '" + line + "' in " + path);
      e.count = static_cast<std::size_t>(n);
      elements.push_back(e);
    }
    else if (key == "property")
    {
      if (elements.empty())
        throw Error("PLY: property before any element in " + path);
      Property p;
      std::string t;
      s >> t;
      if (t == "list")
      {
        std::string ct, it;
        s >> ct >> it;
        p.list = true;
        p.countType = parseType(ct);
        p.type = parseType(it);
      }
      else
        p.type = parseType(t);
      if (!(s >> p.name))
        throw Error("PLY: property without a name in " + path);
      elements.back().props.push_back(p);
    }
    else if (key != "comment" && key != "obj_info" && !key.empty())
      throw Error("PLY: unknown header line '" + line + "' in " + path);
  }
  if (!haveFormat)
    throw Error("PLY: no format line in " + path);
  return elements;
}
} // namespace

TestPly readTestPly(const std::string& path, const std::vector<std::string>& extra, bool faces)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error("cannot open " + path);
  bool ascii = false, big = false;
  std::vector<Element> elements = readHeader(in, path, ascii, big);

  static const char* const kSlotNames[kFirstExtra] = { "x", "y", "z", "nx", "ny", "nz" };
  TestPly out;
  Element* vertex = nullptr;
  std::vector<bool> found(kFirstExtra + extra.size(), false);
  for (Element& e : elements)
  {
    if (e.name == "vertex" && !vertex)
    {
      vertex = &e;
      for (Property& p : e.props)
      {
        if (p.list)
          continue;
        for (int k = 0; k < kFirstExtra; ++k)
          if (p.name == kSlotNames[k])
            p.slot = k;
        for (std::size_t k = 0; k < extra.size(); ++k)
          if (p.name == extra[k])
            p.slot = kFirstExtra + static_cast<int>(k);
        if (p.slot != kNoSlot)
          found[p.slot] = true;
      }
    }
    else if (e.name == "face" && faces)
    {
      for (Property& p : e.props)
      {
        p.indices = p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
        if (p.indices)
          out.mesh.triangles.reserve(e.count); // most files hold triangles
      }
    }
  }
  if (!vertex || !found[0] || !found[1] || !found[2])
    throw Error("PLY: no vertex element with x y z in " + path);

  const std::size_t nv = vertex->count;
  out.mesh.points.assign(nv, Vec3::Zero());
  const bool normals = found[3] && found[4] && found[5];
  if (normals)
    out.normals.assign(nv, Vec3::Zero());
  std::vector<std::vector<float>*> extraOut(extra.size(), nullptr);
  for (std::size_t k = 0; k < extra.size(); ++k)
    if (found[kFirstExtra + k])
      extraOut[k] = &(out.extra[extra[k]] = std::vector<float>(nv, 0.0f));

  Body body(in, ascii, big == hostIsLittleEndian(), path);
  std::vector<std::int32_t> corners;
  for (const Element& e : elements)
  {
    const bool isVertex = &e == vertex;
    for (std::size_t r = 0; r < e.count; ++r)
    {
      for (const Property& p : e.props)
      {
        if (p.list)
        {
          const double n = body.value(p.countType);
          if (!(n >= 0) || n != static_cast<double>(static_cast<std::size_t>(n)))
            throw Error("PLY: bad list length in " + path);
          const auto count = static_cast<std::size_t>(n);
          if (!p.indices)
          {
            for (std::size_t i = 0; i < count; ++i)
              body.value(p.type);
            continue;
          }
          corners.resize(count);
          for (std::size_t i = 0; i < count; ++i)
          {
            const double v = body.value(p.type);
            if (!(v >= 0) || v >= static_cast<double>(nv))
              throw Error("PLY: face index outside the vertices in " + path);
            corners[i] = static_cast<std::int32_t>(v);
          }
          ++out.polygons;
          for (std::size_t k = 2; k < count; ++k)
            out.mesh.triangles.push_back({ corners[0], corners[k - 1], corners[k] });
          continue;
        }
        const double v = body.value(p.type);
        if (!isVertex || p.slot == kNoSlot)
          continue;
        if (p.slot < 3)
          out.mesh.points[r][p.slot] = v;
        else if (p.slot < kFirstExtra)
        {
          if (normals)
            out.normals[r][p.slot - 3] = v;
        }
        else
          (*extraOut[p.slot - kFirstExtra])[r] = static_cast<float>(v);
      }
    }
  }
  return out;
}

TriangleMesh readTestPlyMesh(const std::string& path)
{
  return readTestPly(path).mesh;
}
} // namespace um
