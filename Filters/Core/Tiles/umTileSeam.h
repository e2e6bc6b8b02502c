// Closing the seams between tiles: the cut polylines of two neighbouring tiles
// lie on the same plane (umTileCrop.h) but come from different Poisson solves,
// so their vertices differ. The zip welds the vertices that match across tiles
// and triangulates the thin gaps that remain, so the merged mesh has no
// boundary edge along the seam. VTK-free C++17.
#pragma once

#include "umTiling.h"

#include <cstdint>
#include <vector>

namespace um
{
namespace tiles
{
/// Options of zipSeams().
struct ZipOptions
{
  /// Vertices of different tiles on the same seam plane closer than this are
  /// welded (mutual nearest neighbours, never two of one tile). About half the
  /// finest Poisson cell.
  double weldTolerance = 0.05;
  /// Chain ends (where a trimmed border meets the seam, jagged by a cell or
  /// two) left unwelded are welded to chain ends of another tile within this
  /// many weldTolerances.
  double endFactor = 8;
  /// true: faces at a seam boundary edge left open (one tile kept surface
  /// there, its neighbour trimmed it) are removed, as the neighbour's trimming
  /// did, so no open edge stays on a seam.
  bool trimUnmatched = true;
};

/// What zipSeams() did.
struct ZipReport
{
  std::size_t seamVertices = 0;      ///< boundary vertices on an interior seam plane, before
  std::size_t welded = 0;            ///< vertices removed by welding
  std::size_t loops = 0;             ///< gaps closed
  std::size_t gapTriangles = 0;      ///< triangles added to close them
  std::size_t openChains = 0;        ///< seam boundary chains left open (no partner across)
  std::size_t unfilledLoops = 0;     ///< closed loops the ear clipping could not finish
  std::size_t openSeamEdges = 0;     ///< seam boundary edges after the zip, before trimUnmatched
  std::size_t duplicateFaces = 0;    ///< faces lying in a seam plane, removed before the weld and
                                     ///< after it (a weld onto a tile corner can put a face there),
                                     ///< and two tiles' faces that the weld made coincide
  std::size_t trimmedFaces = 0;      ///< faces removed by trimUnmatched
  std::size_t seamBoundaryEdges = 0; ///< boundary edges on a seam plane, after
};

/// True when p lies exactly on an interior plane of `tiling` (x =
/// planeX(1..nx-1) or y = planeY(1..ny-1)); `planes` gets bit 0 for an x plane,
/// bit 1 for a y plane.
int seamPlanes(const Tiling& tiling, const Vec3& p, double* x = nullptr, double* y = nullptr);

/// Boundary edges (used by one face) whose two endpoints lie on one interior
/// seam plane.
std::size_t countSeamBoundaryEdges(const TriangleMesh& mesh, const Tiling& tiling);

/// Welds and zips the seams of a mesh made of tile pieces cut by cropToRectangle().
///
/// Algorithm:
///   faces lying in a seam plane are removed (fins across the gap; the fill remakes them)
///   S <- vertices of boundary edges whose endpoints lie on one interior seam plane
///   weld: for each v in S and each other tile T, w = nearest vertex of T in S on a common
///         plane within weldTolerance; weld v and w when v is also w's nearest in tile(v),
///         unless the two groups already hold a vertex of a common tile; the group takes the
///         position of its member on the most planes (so it stays on them exactly)
///   chain ends still alone: welded likewise to chain ends within endFactor * weldTolerance
///   faces that now lie in a seam plane (a member moved to a corner representative) and faces
///         that now coincide are removed
///   loops <- the remaining seam boundary edges, reversed, chained (a gap between two welds
///            is one closed loop: a stretch of one tile's cut and the other's back; where
///            gaps meet at a weld, each loop leaves by the other tile's edge)
///   each loop: ear clipping in the plane of its Newell normal (best ear first; no diagonal
///            that is already a mesh edge; a loop with no valid ear still closes, so the
///            seam is closed topologically even where two cuts cross)
///   trimUnmatched: faces at the seam edges still open are removed, repeated while a
///            removal leaves a new open seam edge
///
/// @param[in,out] mesh        vertices and faces of the pieces (global coordinates)
/// @param[in,out] vertexTile  per vertex, the tile it comes from; welded vertices are removed
///                            from both arrays (and from `keep`)
/// @param[in,out] keep        optional per-vertex values carried along (e.g. locks)
/// @param[out]    newIndex    optional: per input vertex, its index after welding
/// @return counts; seam boundary edges left are chains with no partner across the seam
///         that trimUnmatched could not remove
ZipReport zipSeams(TriangleMesh& mesh, std::vector<int>& vertexTile, const Tiling& tiling,
  const ZipOptions& options, std::vector<std::vector<std::uint8_t>*> keep = {},
  std::vector<std::int32_t>* newIndex = nullptr);
} // namespace tiles
} // namespace um
