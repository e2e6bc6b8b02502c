// readDistrictTiles(): the tiled pipeline's per-tile PLY files with their double coordinates
// (vtkPLYReader turns them into float, which loses centimetres at UTM/RD magnitudes).
#include "umDistrictTileset.h"
#include "umPlyScalar.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace um
{
namespace
{
struct Property
{
  std::string name, type, countType; // countType: list properties only
};
struct Element
{
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

TriangleMesh readMeshPly(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw Error("cannot open '" + path + "'");
  const auto bad = [&](const std::string& why) { return Error("'" + path + "': " + why); };
  std::string line;
  std::getline(f, line);
  if (line.rfind("ply", 0) != 0)
    throw bad("not a PLY file");
  std::vector<Element> elements;
  bool binaryLE = false;
  while (std::getline(f, line))
  {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    std::istringstream s(line);
    std::string word;
    s >> word;
    if (word == "format")
    {
      std::string fmt;
      s >> fmt;
      binaryLE = fmt == "binary_little_endian";
    }
    else if (word == "element")
    {
      Element e;
      s >> e.name >> e.count;
      elements.push_back(e);
    }
    else if (word == "property")
    {
      if (elements.empty())
        throw bad("property before any element");
      Property p;
      s >> p.type;
      if (p.type == "list")
        s >> p.countType >> p.type;
      s >> p.name;
      if (plyTypeSize(p.type) == 0 || (!p.countType.empty() && plyTypeSize(p.countType) == 0))
        throw bad("unknown property type");
      elements.back().properties.push_back(p);
    }
    else if (word == "end_header")
      break;
  }
  if (!binaryLE)
    throw bad("only binary little-endian PLY tiles are read (as the tiled pipeline writes)");
  TriangleMesh m;
  std::vector<char> buf(64);
  const auto value = [&](const std::string& type)
  { return plyValue(reinterpret_cast<const unsigned char*>(buf.data()), type); };
  for (const Element& e : elements)
  {
    const bool vertex = e.name == "vertex", face = e.name == "face";
    int xyz[3] = { -1, -1, -1 };
    for (std::size_t k = 0; k < e.properties.size(); ++k)
      for (int a = 0; a < 3; ++a)
        if (e.properties[k].name == std::string(1, static_cast<char>('x' + a)))
          xyz[a] = static_cast<int>(k);
    if (vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      throw bad("the vertices have no x, y, z");
    if (vertex)
      m.points.resize(e.count);
    for (std::size_t r = 0; r < e.count; ++r)
    {
      for (std::size_t k = 0; k < e.properties.size(); ++k)
      {
        const Property& p = e.properties[k];
        const int size = plyTypeSize(p.type);
        if (p.countType.empty())
        {
          if (!f.read(buf.data(), size))
            throw bad("truncated");
          if (vertex)
            for (int a = 0; a < 3; ++a)
              if (xyz[a] == static_cast<int>(k))
                m.points[r][a] = value(p.type);
          continue;
        }
        if (!f.read(buf.data(), plyTypeSize(p.countType)))
          throw bad("truncated");
        const double n = value(p.countType);
        if (n < 0 || n > 1e6)
          throw bad("bad list length");
        std::vector<std::int64_t> ids(static_cast<std::size_t>(n));
        for (std::int64_t& id : ids)
        {
          if (!f.read(buf.data(), size))
            throw bad("truncated");
          id = static_cast<std::int64_t>(value(p.type));
        }
        if (face && (p.name == "vertex_indices" || p.name == "vertex_index"))
          for (std::size_t t = 2; t < ids.size(); ++t)
            m.triangles.push_back({ static_cast<std::int32_t>(ids[0]),
              static_cast<std::int32_t>(ids[t - 1]), static_cast<std::int32_t>(ids[t]) });
      }
    }
  }
  for (const Tri& t : m.triangles)
    for (std::int32_t v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= m.points.size())
        throw bad("a face index is out of range");
  for (const Vec3& p : m.points)
    if (!p.allFinite())
      throw bad("a vertex is not finite");
  return m;
}
} // namespace

std::vector<DistrictLeaf> readDistrictTiles(const std::string& dir)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error("'" + dir + "' is not a folder");
  const std::regex name("tile_([0-9]+)_([0-9]+)\\.ply");
  std::vector<std::pair<std::string, std::pair<int, int>>> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
  {
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (std::regex_match(file, m, name))
      files.push_back({ e.path().string(), { std::stoi(m[1]), std::stoi(m[2]) } });
  }
  if (files.empty())
    throw Error("'" + dir + "' holds no tile_<i>_<j>.ply (the tiled pipeline's per-tile meshes)");
  std::sort(
    files.begin(), files.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  std::vector<DistrictLeaf> leaves;
  for (const auto& file : files)
  {
    DistrictLeaf l;
    l.i = file.second.first;
    l.j = file.second.second;
    l.mesh = readMeshPly(file.first);
    leaves.push_back(std::move(l));
  }
  return leaves;
}
} // namespace um
