// What a triangle mesh's topology costs a decimation that keeps it: components, boundary loops,
// handles, and the fewest faces a surface of that kind can have. VTK-free (C++17).
#pragma once

#include "umTypes.h"

#include <cstddef>
#include <cstdint>

namespace um
{
/// Topology of a triangle mesh, per connected component (components joined through shared
/// vertices), summed.
struct SurfaceTopology
{
  std::size_t components = 0;
  /// Components without a boundary edge (an edge with exactly one face).
  std::size_t closedComponents = 0;
  /// Cycles of boundary edges (components of the boundary-edge graph).
  std::size_t boundaryLoops = 0;
  /// Sum over the components of the genus g = (2 - chi - b) / 2 (chi = V - E + F, b boundary
  /// loops), rounded down; the number of handles for an orientable edge-manifold mesh.
  std::int64_t genus = 0;
  /// Faces of the smallest component.
  std::size_t smallestComponentFaces = 0;
  /// Sum over the components of the fewest faces a triangulated surface with the component's
  /// genus and boundary loops can have when its loops have 3 edges (see surfaceTopology()): an
  /// estimate of the floor of a decimation that keeps the topology
  /// (DecimateOptions::preserveTopology with preventNonManifold).
  std::size_t minimumFaces = 0;
};

/// Counts the topology of `mesh` (faces with a repeated index are ignored).
///
/// minimumFaces, per component, from Euler's formula and the simple-graph bound
/// 3F + E_b = 2E <= V (V - 1) (Heawood): a closed surface of Euler characteristic chi needs
/// V >= (7 + sqrt(49 - 24 chi)) / 2 vertices and F = 2 (V - chi) faces (4 for a sphere, 14 for
/// a torus). A component with b >= 1 boundary loops of 3 edges each, capped by a fan of 3 faces
/// per loop, is such a closed surface (chi + b): it needs that many faces minus 3b, and at least
/// max(b, 1) (1 for a disk). Not always reachable by edge collapses; loops of more edges can make
/// the true floor lower.
///
/// @param mesh triangle mesh, need not be manifold (faces with an out-of-range index are ignored)
/// @return the counts; all zero for a mesh without faces
/// \bug Genus is only meaningful on edge-manifold, orientable components; boundary loops that
///      touch at a vertex count as one loop.
SurfaceTopology surfaceTopology(const TriangleMesh& mesh);
} // namespace um

namespace um
{
/// Removes from `mesh` the triangles of every connected component (joined through shared
/// vertices) with fewer than `minFaces` faces; points are kept (decimate() drops unreferenced
/// points, and the point indices stay those of the input). For inputs whose small closed pieces
/// (tetrahedron-like blobs of a Poisson surface around vegetation) would each keep at least 4
/// faces of a small budget. Faces with a repeated index count as faces of their component.
///
/// @param mesh     triangle mesh, modified in place (triangle order kept)
/// @param minFaces components with fewer faces are removed; 0 or 1 removes nothing
/// @return the number of components removed (0, mesh unchanged, when an index is out of range)
std::size_t dropSmallComponents(TriangleMesh& mesh, std::size_t minFaces);
} // namespace um
