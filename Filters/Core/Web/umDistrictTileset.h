// A district as a 3D Tiles 1.1 quadtree: the tiles of a grid (e.g. the tiled pipeline's per-tile
// meshes) are the leaves; each parent is its up to 4 children welded along their shared seams and
// decimated to a quarter of their faces; geometric errors are measured Hausdorff distances to the
// leaves a node covers. VTK-free.
#pragma once

#include "umDecimate.h"
#include "umGlb.h"
#include "umTileset.h"
#include "umTypes.h"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace um
{
/// One tile of the grid: its cell (i, j) (x grows with i, y with j) and its mesh, in the scene's
/// coordinates (double, any projected CRS, z up). Neighbouring tiles must share their seam
/// vertices (same positions within DistrictOptions::weldTolerance), as the tiled pipeline's
/// per-tile meshes do.
struct DistrictLeaf
{
  int i = 0, j = 0;
  TriangleMesh mesh;
};

/// Options of buildDistrictTileset().
struct DistrictOptions
{
  /// A parent keeps this fraction of its children's faces (0.25: a quadtree's level halves the
  /// resolution in both directions, so a tile's face count stays about the same at every level).
  double parentKeep = 0.25;
  /// The decimator's options (its defaults are vtkFeaturePreservingDecimate's); targetReduction
  /// and lockedMask are set per parent: the vertices a parent shares with a neighbouring parent
  /// are locked, so the seams between tiles of one level stay closed (REPLACE never opens a
  /// crack between neighbours drawn at the same level).
  DecimateOptions decimate;
  /// Lock the seam vertices (above). false: parents are decimated freely; measured on a 2M-point
  /// district, the errors of levels 1-2 drop (level 2 max 25.6 m -> 12.4 m) but neighbouring
  /// tiles then meet with cracks along their common border.
  bool lockSeams = true;
  /// When a parent's decimation stops above its face target (targetNotReached), it is also
  /// decimated, from the same children, (a) with the rules as given to stallBackoff times the
  /// face count it stalled at (> 1; <= 1: not tried) and (b) if relaxStalled, with the
  /// decimator's preventNonManifold and preserveTopology off. Of the stalled result and these,
  /// the parent keeps the one with the fewest faces whose measured error is at most
  /// stallErrorGrowth times its children's largest geometric error, or, when none is, the most
  /// accurate. Why: coarse levels are mostly narrow trimmed ribbons (all their vertices on a
  /// boundary) and closed tetrahedra, on which the link and topology rules refuse every collapse
  /// left, and the last collapses before such a stall leave the parent far from parts of its
  /// leaves (2M-point district, since boundary placements stay in their region's box:
  /// level-2 errors 11.1 m stalled, 3.2 m stopped 25% earlier; without the retries the root
  /// keeps 74% of its children's faces at 14.1 m, with them 25% at 7.2 m). A relaxed parent
  /// may be non-manifold and may have lost small pieces (its measured error sees both).
  bool relaxStalled = true;
  double stallBackoff = 1.25;
  double stallErrorGrowth = 2;
  /// > 0: before a parent is decimated, the connected pieces of its welded children whose
  /// bounding-box diagonal is below dropPieces times the parent's expected mean edge length
  /// (an equilateral triangulation of the children's area with the parent's face target) are
  /// left out (a coarse level omits what it cannot draw: trees, fragments). A node made only of
  /// small pieces keeps them. 0 (default): nothing is dropped. Why off: on a 2M-point district
  /// (2: pieces below 2.4-4 m at level 1) the root still keeps 99% of its children's faces
  /// (the stall is not the small pieces') and a dropped piece far from any other surface
  /// raises the error it leaves (level 1 max 2.06 m -> 88.7 m).
  double dropPieces = 0;
  /// Vertices of different children closer than this are welded into one (input units).
  double weldTolerance = 1e-6;
  /// glb settings (Draco, tolerance, speed); originMode is forced to Dropped and the origin is
  /// `origin` for every tile.
  GlbOptions glb;
  /// Area-weighted vertex normals in every glb.
  bool normals = false;
  /// The scene's local origin (subtracted before the float32 positions); NaN in x: the centre of
  /// the leaves' bounding box.
  Vec3 origin = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  /// > 0: the root transform puts the district on the globe (localFrameToEcef); else a
  /// translation by the origin.
  int epsg = 0;
  /// Threads of the decimator and the distances (0: default).
  int threads = 0;
  std::function<void(const std::string&)> log;
};

/// One node of the quadtree as written.
struct DistrictNode
{
  int level = 0;    ///< 0: a leaf; a node of level k covers up to 2^k x 2^k leaves
  int i = 0, j = 0; ///< its cell at that level (leaf cell >> level)
  std::size_t faces = 0, leavesCovered = 0;
  double measuredError = 0;  ///< Hausdorff distance to the covered leaves (0 for a leaf)
  double geometricError = 0; ///< written: max(measured, children's geometric errors)
  std::string uri;           ///< content file, relative to the folder
  std::size_t bytes = 0;     ///< of the glb
};

/// What buildDistrictTileset() wrote.
struct DistrictResult
{
  Tile root;                       ///< the tree written to tileset.json
  std::vector<DistrictNode> nodes; ///< leaves first, then level by level up to the root
  Vec3 origin = Vec3::Zero();
  int levels = 0;
  std::size_t bytes = 0; ///< of all glbs
};

/// Builds the quadtree, writes dir/t<level>_<i>_<j>.glb for every node and dir/tileset.json.
///
/// Parent of level k+1 at (I, J): the nodes of level k at (2I..2I+1, 2J..2J+1) that exist,
/// concatenated, vertices within weldTolerance welded, decimated to parentKeep of their faces with
/// the vertices shared with another parent's children locked. Its measured error: the symmetric
/// vertex-sampled Hausdorff distance (umHausdorff.h) between its mesh and the union of the leaves
/// it covers; written monotone (at least each child's). Boxes: axis-aligned around the node's
/// points and its children's boxes (a child is always inside its parent). Leaves have error 0.
///
/// @param leaves   the grid's tiles, each (i, j) at most once, i, j >= 0, each with triangles
/// @param options  see DistrictOptions
/// @param dir      an existing folder
/// @return the tree and per-node figures
/// @throws um::Error on no leaves, a repeated or negative cell, a leaf without faces, a
///         decimator/glb/PROJ failure or a file that cannot be written (tileset.json is written
///         last and atomically: a failed run leaves no tileset.json)
/// \bug All leaves are held in memory (the errors are measured against them); a district of
///      millions of faces needs about 100 bytes a leaf face.
/// \bug No colours; the nodes' normals are recomputed per node (a leaf's normal at a seam only
///      sees its own faces, so lighting can show a faint line along a seam).
/// \bug Locked seam vertices keep a parent's border at its children's density until the level
///      where both sides merge: a level's tiles have more faces along the borders than inside,
///      and where they outnumber a parent's target the parent keeps more than parentKeep of its
///      children's faces (2M-point district: 0.37 at level 2, 0.48 at level 3).
DistrictResult buildDistrictTileset(
  const std::vector<DistrictLeaf>& leaves, const DistrictOptions& options, const std::string& dir);

/// The tile meshes tile_<i>_<j>.ply of `dir` (the tiled pipeline's per-tile meshes: binary
/// little-endian PLY, float or double x, y, z, any other vertex properties, faces as lists of
/// uchar/int counts and int/uint indices; polygons fanned into triangles).
/// @throws um::Error when the folder holds no tile_<i>_<j>.ply or a file is not such a PLY.
std::vector<DistrictLeaf> readDistrictTiles(const std::string& dir);
} // namespace um
