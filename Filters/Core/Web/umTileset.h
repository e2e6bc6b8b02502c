// 3D Tiles 1.1 tileset.json: a tree of tiles with box bounding volumes, geometric errors,
// REPLACE refinement and .glb content; a root transform from a projected CRS (EPSG code) to
// Earth-centred coordinates (ECEF, EPSG:4978) through PROJ. VTK-free.
#pragma once

#include "umTypes.h"

#include <array>
#include <string>
#include <vector>

namespace um
{
/// An oriented box in the tile's (z-up) frame: centre and three half-axis vectors (columns).
struct TileBox
{
  Vec3 center = Vec3::Zero();
  Eigen::Matrix3d halfAxes = Eigen::Matrix3d::Zero();
};

/// The axis-aligned box of `points - origin` (z-up); a flat extent gets a 1 mm half axis so the
/// box is never degenerate.
TileBox boxAround(const std::vector<Vec3>& points, const Vec3& origin = Vec3::Zero());

/// One tile. A coarser level is the parent of the finer one: REPLACE refinement swaps it out.
struct Tile
{
  TileBox box;
  /// Error (metres) of showing this tile instead of its children; the tileset's geometric errors
  /// must not grow towards the leaves.
  double geometricError = 0;
  std::string contentUri; ///< relative to tileset.json, e.g. "lod0.glb"; empty: no content
  std::vector<Tile> children;
};

/// A column-major 4x4 matrix, as 3D Tiles stores it.
using Transform4 = std::array<double, 16>;

Transform4 identityTransform();
/// A translation by t.
Transform4 translationTransform(const Vec3& t);

/// Options of writeTileset().
struct TilesetOptions
{
  /// The root tile's transform (from the tiles' frame to the tileset's): translation of the
  /// scene's origin, or localFrameToEcef() to put it on the globe. Identity: not written.
  Transform4 rootTransform = identityTransform();
  /// The tileset's own geometricError (error of drawing nothing); <= 0: the root box diagonal.
  double geometricError = 0;
  std::string generator = "UrbanMesh";
};

/// Writes a 3D Tiles 1.1 tileset.json (asset.version "1.1", refine REPLACE on the root, inherited
/// below) through a temporary renamed at the end.
///
/// @param root     the tile tree; contents are glb files whose y-up axes 3D Tiles turns to z-up
/// @param options  see TilesetOptions
/// @param path     the file to write
/// @throws um::Error when a child's geometric error exceeds its parent's, an error is negative
///         or not finite, a box is not finite, or the file cannot be written.
void writeTileset(const Tile& root, const TilesetOptions& options, const std::string& path);

/// The tileset.json text (what writeTileset() writes), for tests.
std::string tilesetJson(const Tile& root, const TilesetOptions& options);

/// True when this build has PROJ (localFrameToEcef() works).
bool tilesetHasProj();

/// The transform from local coordinates of a projected CRS around `origin` (x east-ish along the
/// grid, y north-ish, z up, metres, origin subtracted) to ECEF (EPSG:4978): its columns are the
/// ECEF images of the grid's unit steps at the origin (so the grid convergence and scale are
/// kept), its translation the ECEF of the origin.
///
/// Why not a plain east-north-up frame: the mesh is in grid coordinates; using the grid's own
/// axes keeps each vertex within the CRS's local distortion of where PROJ would put it.
/// @param epsg    a projected CRS, e.g. 28992 (Amersfoort / RD New), 32631 (UTM 31N)
/// @param origin  the local origin in that CRS (e.g. the bbox centre the glb offsets used)
/// @throws um::Error without PROJ, for an unknown code or when PROJ cannot transform the point.
/// \bug z is taken as an ellipsoidal height: a CRS with orthometric heights (NAP) puts the scene
///      off by the geoid undulation (about 40 m in the Netherlands), no vertical datum is used.
/// \bug Linear frame: for a scene of a few km the error of the frame against PROJ point by point
///      grows with the square of the distance from the origin (cm at 1 km for RD).
Transform4 localFrameToEcef(int epsg, const Vec3& origin);

/// Throws um::Error unless PROJ can transform `epsg` to ECEF (check it before long work).
void checkEpsg(int epsg);

/// PROJ's transform of one point from `epsg` to ECEF (used by localFrameToEcef and the tests).
Vec3 projectedToEcef(int epsg, const Vec3& p);
} // namespace um
