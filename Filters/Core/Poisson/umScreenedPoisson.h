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
  double samplesPerNode = 1.5; ///< minimum samples per octree node (adaptive depth), > 0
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
/// Method: points are recentred and scaled into the unit cube (so UTM offsets and any units
/// work; the mesh is put back in place). An octree is complete down to `fullDepth` and refined
/// below it only around samples whose local density (samples per node area in a 3x3x3
/// neighbourhood) is at least `samplesPerNode`, down to `depth`. The implicit function is a
/// continuous piecewise-trilinear (degree-1 B-spline) finite element function on this octree
/// (hanging nodes take the value of the coarser level). Normals are splatted trilinearly at
/// each sample's own depth, weighted by the area the sample stands for. The screened system
/// (Laplacian + alpha 2^d point-interpolation term) is solved coarse-to-fine (cascadic
/// conjugate gradients): complete levels fully, adaptive levels in their narrow band with
/// Dirichlet values from the coarser level. Iso-value: area-weighted average of the function at
/// the samples. The surface is extracted per octree leaf from closed iso-curve loops on the
/// leaf faces (marching squares on the finest face subdivision, shared edge vertices), which
/// makes the mesh watertight and manifold across depth changes.
///
/// @param points   sample positions (>= 10, finite); duplicates are tolerated
/// @param normals  one per point, outward; need not be unit; zero normals carry no flux
/// @param options  see PoissonOptions
/// @return mesh and per-vertex arrays; bit-identical for any thread count
/// @throws um::Error on bad input (too few points, non-finite values, wrong normal count,
///         depth outside 1..12, bad options); um::Aborted if progress asks to stop
///
/// \bug Degree-1 elements: the surface is less smooth than with Kazhdan's degree-2 B-splines
///      (faceting at the scale of the finest cells). The cascadic solve never revisits coarse
///      levels, so far from the samples the function is only as accurate as the coarse levels.
///      The reconstruction cube boundary is treated as outside: a surface that would leave the
///      cube is closed on its boundary.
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
