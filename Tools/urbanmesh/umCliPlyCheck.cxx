// Full walk of a PLY file and a count guard on VTK XML polydata (see umCliPlyCheck.h).
#include "umCliPlyCheck.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

namespace umCli
{
namespace
{
// vtkPLY reads lines with fgets into 4,096 bytes: a longer line is cut and its rest read as the
// next one.
constexpr std::size_t kMaxLine = 4000;

struct Type
{
  const char* name;
  int size;
  char kind; // 'i' signed integer, 'u' unsigned integer, 'f' floating point
};

const Type kTypes[] = { { "char", 1, 'i' }, { "int8", 1, 'i' }, { "uchar", 1, 'u' },
  { "uint8", 1, 'u' }, { "short", 2, 'i' }, { "int16", 2, 'i' }, { "ushort", 2, 'u' },
  { "uint16", 2, 'u' }, { "int", 4, 'i' }, { "int32", 4, 'i' }, { "uint", 4, 'u' },
  { "uint32", 4, 'u' }, { "float", 4, 'f' }, { "float32", 4, 'f' }, { "double", 8, 'f' },
  { "float64", 8, 'f' } };

const Type* findType(const std::string& name)
{
  for (const Type& t : kTypes)
  {
    if (name == t.name)
    {
      return &t;
    }
  }
  return nullptr;
}

struct Property
{
  std::string name;
  const Type* type = nullptr;      // the value, or the list's items
  const Type* countType = nullptr; // lists only
};

struct Element
{
  std::string name;
  long long count = 0;
  std::vector<Property> props;
};

/// Thrown inside the walk, caught by plyProblem().
struct Problem
{
  std::string text;
};

[[noreturn]] void fail(const std::string& text)
{
  throw Problem{ text };
}

std::vector<std::string> words(const std::string& line)
{
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size())
  {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r'))
    {
      ++i;
    }
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r')
    {
      ++j;
    }
    if (j > i)
    {
      out.push_back(line.substr(i, j - i));
    }
    i = j;
  }
  return out;
}

bool parseCount(const std::string& word, long long& value)
{
  if (word.empty() || word.size() > 18 || word.find_first_not_of("0123456789") != std::string::npos)
  {
    return false;
  }
  value = std::stoll(word);
  return true;
}

std::string quoted(const std::string& s)
{
  std::string out = "'";
  for (char c : s.substr(0, 60))
  {
    out += (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) ? '?' : c;
  }
  return out + (s.size() > 60 ? "...'" : "'");
}

/// Integer range of a PLY integer type.
void rangeOf(const Type& t, long long& lo, long long& hi)
{
  const int bits = 8 * t.size;
  if (t.kind == 'u')
  {
    lo = 0;
    hi = (1LL << bits) - 1;
  }
  else
  {
    lo = -(1LL << (bits - 1));
    hi = (1LL << (bits - 1)) - 1;
  }
}

/// The value of an ASCII token of type `t`; fails with `where` if the token is not of its kind.
double asciiValue(const std::string& token, const Type& t, const std::string& where)
{
  if (t.kind == 'f')
  {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0')
    {
      fail(where + ": " + quoted(token) + " is not a number");
    }
    return v;
  }
  std::size_t digits = (token[0] == '-' || token[0] == '+') ? 1 : 0;
  if (token.size() == digits || token.size() > 20 ||
    token.find_first_not_of("0123456789", digits) != std::string::npos)
  {
    fail(where + ": " + quoted(token) + " is not an integer (the property is " + t.name + ")");
  }
  errno = 0;
  const long long v = std::strtoll(token.c_str(), nullptr, 10);
  long long lo, hi;
  rangeOf(t, lo, hi);
  if (errno == ERANGE || v < lo || v > hi)
  {
    fail(where + ": " + token + " is out of the range of " + t.name);
  }
  return static_cast<double>(v);
}

class Walker
{
public:
  explicit Walker(std::string data)
    : Data(std::move(data))
  {
  }

  void run()
  {
    header();
    if (Ascii)
    {
      asciiBody();
    }
    else
    {
      binaryBody();
    }
  }

private:
  std::string Data;
  std::size_t Pos = 0;
  long long LineNo = 0;
  bool Ascii = false;
  bool BigEndian = false;
  std::vector<Element> Elements;
  long long Vertices = 0;

