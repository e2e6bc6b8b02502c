// readDistrictTiles(): the tiled pipeline's per-tile PLY files with their double coordinates,
// through the tiled pipeline's own reader (um::tiles::readPly, umTileMeshIO.h).
#include "umDistrictTileset.h"
#include "umTileMeshIO.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace um
{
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
    tiles::PlyReadOptions read; // any binary little-endian layout, polygons fanned
    read.triangulate = true;
    read.requireFinite = true;
    l.mesh = tiles::readPly(file.first, read);
    leaves.push_back(std::move(l));
  }
  return leaves;
}
} // namespace um
