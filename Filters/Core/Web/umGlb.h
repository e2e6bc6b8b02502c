// glTF 2.0 binary (.glb) writer for triangle meshes: float32 positions relative to an origin
// (so UTM/RD coordinates keep millimetres), optional normals and RGB colours, optional Draco
// (KHR_draco_mesh_compression) or KHR_mesh_quantization. VTK-free.
#pragma once

#include "umTypes.h"

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace um
{
/// A mesh to write: positions in double (any projected CRS, z up), per-vertex extras optional.
struct GlbMesh
{
  TriangleMesh mesh;
  std::vector<std::array<float, 3>> normals;       ///< empty or one per point
  std::vector<std::array<std::uint8_t, 3>> colors; ///< empty or one per point (sRGB bytes)
};

/// Where the real-world offset goes.
enum class GlbOrigin
{
  NodeTranslation, ///< the node's translation holds it: the .glb shows at its real coordinates
  Dropped          ///< positions relative to the origin only; the caller keeps the origin (e.g.
                   ///< in a 3D Tiles transform). Used by the tileset export.
};

/// Options of writeGlb(); the defaults write a plain float32 glb with the bbox centre in the node.
struct GlbOptions
{
  GlbOrigin originMode = GlbOrigin::NodeTranslation;
  /// The offset subtracted from every position before the float32 conversion; NaN in x: the
  /// centre of the bounding box (the tileset export passes the input's centre for every level).
  Vec3 origin = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  /// Draco mesh compression (KHR_draco_mesh_compression, required extension). Throws um::Error
  /// when the library was built without Draco (libdraco-dev missing at configure time).
  bool draco = false;
  /// Largest position error (distance, in the units of the input: metres for UTM/RD) Draco may
  /// make, float32 rounding included: sets its quantisation step (sqrt(3) * step/2 <= tolerance
  /// less the float32 slack), exactly, not rounded to a whole number of bits. 1 mm: the web goal.
  double positionTolerance = 0.001;
  int dracoNormalBits = 10;
  /// Draco encoder speed 0 (best compression) ... 10 (fastest); its decoding-speed hint is set
  /// to the same value.
  int dracoSpeed = 3;
  /// KHR_mesh_quantization: positions as uint16 with the dequantisation in the node (scale and
  /// translation), normals as normalised int8. Ignored with draco; positionTolerance does not
  /// apply: the step is (largest bbox extent)/65535 (1.5 mm for a 100 m building, reported in
  /// GlbResult::positionStep).
  bool quantize = false;
  /// Written into asset.generator.
  std::string generator = "UrbanMesh";
};

/// What writeGlb()/encodeGlb() did.
struct GlbResult
{
  Vec3 origin = Vec3::Zero(); ///< the offset used (z-up input coordinates)
  std::size_t bytes = 0;      ///< size of the .glb
  std::size_t points = 0;     ///< vertices in the file (Draco may split a few)
  std::size_t triangles = 0;
  double positionStep = 0;   ///< quantisation step of the positions (0: float32)
  int dracoPositionBits = 0; ///< 0 without Draco
};

/// Encodes `mesh` as a .glb in memory.
///
/// Axes: glTF is y-up, the input z-up: a point p is stored as (px-ox, pz-oz, -(py-oy)) and the
/// node translation (NodeTranslation) is (ox, oz, -oy); 3D Tiles viewers rotate y-up back to
/// z-up, so the same file serves three.js and a tileset. One mesh, one primitive (triangles),
/// one matte material: grey, or white times COLOR_0 when colours are given. Indices are
/// uint16 when there are at most 65535 points, else uint32.
///
/// @param mesh     triangles with in-range indices; faces with a repeated index and points no
///                 kept face uses are left out (the others keep their order)
/// @param options  see GlbOptions
/// @param[out] result  optional: offset, sizes, quantisation
/// @return the bytes of the .glb
/// @throws um::Error on an empty mesh, out-of-range indices, non-finite coordinates, extras of
///         the wrong size, Draco asked for but not built in, or an encoder failure.
/// \bug Positions only in a projected CRS with metre-like units: nothing here knows about CRSs.
/// \bug No textures, no per-face colours, no multiple primitives, no CESIUM_RTC (the offset goes
///      into the node or, for tiles, into the tile transform).
std::vector<std::uint8_t> encodeGlb(
  const GlbMesh& mesh, const GlbOptions& options, GlbResult* result = nullptr);

/// encodeGlb() written to `path` through a temporary renamed at the end (no half-written file).
/// @throws um::Error as encodeGlb(), or when the file cannot be written.
GlbResult writeGlb(const GlbMesh& mesh, const GlbOptions& options, const std::string& path);

/// True when this build has Draco.
bool glbHasDraco();

/// Unit vertex normals of `mesh` (z-up input axes, as GlbMesh::normals wants them): the
/// area-weighted mean of the normals of the faces around each point, (0,0,1) for a point no
/// face uses or whose faces cancel. Faces are taken as oriented (counter-clockwise outward).
/// @param mesh  triangles with in-range indices
/// @return one normal per point
std::vector<std::array<float, 3>> vertexNormals(const TriangleMesh& mesh);

/// One scalar per point mapped to colours (a blue-white-red diverging map over [lo, hi]; lo >=
/// hi: the range of the values). NaN values become grey.
std::vector<std::array<std::uint8_t, 3>> scalarColors(
  const std::vector<double>& values, double lo = 0, double hi = 0);
} // namespace um