  /// The next line without its end of line; false at the end of the data.
  bool nextLine(std::string& line, bool& complete)
  {
    if (Pos >= Data.size())
    {
      return false;
    }
    const std::size_t end = Data.find('\n', Pos);
    complete = end != std::string::npos;
    const std::size_t stop = complete ? end : Data.size();
    line.assign(Data, Pos, stop - Pos);
    Pos = complete ? end + 1 : Data.size();
    ++LineNo;
    return true;
  }

  std::string at() const { return "header line " + std::to_string(LineNo); }

  void header()
  {
    std::string line;
    bool complete = false;
    bool ended = false;
    std::string format;
    std::set<std::string> names;
    std::set<std::string> propNames;
    while (nextLine(line, complete))
    {
      if (!complete)
      {
        break;
      }
      if (line.size() > kMaxLine)
      {
        fail(at() + " is longer than " + std::to_string(kMaxLine) + " characters");
      }
      for (char c : line)
      {
        if ((static_cast<unsigned char>(c) < 32 && c != '\t' && c != '\r') || c == 127)
        {
          fail(at() + " holds a control character");
        }
      }
      const std::vector<std::string> w = words(line);
      if (LineNo == 1)
      {
        if (w.size() != 1 || w[0] != "ply")
        {
          fail("the first line is not 'ply'");
        }
        continue;
      }
      if (w.empty())
      {
        fail(at() + " is empty");
      }
      const std::string& key = w[0];
      if (key == "comment" || key == "obj_info")
      {
        continue;
      }
      if (key == "format")
      {
        if (!format.empty())
        {
          fail(at() + ": a second format line");
        }
        if (w.size() != 3 || w[2] != "1.0" ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        {
          fail(at() +
            ": the format is not 'ascii', 'binary_little_endian' or "
            "'binary_big_endian' 1.0");
        }
        format = w[1];
        continue;
      }
      if (format.empty())
      {
        fail(at() + ": " + quoted(key) + " before the format line");
      }
      if (key == "element")
      {
        Element e;
        if (w.size() != 3 || !parseCount(w[2], e.count))
        {
          fail(at() + ": not 'element NAME COUNT' with a non-negative COUNT");
        }
        if (e.count > INT_MAX)
        {
          fail(at() + ": element " + quoted(w[1]) + " announces " + w[2] +
            " records, more than VTK's PLY reader counts (2^31-1)");
        }
        if (!names.insert(w[1]).second)
        {
          fail(at() + ": a second element " + quoted(w[1]));
        }
        e.name = w[1];
        Elements.push_back(e);
        propNames.clear();
      }
      else if (key == "property")
      {
        if (Elements.empty())
        {
          fail(at() + ": a property before any element");
        }
        Property p;
        if (w.size() >= 2 && w[1] == "list")
        {
          if (w.size() != 5)
          {
            fail(at() + ": not 'property list COUNTTYPE ITEMTYPE NAME'");
          }
          p.countType = findType(w[2]);
          p.type = findType(w[3]);
          if (!p.countType || p.countType->kind == 'f')
          {
            fail(at() + ": " + quoted(w[2]) + " is not an integer type for a list count");
          }
          if (!p.type)
          {
            fail(at() + ": unknown type " + quoted(w[3]));
          }
          p.name = w[4];
        }
        else
        {
          if (w.size() != 3)
          {
            fail(at() + ": not 'property TYPE NAME'");
          }
          p.type = findType(w[1]);
          if (!p.type)
          {
            fail(at() + ": unknown type " + quoted(w[1]));
          }
          p.name = w[2];
        }
        if (!propNames.insert(p.name).second)
        {
          fail(at() + ": a second property " + quoted(p.name) + " in element " +
            quoted(Elements.back().name));
        }
        Elements.back().props.push_back(p);
      }
      else if (key == "end_header")
      {
        if (w.size() != 1)
        {
          fail(at() + ": words after end_header");
        }
        ended = true;
        break;
      }
      else
      {
        fail(at() + ": unknown keyword " + quoted(key));
      }
    }
    if (!ended)
    {
      fail("the header has no end_header line");
    }
    if (format.empty())
    {
      fail("the header has no format line");
    }
    Ascii = format == "ascii";
    BigEndian = format == "binary_big_endian";
    checkLayout();
  }

  /// The elements and properties vtkPLYReader reads, with the kind it reads them as: it writes a
  /// list where it expects a scalar as a pointer into its record (and the reverse).
  void checkLayout()
  {
    static const std::set<std::string> scalars = { "x", "y", "z", "nx", "ny", "nz", "u", "v",
      "texture_u", "texture_v", "red", "green", "blue", "alpha", "intensity" };
    static const std::set<std::string> lists = { "vertex_indices", "texcoord" };
    const Element* vertex = nullptr;
    for (const Element& e : Elements)
    {
      if (e.count > 0 && e.props.empty())
      {
        fail("element " + quoted(e.name) + " has " + std::to_string(e.count) +
          " records but no property");
      }
      if (e.name != "vertex" && e.name != "face")
      {
        continue;
      }
      for (const Property& p : e.props)
      {
        if (p.countType && scalars.count(p.name))
        {
          fail("property " + quoted(p.name) + " of element " + quoted(e.name) +
            " is a list, VTK's PLY reader reads it as a number");
        }
        if (!p.countType && lists.count(p.name) && e.name == "face")
        {
          fail("property " + quoted(p.name) + " of element 'face' is a number, not a list");
        }
        if (p.countType && p.name == "vertex_indices" && p.type->kind == 'f')
        {
          fail("the vertex indices of element 'face' are of type " + std::string(p.type->name) +
            ", not an integer type");
        }
      }
      if (e.name == "vertex")
      {
        vertex = &e;
      }
      else if (!propertyOf(e, "vertex_indices"))
      {
        fail("element 'face' has no 'vertex_indices' list");
      }
    }
    if (!vertex)
    {
      fail("no 'vertex' element");
    }
    for (const char* c : { "x", "y", "z" })
    {
      if (!propertyOf(*vertex, c))
      {
        fail(std::string("element 'vertex' has no property '") + c + "'");
      }
    }
    std::size_t last = 0; // one past the last vertex or face element
    for (std::size_t i = 0; i < Elements.size(); ++i)
    {
      if (Elements[i].name == "vertex" || Elements[i].name == "face")
      {
        last = i + 1;
      }
    }
    for (std::size_t i = 0; i < last; ++i)
    {
      // vtkPLYReader reads only these two elements and does not skip the records of the others:
      // it would read them as the next vertices or faces.
      if (Elements[i].count > 0 && Elements[i].name != "vertex" && Elements[i].name != "face")
      {
        fail("element " + quoted(Elements[i].name) + " comes before element " +
          quoted(Elements[last - 1].name) + ": VTK's PLY reader does not skip its records");
      }
    }
    Vertices = vertex->count;
  }

  static const Property* propertyOf(const Element& e, const std::string& name)
  {
    for (const Property& p : e.props)
    {
      if (p.name == name)
      {
        return &p;
      }
    }
    return nullptr;
  }

  static std::string record(const Element& e, long long r, const Property& p)
  {
    return "element " + quoted(e.name) + " record " + std::to_string(r + 1) + " of " +
      std::to_string(e.count) + ", property " + quoted(p.name);
  }

  /// Checks a list's count against what vtkPLYReader holds.
  void checkList(const Element& e, long long r, const Property& p, long long count,
    long long vertsOfFace, const std::string& where) const
  {
    if (count < 0)
    {
      fail(where + ": negative list count " + std::to_string(count));
    }
    if (e.name != "face")
    {
      return;
    }
    if (p.name == "vertex_indices" && (count < 3 || count > 255))
    {
      fail(where + ": a face of " + std::to_string(count) +
        " vertices (VTK's PLY reader reads 3 to 255)");
    }
    if (p.name == "texcoord" && vertsOfFace >= 0 && count != 2 * vertsOfFace)
    {
      fail(where + ": " + std::to_string(count) + " texture coordinates for a face of " +
        std::to_string(vertsOfFace) + " vertices");
    }
    (void)r;
  }

  void checkIndex(long long index, const std::string& where) const
  {
    if (index < 0 || index >= Vertices)
    {
      fail(where + ": vertex index " + std::to_string(index) + " is not in [0, " +
        std::to_string(Vertices) + ")");
    }
  }

  void asciiBody()
  {
    std::string line;
    bool complete = false;
    for (const Element& e : Elements)
    {
      for (long long r = 0; r < e.count; ++r)
      {
        if (!nextLine(line, complete))
        {
          fail("the file ends in element " + quoted(e.name) + " after " + std::to_string(r) +
            " of its " + std::to_string(e.count) + " records");
        }
        const std::string where0 = "line " + std::to_string(LineNo);
        if (line.size() > kMaxLine)
        {
          fail(where0 + " is longer than " + std::to_string(kMaxLine) + " characters");
        }
        const std::vector<std::string> w = words(line);
        if (w.empty())
        {
          fail(where0 + " is empty (element " + quoted(e.name) + " record " +
            std::to_string(r + 1) + ")");
        }
        std::size_t k = 0;
        long long vertsOfFace = -1;
        for (const Property& p : e.props)
        {
          const std::string where = where0 + " (" + record(e, r, p) + ")";
          if (k >= w.size())
          {
            fail(where + ": the line ends before this property");
          }
          if (!p.countType)
          {
            asciiValue(w[k++], *p.type, where);
            continue;
          }
          const long long count = static_cast<long long>(asciiValue(w[k++], *p.countType, where));
          checkList(e, r, p, count, vertsOfFace, where);
          if (static_cast<long long>(w.size() - k) < count)
          {
            fail(where + ": a list of " + std::to_string(count) + " values, the line has " +
              std::to_string(w.size() - k));
          }
          const bool indices = e.name == "face" && p.name == "vertex_indices";
          for (long long i = 0; i < count; ++i)
          {
            const double v = asciiValue(w[k++], *p.type, where);
            if (indices)
            {
              checkIndex(static_cast<long long>(v), where);
            }
          }
          if (indices)
          {
            vertsOfFace = count;
          }
        }
        if (k != w.size())
        {
          fail(where0 + " (element " + quoted(e.name) + " record " + std::to_string(r + 1) +
            "): " + std::to_string(w.size()) + " values, the header declares " + std::to_string(k));
        }
      }
    }
    if (Data.find_first_not_of(" \t\r\n", Pos) != std::string::npos)
    {
      fail("data after the last record (line " + std::to_string(LineNo + 1) + ")");
    }
  }

  long long binaryInt(const Type& t, const std::string& where)
  {
    if (Data.size() - Pos < static_cast<std::size_t>(t.size))
    {
      fail(where + ": the file ends here");
    }
    unsigned char b[8];
    std::memcpy(b, Data.data() + Pos, t.size);
    Pos += t.size;
    std::uint64_t u = 0;
    for (int i = 0; i < t.size; ++i)
    {
      const int byte = BigEndian ? i : t.size - 1 - i;
      u = (u << 8) | b[byte];
    }
    if (t.kind == 'i' && (u >> (8 * t.size - 1)) & 1U)
    {
      return static_cast<long long>(u) - (1LL << (8 * t.size));
    }
    return static_cast<long long>(u);
  }

  void binaryBody()
  {
    for (const Element& e : Elements)
    {
      if (e.count == 0)
      {
        continue;
      }
      // Records of scalars only have one size: checked at once.
      bool fixed = true;
      long long size = 0;
      for (const Property& p : e.props)
      {
        fixed = fixed && !p.countType;
        size += p.type->size;
      }
      if (fixed)
      {
        const long long have = static_cast<long long>(Data.size() - Pos);
        if (have / size < e.count)
        {
          fail("the file ends in element " + quoted(e.name) + " after " +
            std::to_string(have / size) + " of its " + std::to_string(e.count) + " records (of " +
            std::to_string(size) + " bytes)");
        }
        Pos += static_cast<std::size_t>(e.count * size);
        continue;
      }
      for (long long r = 0; r < e.count; ++r)
      {
        long long vertsOfFace = -1;
        for (const Property& p : e.props)
        {
          if (!p.countType)
          {
            if (Data.size() - Pos < static_cast<std::size_t>(p.type->size))
            {
              fail(record(e, r, p) + ": the file ends here");
            }
            Pos += p.type->size;
            continue;
          }
          const std::string where = record(e, r, p);
          const long long count = binaryInt(*p.countType, where);
          checkList(e, r, p, count, vertsOfFace, where);
          const bool indices = e.name == "face" && p.name == "vertex_indices";
          if (static_cast<long long>(Data.size() - Pos) / p.type->size < count)
          {
            fail(
              where + ": a list of " + std::to_string(count) + " values past the end of the file");
          }
          if (indices)
          {
            for (long long i = 0; i < count; ++i)
            {
              checkIndex(binaryInt(*p.type, where), where);
            }
            vertsOfFace = count;
          }
          else
          {
            Pos += static_cast<std::size_t>(count * p.type->size);
          }
        }
      }
    }
    if (Pos != Data.size())
    {
      fail(std::to_string(Data.size() - Pos) + " bytes after the last record");
    }
  }
};

bool readAll(const std::string& path, std::string& data)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    return false;
  }
  std::ostringstream all;
  all << in.rdbuf();
  data = all.str();
  return !in.bad();
}

