// Exact crop of a triangle mesh to an axis-aligned x-y rectangle (a tile's
// core): triangles are split at the cut planes and every cut vertex gets the
// plane's coordinate exactly, so two neighbouring tiles cut at the same plane
// put their seam vertices on it bit for bit.
#pragma once

#include "umTypes.h"

#include <cstdint>
#include <vector>

namespace um
{
namespace tiles
{
/// Bits of CropResult::onPlane.
enum CropPlane : std::uint8_t
{
  OnMinX = 1,
  OnMaxX = 2,
  OnMinY = 4,
  OnMaxY = 8
};

struct CropResult
{
  TriangleMesh mesh;                 ///< the part inside; only used vertices, triangulated
  std::vector<std::uint8_t> onPlane; ///< per vertex: CropPlane bits of the planes it lies on
  /// per vertex: the input vertex it is (>= 0), or -1 for a vertex made by a
  /// cut
  std::vector<std::int32_t> source;
};

/// Keeps the part of `mesh` with minX <= x <= maxX and minY <= y <= maxY.
///
/// Why: Poisson runs on a tile plus its margin; the result must end exactly on
/// the core's boundary so that the neighbour's result starts there.
///
/// Algorithm: four passes, one per plane; each clips every triangle
/// (Sutherland-Hodgman, a vertex on the plane counts as inside) and fans the
/// clipped polygon. A cut vertex is made once per mesh edge (so the cropped
/// mesh stays as connected as the input), at the interpolated position with the
/// plane's coordinate assigned exactly. Triangles that clip to fewer than three
/// corners, or to a sliver with two corners at one position, are dropped.
///
/// Triangles lying in the maxX or maxY plane are dropped (the neighbour across keeps them, as
/// lying in its minX / minY plane), so adjacent tiles never both keep one.
///
/// @param mesh  input triangles (indices into points)
/// @return the cropped mesh, which vertices lie on which plane, and where they come from
CropResult cropToRectangle(
  const TriangleMesh& mesh, double minX, double maxX, double minY, double maxY);
} // namespace tiles
} // namespace um
