// Dihedral angles measured at the scale of the sampling, for the crease measures.
// Plain C++17 + Eigen, no VTK.
//
// Why a scale: a Poisson (or any smooth) reconstruction spreads a 90 degree roof edge over two
// or three edges of 30-45 degrees each, so an edge-by-edge dihedral misses it, while a fillet of
// a few spacings' radius is a rounded corner however finely it is tessellated. The angle here is
// taken between the area-weighted mean normals of the faces within `radius` of a point, one
// mean on each side of a plane through the point across the crease. The across direction comes
// from the faces themselves (the normals rotate about the crease direction: the eigenvector of
// the smallest eigenvalue of sum(area * n n^T)), not from the edge, so an edge that crosses a
// crease diagonally is measured against the crease, not along itself.
#pragma once

#include "umMeshTopology.h"
#include "umTypes.h"

#include <cstdint>
#include <vector>

namespace um
{
/// The angle at one point (degrees) and the direction across the crease it was measured with.
struct CreaseAngle
{
  double degrees = 0;
  Vec3 across = Vec3::Zero(); ///< unit, perpendicular to the crease direction and the mean normal
};

/// Scale-aware dihedral angle at point p.
///
/// @param[in] mesh, topo  the mesh and its topology (buildTopology())
/// @param[in] p       where to measure (e.g. on an edge)
/// @param[in] seeds   faces the neighbourhood is grown from (e.g. the faces of an edge); always
///                    part of it; a face is added when it shares a vertex with a face of the
///                    neighbourhood and lies within `radius` of p (exact point-triangle distance)
/// @param[in] radius  neighbourhood radius (> 0)
/// @param[in] across  if not null, split with this direction instead of the faces' own one
/// @return the angle between the mean normals of the faces whose centroid lies on either side
///         of the plane through p perpendicular to `across`; 0 when a side is empty
///
/// \bug The neighbourhood is capped at 4096 faces (a mesh much finer than `radius`).
CreaseAngle creaseAngleAt(const TriangleMesh& mesh, const MeshTopology& topo, const Vec3& p,
  const std::vector<std::int32_t>& seeds, double radius, const Vec3* across = nullptr);

/// Kinds of the edges of a mesh for the crease measures.
struct SharpEdgeSet
{
  std::vector<std::int32_t> sharp;    ///< interior edges whose angle at the midpoint >= threshold
  std::vector<std::int32_t> boundary; ///< edges with one face
  std::vector<std::int32_t> nonManifold; ///< edges with three faces or more (also sharp)
  std::vector<double> midpointAngle;     ///< per edge of the mesh (degrees; 0 for boundary ones)
};

/// Classifies every edge (parallel; the lists are in edge order whatever the thread count).
///
/// @param[in] mesh, topo  the mesh and its topology
/// @param[in] thresholdDegrees  sharp when creaseAngleAt(midpoint, its faces) >= this
/// @param[in] radius  neighbourhood radius of creaseAngleAt()
/// @param[in] threads worker threads (0: default)
SharpEdgeSet classifyEdges(const TriangleMesh& mesh, const MeshTopology& topo,
  double thresholdDegrees, double radius, int threads = 0);

/// Points every `step` along the edges listed (an edge of length L gets max(1, ceil(L/step))
/// samples at the centres of equal parts), in list order.
///
/// @param[out] edgeOfSample  if not null, the list position of each sample's edge
std::vector<Vec3> sampleEdges(const TriangleMesh& mesh, const MeshTopology& topo,
  const std::vector<std::int32_t>& edges, double step,
  std::vector<std::int32_t>* edgeOfSample = nullptr);

/// Crest samples of the creases: samples every `step` on the edges whose midpoint angle is at
/// least half the threshold, kept where the angle at the sample itself reaches the threshold
/// and is a local maximum across the crease (not below the angles at sample +- shift*across,
/// measured with the same split direction). The maximum test thins the band of edges a smooth
/// crease is spread over to its crest, so one crease line in another mesh can recall it.
///
/// @param[in] mesh, topo, edges  the mesh, its topology and its classifyEdges() result
/// @param[in] thresholdDegrees   crease threshold
/// @param[in] radius, step, shift  neighbourhood radius, sample step, maximum-test shift
/// @param[in] threads  worker threads (0: default); the samples do not depend on it
/// @param[out] sampleEdge  if not null, the mesh edge of every kept sample
std::vector<Vec3> creaseSamples(const TriangleMesh& mesh, const MeshTopology& topo,
  const SharpEdgeSet& edges, double thresholdDegrees, double radius, double step, double shift,
  int threads = 0, std::vector<std::int32_t>* sampleEdge = nullptr);

/// Crest vertices: vertices of the edges whose midpoint angle is at least half the threshold
/// where the angle at the vertex (its faces as seeds) reaches the threshold and passes the same
/// local-maximum test as creaseSamples(). In vertex order.
std::vector<std::int32_t> creaseVertices(const TriangleMesh& mesh, const MeshTopology& topo,
  const SharpEdgeSet& edges, double thresholdDegrees, double radius, double shift, int threads = 0);
} // namespace um