/// The value of attribute `name` in the tag text `tag`; false if absent.
bool attribute(const std::string& tag, const std::string& name, std::string& value)
{
  std::size_t at = 0;
  while ((at = tag.find(name, at)) != std::string::npos)
  {
    const bool wordStart = at > 0 &&
      (tag[at - 1] == ' ' || tag[at - 1] == '\t' || tag[at - 1] == '\n' || tag[at - 1] == '\r');
    std::size_t i = at + name.size();
    while (i < tag.size() && (tag[i] == ' ' || tag[i] == '\t'))
    {
      ++i;
    }
    if (wordStart && i < tag.size() && tag[i] == '=')
    {
      ++i;
      while (i < tag.size() && (tag[i] == ' ' || tag[i] == '\t'))
      {
        ++i;
      }
      if (i < tag.size() && (tag[i] == '"' || tag[i] == '\''))
      {
        const std::size_t close = tag.find(tag[i], i + 1);
        value = tag.substr(i + 1, close == std::string::npos ? std::string::npos : close - i - 1);
        return true;
      }
      value.clear();
      return true;
    }
    at += name.size();
  }
  return false;
}
} // namespace

std::string plyProblem(const std::string& path)
{
  std::string data;
  if (!readAll(path, data))
  {
    return "cannot open the file";
  }
  try
  {
    Walker(std::move(data)).run();
  }
  catch (const Problem& p)
  {
    return p.text;
  }
  return {};
}

