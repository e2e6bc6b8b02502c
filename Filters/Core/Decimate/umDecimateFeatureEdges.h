// The feature edges of FeaturePenalty::Lines (DecimateOptions::featureEdges) from the dihedral
// angles of a mesh and, optionally, a feature mask: what vtkFeaturePreservingDecimate uses when
// it is given no FeatureLines input.
#pragma once

#include "umTypes.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace um
{
/// Which ends of a sharp edge must be feature vertices (the mask) for it to be a feature edge.
enum class FeatureEdgeMask
{
  Both, ///< both ends (the structure-tensor detector's vertices only)
  One,  ///< at least one end
  None  ///< the mask is not read: every sharp edge
};

struct FeatureEdgeOptions
{
  /// An edge with two faces is sharp when their normals differ by more than this (degrees).
  double angleDeg = 30;
  /// Connected pieces of fewer feature edges than this are dropped (specks).
  int minEdges = 5;
  /// Which ends the mask must mark.
  FeatureEdgeMask mask = FeatureEdgeMask::Both;
  /// > 0: at most this many feature edges, the sharpest: the largest number k such that the
  /// k sharpest edges (ties by edge) leave at most maxEdges in pieces of >= minEdges. 0: all.
  std::size_t maxEdges = 0;
};

/// The sharp edges of `mesh` (exactly two faces, normals more than angleDeg apart) whose ends the
/// mask marks as options.mask asks, in connected pieces of at least minEdges of them; with
/// maxEdges, only the sharpest of them.
///
/// Why a choice of mask: on Poisson meshes of LiDAR scans the detector's mask covers about a
/// tenth of the sharp edges (8% of the crease samples on dales3d_00017); a crease the mask misses
/// is decimated like any other surface. None lets the dihedral angle alone pick the creases
/// (more crease recall, more mean distance at the same face count: see
/// Testing/Benchmarks/results/2026-12-20_crease.md).
///
/// @param mesh    triangle mesh (an edge of a face with a repeated index is one of its faces
///                when its two ends differ)
/// @param mask    one entry per point (non-zero: feature vertex); may be empty with
///                FeatureEdgeMask::None
/// @param options see FeatureEdgeOptions
/// @return the feature edges as (smaller id, larger id), in increasing order
/// @throws um::Error when the mask is needed and its size is not the number of points
/// \bug Non-manifold edges (three or more faces) and boundary edges are never feature edges.
std::vector<std::array<std::int32_t, 2>> dihedralFeatureEdges(const TriangleMesh& mesh,
  const std::vector<std::uint8_t>& mask, const FeatureEdgeOptions& options);
} // namespace um
