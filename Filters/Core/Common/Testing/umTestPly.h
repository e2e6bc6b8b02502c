// The one PLY reader of the benchmarks and test helpers (library um_test_ply). Test and bench
// code only: the CLI and the plugin read PLY through VTK (Tools/urbanmesh/umCliPly.cxx).
#pragma once

#include "umTypes.h"

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace um
{
/// What readTestPly gives back.
struct TestPly
{
  TriangleMesh mesh;         ///< vertex x y z; faces fanned into triangles
  std::vector<Vec3> normals; ///< vertex nx ny nz, empty unless the vertex has all three
  std::size_t polygons = 0;  ///< faces as written in the file (before fanning)
  /// The vertex properties asked for by name, one value a vertex, as float; a name the file
  /// does not have is absent from the map.
  std::map<std::string, std::vector<float>> extra;
};

/// Reads a PLY file (ascii, binary_little_endian or binary_big_endian) whose vertex element has
/// x y z and, optionally, a face element with a vertex_indices (or vertex_index) list.
///
/// Every PLY scalar type is accepted for every property (char/int8 ... double/float64), in any
/// order; other vertex and face properties, list properties and other elements are skipped.
/// Faces of more than three corners are fanned from their first corner.
///
/// @param path   the file
/// @param extra  names of further vertex properties to return in TestPly::extra
/// @param faces  false: the face element is skipped (a point cloud from a mesh file, without
///               the memory of its triangles)
/// @return the mesh, normals and extra properties
/// @throws um::Error on an unreadable, malformed or truncated file, a vertex without x y z or a
///         face index outside the vertices
///
/// \bug The whole file is held in memory as doubles (points) and triangles: fine for benches,
///      not a streaming reader.
TestPly readTestPly(
  const std::string& path, const std::vector<std::string>& extra = {}, bool faces = true);

/// The mesh of readTestPly(path): points and (fanned) triangles.
TriangleMesh readTestPlyMesh(const std::string& path);
} // namespace um
