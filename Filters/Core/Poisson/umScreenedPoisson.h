// Screened Poisson surface reconstruction (Kazhdan & Hoppe 2013), VTK-free core of
// vtkPoissonSurface. Plain C++17 + Eigen.
#pragma once

#include "umTypes.h"

#include <vector>

namespace um
{
struct PoissonOptions
{
  int depth = 8;               ///< maximum octree depth, 1..12
  /// adaptive depth, > 0: a sample lives at the shallowest depth whose node holds at most this
  /// many samples (counted as PCL's pcl::Poisson counts them), see README.md
  double samplesPerNode = 1.5;
  double pointWeight = 4.0;    ///< screening weight (Kazhdan-Hoppe alpha), >= 0
  double scale = 1.1;          ///< reconstruction cube / bounding cube of samples, >= 1
  bool outputNormals = false;  ///< from the gradient of the implicit function
  int threads = 0;             ///< 0: default thread count
  ProgressCallback progress;
  /// Boundary of the reconstruction cube: false (default) = Dirichlet, the implicit function
  /// is 0 on the cube (open scans close near the samples, as in PoissonRecon 4 / PCL); true =
  /// Neumann (zero normal derivative; open scans tend to extend to the cube's faces).
  bool neumannBoundary = false;
  int fullDepth = 5;           ///< levels up to this depth are solved on complete grids
  int cgIterations = 60;       ///< max conjugate-gradient iterations on the adaptive levels
  double cgTolerance = 1e-5;   ///< relative residual at which a level's CG stops
};

struct PoissonResult
{
  TriangleMesh mesh;                 ///< watertight manifold triangle mesh, outward oriented
  std::vector<Vec3> normals;         ///< per output vertex when outputNormals (unit, outward)
  std::vector<float> sampleDistance; ///< per output vertex: distance to the nearest input sample
  /// per output vertex: number of input samples within one finest-cell width (the edge of a
  /// depth-`depth` cell of the reconstruction cube, in input units) of the vertex
  std::vector<float> sampleDensity;
  double isoValue = 0;               ///< iso-value of the implicit function that was extracted
  int maxDepthUsed = 0;              ///< deepest octree level that holds samples
};

/// Screened Poisson surface reconstruction of oriented points.
///
/// Method (details in README.md next to this header):
///  - points are recentred and scaled into the unit cube (so UTM offsets and any units work;
///    the mesh is put back in place);
///  - adaptive octree: complete down to `fullDepth`; below, each sample has a depth: the
///    shallowest at which its node holds at most samplesPerNode samples, a node of size h
///    holding 0.725 * rho * h^2 of them (rho: kNN density, smoothed over the neighbourhood; 0.725
///    is what PCL's kernel count gives on a uniformly sampled plane, so depths follow PCL's
///    pcl::Poisson for the same samplesPerNode); cells around deeper samples are refined;
///  - finite elements: continuous piecewise-trilinear (degree-1 B-spline) functions on the
///    octree, hanging nodes taking the coarser level's value;
///  - vector field: each normal, weighted by the area its sample stands for, splatted
///    trilinearly at the sample's depth; exact Galerkin right-hand sides on every level;
///  - screened system: Laplacian + alpha * 2^d * sum_s area_s B_i(s) B_j(s), solved coarse to
///    fine (cascadic Jacobi-preconditioned conjugate gradients): complete levels to a relative
///    residual of 1e-7, adaptive levels in their narrow band (cgIterations / cgTolerance) with
///    Dirichlet values from the coarser level; cube boundary Dirichlet (outside value) by
///    default, Neumann as an option;
///  - iso-value: area-weighted average of the implicit function at the samples;
///  - extraction per octree leaf: marching squares on every leaf face, on the finest subdivision
///    of that face by neighbouring leaves, with a canonical vertex per edge crossing (the finest
///    sub-edge); face segments are chained into closed loops per leaf and triangulated (fan from
///    a vertex when no diagonal lies on a leaf face, else from a centre vertex). Every face
///    segment is shared by exactly two leaves, so the mesh is watertight, manifold and
///    consistently (outward) oriented across depth changes; the cube boundary counts as outside.
///
/// @param points   sample positions (>= 10, finite); duplicates are tolerated
/// @param normals  one per point, outward; need not be unit (the length weighs the sample's
///                 flux); zero normals carry no flux but still screen
/// @param options  see PoissonOptions
/// @return mesh and per-vertex arrays; bit-identical for any thread count
/// @throws um::Error on bad input (too few points, non-finite values, wrong normal count,
///         all points identical, depth outside 1..12, bad options); um::Aborted if progress
///         asks to stop
///
/// \bug Degree-1 elements: the surface is less smooth than with Kazhdan's degree-2 B-splines
///      (faceting at the finest cell size; normals from the implicit function can deviate by
///      up to ~25 degrees where the depth changes). The cascadic solve never revisits coarse
///      levels, so far from the samples the function is only as accurate as the coarse levels.
///      Surfaces invented far from the samples (under airborne scans) follow coarse cells and
///      are closed on the cube boundary if they reach it; trim them with trimBySampleDistance.
///      Memory: about 400 bytes per active fine node during the finest solve.
PoissonResult reconstructScreenedPoisson(
  const std::vector<Vec3>& points, const std::vector<Vec3>& normals, const PoissonOptions& options);

/// Which faces trimBySampleDistance removes.
enum class TrimRule
{
  AnyVertexFar, ///< remove a face if any of its vertices is farther than maxDistance (default)
  AllVerticesFar ///< remove a face only if all three vertices are farther
};

/// Removes faces far from the samples (by PoissonResult::sampleDistance), drops unused vertices,
/// keeps the per-vertex arrays (normals, sampleDistance, sampleDensity) in step.
///
/// @param[in,out] result   a reconstruction with sampleDistance filled
/// @param maxDistance      distance threshold in input units
/// @param rule             AnyVertexFar (default, clean cut) or AllVerticesFar (keeps a fringe)
/// @throws um::Error if sampleDistance does not match the vertex count
///
/// \bug The trimmed mesh is open (no longer watertight) and may have small disconnected pieces.
void trimBySampleDistance(
  PoissonResult& result, double maxDistance, TrimRule rule = TrimRule::AnyVertexFar);
} // namespace um
