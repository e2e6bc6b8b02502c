#include "umTiling.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace um
{
namespace tiles
{
double defaultMargin(double tileSize)
{
  return std::min(0.1 * tileSize, 4.0);
}

void Bounds2::add(double x, double y, double z)
{
  minX = std::min(minX, x);
  maxX = std::max(maxX, x);
  minY = std::min(minY, y);
  maxY = std::max(maxY, y);
  minZ = std::min(minZ, z);
  maxZ = std::max(maxZ, z);
}

int Tiling::coreTile(double x, double y) const
{
  const int i = std::clamp(static_cast<int>(std::floor((x - originX) / size)), 0, nx - 1);
  const int j = std::clamp(static_cast<int>(std::floor((y - originY) / size)), 0, ny - 1);
  return index(i, j);
}

void Tiling::tilesWithMargin(double x, double y, std::vector<int>& out) const
{
  out.clear();
  // Candidates: the core tile and its neighbours (margin < size); each checked
  // exactly.
  const int ci = std::clamp(static_cast<int>(std::floor((x - originX) / size)), 0, nx - 1);
  const int cj = std::clamp(static_cast<int>(std::floor((y - originY) / size)), 0, ny - 1);
  const int reach = static_cast<int>(std::ceil(margin / size)) + 1;
  for (int j = std::max(0, cj - reach); j <= std::min(ny - 1, cj + reach); ++j)
  {
    if (y < planeY(j) - margin || y > planeY(j + 1) + margin)
    {
      continue;
    }
    for (int i = std::max(0, ci - reach); i <= std::min(nx - 1, ci + reach); ++i)
    {
      if (x >= planeX(i) - margin && x <= planeX(i + 1) + margin)
      {
        out.push_back(index(i, j));
      }
    }
  }
}

Tiling makeTiling(const Bounds2& b, std::int64_t pointCount, const TilingOptions& o)
{
  if (b.empty() || !std::isfinite(b.minX) || !std::isfinite(b.maxY))
  {
    throw Error("tiling: the scene has no points (empty bounds)");
  }
  Tiling t;
  t.originX = std::floor(b.minX);
  t.originY = std::floor(b.minY);
  const double w = std::max(b.maxX - t.originX, 1e-9);
  const double h = std::max(b.maxY - t.originY, 1e-9);
  double size = o.tileSize;
  if (size <= 0)
  {
    if (o.pointsPerTile <= 0 || pointCount <= 0)
    {
      throw Error("tiling: give a tile size or a number of points per tile");
    }
    const double tilesWanted = std::max(1.0, static_cast<double>(pointCount) / o.pointsPerTile);
    size = std::sqrt(w * h / tilesWanted);
  }
  size = std::max(1.0 / 64, std::round(size * 64) / 64);
  t.size = size;
  t.margin = o.margin < 0 ? defaultMargin(size) : o.margin;
  if (t.margin >= size)
  {
    throw Error("tiling: the margin (" + std::to_string(t.margin) +
      " m) must be smaller than the tile size (" + std::to_string(size) + " m)");
  }
  const double nx = std::max(1.0, std::ceil(w / size));
  const double ny = std::max(1.0, std::ceil(h / size));
  if (nx * ny > 2e5)
  {
    throw Error("tiling: " + std::to_string(nx * ny) + " tiles of " + std::to_string(size) +
      " m: too many (is the tile size in the scene's units?)");
  }
  t.nx = static_cast<int>(nx);
  t.ny = static_cast<int>(ny);
  return t;
}
} // namespace tiles
} // namespace um