std::string vtpProblem(const std::string& path)
{
  std::string data;
  if (!readAll(path, data))
  {
    return "cannot open the file";
  }
  // Raw appended data may hold any bytes: only the XML before it is looked at.
  const std::size_t appended = data.find("<AppendedData");
  if (appended != std::string::npos)
  {
    data.resize(appended);
  }
  const long long size = static_cast<long long>(data.size());
  std::string fileTag;
  const std::size_t vtkFile = data.find("<VTKFile");
  if (vtkFile != std::string::npos)
  {
    fileTag = data.substr(vtkFile, data.find('>', vtkFile) - vtkFile);
  }
  std::string compressor;
  const bool compressed = attribute(fileTag, "compressor", compressor) && !compressor.empty();
  // Each point or cell takes at least one byte of text or of raw data; compressed, a cell's
  // 4-byte offset takes at least 4/1032 bytes (a point's 12-byte coordinates less).
  const long long file =
    static_cast<long long>(std::ifstream(path, std::ios::binary | std::ios::ate).tellg());
  const long long limit = compressed ? 258 * std::max(file, size) : std::max(file, size);
  int piece = 0;
  for (std::size_t at = data.find("<Piece"); at != std::string::npos;
       at = data.find("<Piece", at + 6))
  {
    ++piece;
    const std::size_t close = data.find('>', at);
    const std::string tag =
      data.substr(at, close == std::string::npos ? std::string::npos : close - at);
    for (const char* name :
      { "NumberOfPoints", "NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys" })
    {
      std::string value;
      if (!attribute(tag, name, value))
      {
        continue;
      }
      long long count = 0;
      const std::string where =
        "piece " + std::to_string(piece) + ": " + name + "=" + quoted(value);
      if (!parseCount(value, count))
      {
        return where + " is not a non-negative integer";
      }
      if (count > INT_MAX || count > limit)
      {
        return where + " is more than a file of " + std::to_string(file) + " bytes" +
          (compressed ? " (compressed)" : "") + " can hold";
      }
    }
  }
  return {};
}
} // namespace umCli
