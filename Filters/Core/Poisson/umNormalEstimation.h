// Normal estimation and orientation for point clouds (VTK-free core of vtkPoissonSurface).
#pragma once

#include "umTypes.h"

#include <vector>

namespace um
{
/// How normals are oriented (their sign chosen).
///  - Up: toward +Z (airborne default). Points whose normal is nearly horizontal ("walls",
///    |n.z| < NormalOptions::wallThreshold) are not decided by the sign of n.z: they are oriented
///    away from the horizontal centroid of their neighbourhood when that centroid is clearly off
///    their plane (a wall next to a roof points away from the roof), otherwise by propagation
///    from already oriented neighbours over the kNN graph.
///  - Viewpoint: toward NormalOptions::viewpoint.
///  - Propagate: consistent propagation over a minimum spanning tree of the kNN graph
///    (weights 1 - |n_i . n_j|, Hoppe et al. 1992), each connected component seeded at its highest
///    point with its normal pointing up.
enum class NormalOrientation
{
  Up,
  Viewpoint,
  Propagate
};

struct NormalOptions
{
  int neighbours = 16;                                  ///< k of the kNN neighbourhoods (>= 3)
  NormalOrientation orientation = NormalOrientation::Up;
  Vec3 viewpoint{ 0, 0, 0 };                            ///< for NormalOrientation::Viewpoint
  int threads = 0;                                      ///< 0: default thread count
  ProgressCallback progress;
  double wallThreshold = 0.25;                          ///< Up: |n.z| below this is a wall
};

/// PCA normals for every point, oriented as asked.
///
/// The normal of a point is the eigenvector of the smallest eigenvalue of the covariance of its
/// `neighbours` nearest neighbours (itself included). Coordinates are recentred on the cloud's
/// centre before the covariance is formed, so UTM-sized coordinates lose no precision.
///
/// @param points   input points (at least 3, finite)
/// @param options  neighbourhood size, orientation rule, threads, progress
/// @return one unit normal per point; identical for any thread count
/// @throws um::Error on too few points, non-finite coordinates or neighbours < 3
///
/// \bug A point whose neighbourhood is degenerate (all neighbours identical or collinear) gets
///      an arbitrary but deterministic normal (+Z when the covariance is zero). Up orientation
///      of isolated walls (no roof nearby, no oriented neighbours) cannot be decided and keeps
///      the PCA sign.
std::vector<Vec3> estimateNormals(const std::vector<Vec3>& points, const NormalOptions& options);

/// Repairs given normals: re-normalises them, replaces zero/NaN/Inf ones by PCA normals, and
/// flips them to agree with the orientation rule (see NormalOrientation).
///
/// @param points        input points (finite)
/// @param[in,out] normals one per point, repaired in place
/// @param options       neighbourhood size (for PCA and propagation), orientation rule, threads
/// @throws um::Error when normals.size() != points.size() or the points are invalid
///
/// \bug Propagate and the wall rule of Up follow neighbourhoods; across sharp 90 degree edges
///      the sign transferred by propagation can be wrong when no better clue exists.
void orientNormals(
  const std::vector<Vec3>& points, std::vector<Vec3>& normals, const NormalOptions& options);
} // namespace um
