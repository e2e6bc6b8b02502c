// A tiling of a scene's x-y extent into square tiles with an overlap margin:
// the unit of work of the out-of-core pipeline (docs:
// Documentation/TiledPipeline.md). VTK-free C++17.
#pragma once

#include "umTypes.h"

#include <cstdint>
#include <vector>

namespace um
{
namespace tiles
{
/// Axis-aligned x-y bounds (z is carried along but not tiled).
struct Bounds2
{
  double minX = 1e300, minY = 1e300, maxX = -1e300, maxY = -1e300;
  double minZ = 1e300, maxZ = -1e300;
  bool empty() const { return minX > maxX; }
  void add(double x, double y, double z);
};

/// nx * ny tiles of `size` starting at (originX, originY); tile (i, j) has the
/// core [originX + i*size, originX + (i+1)*size) x [originY + j*size, ...) and
/// is reconstructed from its core grown by `margin` on every side. Core cells
/// are half-open, so every point is in the core of exactly one tile; the last
/// row/column are closed so the scene's max lies in them.
///
/// Origins are whole metres and sizes multiples of 1/64 m, so the cut planes
/// originX + i*size are exact in double and in float32 once a tile's own origin
/// is subtracted (two neighbours then compute the same plane bit for bit).
struct Tiling
{
  double originX = 0, originY = 0;
  double size = 1;
  double margin = 0;
  int nx = 1, ny = 1;

  int count() const { return nx * ny; }
  int index(int i, int j) const { return j * nx + i; }
  double planeX(int i) const { return originX + i * size; }
  double planeY(int j) const { return originY + j * size; }
  /// The tile whose core holds (x, y) (clamped to the tiling).
  int coreTile(double x, double y) const;
  /// Appends to `out` (cleared first) every tile whose core + margin holds (x,
  /// y), closed intervals, so a point exactly on a margin edge goes to the
  /// tile.
  void tilesWithMargin(double x, double y, std::vector<int>& out) const;
};

/// The margin when none is given: 10% of the tile, at most 4 (input units,
/// metres for LiDAR). The overlap Poisson needs to agree on both sides of a seam
/// is set by the scene (metres of surface around the cut), not by the tile, and
/// the margins are solved twice: 4 m keeps the seams of airborne scans closed
/// (Testing/Benchmarks/results/2026-12-20_tiles.md, session 11) at 1.12x the
/// area for 136 m tiles, where 10% costs 1.44x.
double defaultMargin(double tileSize);

/// Options of makeTiling(): give `tileSize` (> 0), or `pointsPerTile` (> 0) and
/// the point count.
struct TilingOptions
{
  double tileSize = 0;            ///< metres; 0: from pointsPerTile
  std::int64_t pointsPerTile = 0; ///< target points per tile core (uniform density assumed)
  double margin = -1;             ///< metres; < 0: defaultMargin(tile size)
};

/// The tiling covering `bounds`.
/// @param bounds      scene bounds (non-empty)
/// @param pointCount  points in the scene (for pointsPerTile)
/// @throws um::Error on empty bounds, no size and no budget, or more than 200000
/// tiles
Tiling makeTiling(const Bounds2& bounds, std::int64_t pointCount, const TilingOptions& options);
} // namespace tiles
} // namespace um
