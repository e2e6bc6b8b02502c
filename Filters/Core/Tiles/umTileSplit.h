// Streaming split of a point file into per-tile scratch files: the one pass
// over a scene that may be larger than memory. Reads PLY (binary little-endian
// or ascii vertex element), XYZ text (x y z [nx ny nz] per line) and LAS
// (through um::las::streamLas) in chunks; memory is one chunk plus a small
// write buffer per tile, never the scene. VTK-free C++17.
#pragma once

#include "umTiling.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace um
{
namespace tiles
{
/// One point of a scratch file (binary, host byte order, 40 bytes).
struct TilePoint
{
  double x, y, z;
  float nx, ny, nz;
  float pad = 0;
};

/// Receives the points of one chunk (reused for the next: copy what must
/// outlive the call).
using PointChunkSink = std::function<void(const std::vector<TilePoint>& chunk)>;

/// What streamPoints() found in a file's header.
struct PointFileInfo
{
  bool hasNormals = false;
  bool hasBounds = false; ///< LAS: the header's bounds (no bounds pass needed)
  Bounds2 bounds;
  std::int64_t declaredPoints = -1; ///< PLY/LAS header count, -1 for text
};

/// Streams the points of `path` (.ply, .xyz/.txt/.pts, .las) in chunks of about
/// `chunkPoints`. Non-finite points are skipped (counted in `skipped`).
/// @return what the header said
/// @throws um::Error for a missing, unsupported, malformed or truncated file
PointFileInfo streamPoints(const std::string& path, const PointChunkSink& sink,
  std::size_t chunkPoints = 1 << 16, std::int64_t* skipped = nullptr);

/// Result of splitIntoTiles().
struct SplitResult
{
  Tiling tiling;
  Bounds2 bounds;
  bool hasNormals = false;
  std::int64_t points = 0;                ///< finite input points
  std::int64_t skipped = 0;               ///< non-finite points dropped
  std::vector<std::int64_t> pointsInTile; ///< per tile, core + margin
  std::vector<std::int64_t> pointsInCore; ///< per tile, core only (sums to points)
  std::vector<std::string> files;         ///< per tile scratch file ("" when the tile is empty)
  int passes = 0;                         ///< reads of the input (1 with LAS bounds, else 2)
};

/// Splits `input` into scratch files `scratchDir`/tile_<i>_<j>.bin, one per
/// non-empty tile, each point going to every tile whose core + margin holds it
/// (Tiling::tilesWithMargin). Pass 1 finds the bounds (skipped when the LAS
/// header has them); pass 2 writes.
///
/// @param input       point file (see streamPoints)
/// @param scratchDir  existing writable folder
/// @param options     tile size or points per tile, margin
/// @param progress    fraction in [0,1]; false aborts (um::Aborted)
/// @throws um::Error on bad input or a write failure (scratch files may remain;
/// callers own
///         scratchDir)
SplitResult splitIntoTiles(const std::string& input, const std::string& scratchDir,
  const TilingOptions& options, const ProgressCallback& progress = ProgressCallback());

/// Reads one scratch file written by splitIntoTiles().
std::vector<TilePoint> readTileFile(const std::string& path);
} // namespace tiles
} // namespace um
