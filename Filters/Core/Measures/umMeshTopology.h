// Edge and face adjacency of a triangle mesh, for the feature measures (umFeatureMeasures.h).
// Plain C++17 + Eigen, no VTK.
#pragma once

#include "umTypes.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace um
{
/// What the feature measures need to know about one mesh: per-face geometry, the faces around
/// every vertex, and every undirected edge with the faces that use it.
struct MeshTopology
{
  std::vector<Vec3> faceNormal;   ///< unit normal, (0,0,0) for a degenerate face
  std::vector<double> faceArea;   ///< area
  std::vector<Vec3> faceCentroid; ///< mean of the corners
  /// Faces around vertex v: vertexFaces[vertexFaceOffset[v] .. vertexFaceOffset[v+1]).
  std::vector<std::uint32_t> vertexFaceOffset;
  std::vector<std::int32_t> vertexFaces;
  /// Undirected edges (a < b), sorted by (a, b).
  std::vector<std::array<std::int32_t, 2>> edges;
  /// The first two faces of each edge (-1 when there is none).
  std::vector<std::array<std::int32_t, 2>> edgeFaces;
  /// Number of faces of each edge: 1 boundary, 2 interior, 3 means three or more (non-manifold).
  std::vector<std::uint8_t> edgeFaceCount;
  double meanEdgeLength = 0; ///< over the undirected edges
};

/// Builds the topology of a validated mesh (see validateMesh()). Repeated corners in a face
/// (a degenerate face such as (a,a,b)) give no edge between the equal corners.
///
/// @param[in] mesh     triangles (indices in range, finite points)
/// @param[in] threads  worker threads (0: default); the result does not depend on it
/// @return the topology, in an order that depends on the mesh only
MeshTopology buildTopology(const TriangleMesh& mesh, int threads = 0);
} // namespace um
