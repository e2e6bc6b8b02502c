// urbanmesh export: levels of detail of a mesh as .glb files and a 3D Tiles 1.1 tileset.json;
// the same writer serves `urbanmesh pipeline --tiles`.
#pragma once

#include "umCliProgress.h"
#include "umDecimate.h"

#include "vtkSmartPointer.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

class vtkPolyData;

namespace umCli
{
class Options;

/// The levels of detail of `input`, one per fraction of faces kept, in the order of `keep`,
/// snapshots of one um::decimateChain run. A fraction of 1 is the input itself.
/// @param input    triangle mesh
/// @param keep     fractions of the faces to keep, each in (0, 1]
/// @param options  decimation options; targetReduction is set per level
/// @throws um::Error from the decimator
std::vector<um::TriangleMesh> makeLevels(const um::TriangleMesh& input,
  const std::vector<double>& keep, const um::DecimateOptions& options);

/// The options `urbanmesh decimate` uses by default (vtkFeaturePreservingDecimate's defaults)
/// for a mesh without feature marks: no feature penalty.
um::DecimateOptions defaultExportDecimateOptions(int threads);

/// A mesh to export, with what the glbs can carry from it.
struct WebInput
{
  um::TriangleMesh mesh;
  std::vector<std::array<std::uint8_t, 3>> colors; ///< empty or one per point (an "RGB" array)
  bool hasNormals = false;                         ///< the data had point normals
  int pointType = 0;                               ///< VTK type of the points (for --ply)
};

/// Triangulates `data` and takes its "RGB" colours (unsigned char, or 16-bit as LAS: /257) and
/// whether it has normals.
WebInput webInputFrom(vtkPolyData* data);
/// The points and "RGB" colours of any data (a point cloud too); no colours: empty.
WebInput webColorSource(vtkPolyData* data);

/// What the export writes. normals: "auto" (computed for each level when the input had
/// normals), "on" (always computed), "off".
struct WebSettings
{
  std::vector<double> keep;
  bool draco = false;
  double tolerance = 0.001;
  int dracoSpeed = 3;
  um::Vec3 shift = um::Vec3::Zero();
  int epsg = 0;
  bool ply = false, verify = false;
  std::string normals = "auto";
  int normalBits = 10;
  bool colors = true;
  bool freeSeams = false; ///< district only: do not lock the seams between parents
  int threads = 0;
};

/// Declares export's options on `o`, each name after `prefix` ("" for export, "tiles-" for the
/// pipeline), --lod with default `lodDefault`.
void addWebOptions(Options& o, const std::string& prefix, const std::string& lodDefault);
/// Reads and checks them (UsageError/RunError with one readable line).
WebSettings readWebSettings(const Options& o, const std::string& prefix);
/// Creates `dir` or accepts an existing folder; RunError otherwise.
std::string prepareWebFolder(std::string dir);

/// Makes the levels, measures their errors (symmetric vertex Hausdorff against `reference`, or
/// against the input when null), writes dir/lodK.glb and dir/tileset.json and prints a table.
/// Colours: the input's, else `colorSource`'s (e.g. the scan a mesh was reconstructed from),
/// nearest point.
/// Adds its stages (decimate, errors, write) to `records`.
/// @throws RunError on any failure (no tileset.json is left half-written)
void exportWeb(const WebInput& input, const WebSettings& s, const std::string& dir,
  std::vector<StageRecord>& records, const um::TriangleMesh* reference = nullptr,
  const WebInput* colorSource = nullptr);

/// UsageError when an option of export (after `prefix`) that has no meaning for a district
/// (--lod, --ply, --verify) is given.
void checkDistrictOptions(const Options& o, const std::string& prefix);

/// The tile meshes tile_<i>_<j>.ply of `tileDir` (a tiled pipeline's per-tile meshes) as a
/// district tileset in `dir` (um::buildDistrictTileset: the tiles are the leaves, parents welded
/// and decimated to a quarter); prints a table of the nodes. Normals only with --normals on.
/// @throws RunError on any failure (no tileset.json is left then)
void exportDistrict(const std::string& tileDir, const WebSettings& s, const std::string& dir,
  std::vector<StageRecord>& records, bool quiet);
} // namespace umCli
