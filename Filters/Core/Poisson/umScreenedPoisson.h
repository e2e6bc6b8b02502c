// Screened Poisson surface reconstruction (Kazhdan & Hoppe 2013) of oriented points, the
// VTK-free core of vtkPoissonSurface. Plain C++17 + Eigen. How it is implemented, what it was
// measured at and how it compares with PCL: README.md next to this header.
#pragma once

#include "umTypes.h"

#include <vector>

namespace um
{
/// Options of reconstructScreenedPoisson(). Defaults are vtkPoissonSurface's for the options it
/// exposes; depth, samplesPerNode, pointWeight and scale mean what they mean in pcl::Poisson.
struct PoissonOptions
{
  /// Maximum octree depth, 1..12: the finest cells are the reconstruction cube / 2^depth.
  int depth = 8;
  /// > 0. Adaptivity: a sample lives at the shallowest depth whose node holds at most this many
  /// samples, so dense parts get finer cells; smaller values give finer meshes.
  double samplesPerNode = 1.5;
  /// >= 0. Screening weight (Kazhdan-Hoppe alpha): how strongly the surface is pulled through
  /// the samples; 0 gives the unscreened Poisson surface.
  double pointWeight = 4.0;
  /// >= 1. Reconstruction cube / bounding cube of the samples: room for the surface to close.
  double scale = 1.1;
  /// Fill PoissonResult::normals from the gradient of the implicit function.
  bool outputNormals = false;
  /// Worker threads; 0: um::defaultThreadCount(), or every core if that is 0. The result does
  /// not depend on it.
  int threads = 0;
  /// Called with the fraction done; returning false aborts (um::Aborted is thrown).
  ProgressCallback progress;
  /// Boundary condition on the reconstruction cube. false: Dirichlet, the function is "outside"
  /// on the cube, so open scans close near the samples (as in PoissonRecon 4 / PCL). true:
  /// Neumann (zero normal derivative); open scans tend to extend to the cube's faces.
  bool neumannBoundary = false;
  /// 0..8. Levels up to this depth are complete grids, solved everywhere (to a relative residual
  /// of 1e-7), not only near the samples: they decide the function far from the samples.
  int fullDepth = 5;
  /// >= 1. Maximum conjugate-gradient iterations on each adaptive level.
  int cgIterations = 60;
  /// > 0. Relative residual at which the conjugate gradients of an adaptive level stop.
  double cgTolerance = 1e-5;
  /// > 0: the reconstruction cube is this edge length (input units) around cubeCentre instead
  /// of the samples' bounding cube * scale (then ignored); every sample must lie inside. Lets
  /// neighbouring tiles put their octree cells on one lattice (Filters/Core/Tiles).
  double cubeSize = 0;
  Vec3 cubeCentre = Vec3::Zero();
};

/// Output of reconstructScreenedPoisson(); the per-vertex arrays are in step with mesh.points.
struct PoissonResult
{
  TriangleMesh mesh;                 ///< watertight manifold triangle mesh, outward oriented
  std::vector<Vec3> normals;         ///< per vertex when outputNormals (unit, outward), else empty
  std::vector<float> sampleDistance; ///< per vertex: distance to the nearest input sample
  /// per vertex: number of input samples within one finest-cell width (the edge of a
  /// depth-`depth` cell of the reconstruction cube, in input units) of the vertex
  std::vector<float> sampleDensity;
  double isoValue = 0;  ///< iso-value of the implicit function that was extracted
  int maxDepthUsed = 0; ///< deepest octree level that holds samples
};

/// Screened Poisson surface reconstruction: the closed surface whose inside indicator's
/// gradient best matches the oriented samples, pulled through the samples by screening.
///
/// Why: a watertight, manifold mesh from noisy LiDAR with holes, adaptive to the sampling
/// density, without PCL; deterministic, so images and regression tests do not depend on the
/// machine's cores.
///
/// Algorithm (trilinear finite elements on an adaptive octree):
///   P <- points mapped into the unit cube (bounding cube * scale, recentred)
///   depth(s) <- shallowest d in fullDepth..depth whose node holds <= samplesPerNode samples
///               (from a kNN density); area(s) <- 1 / density(s)
///   octree <- complete grids to fullDepth; below, at each depth d refine the cells around
///             (3x3x3 one level deeper) every sample with depth(s) > d
///   V <- sum_s area(s) * normal(s) * trilinear splat at depth(s)
///   for d = 0 .. depth:                                  // cascadic, coarse to fine
///     b_d <- integral grad(B_i) . V                     // exact Galerkin right-hand side
///     A_d <- Laplacian + pointWeight * 2^d * sum_s area(s) B_i(s) B_j(s)
///     x_d <- Jacobi-preconditioned CG on A_d x = b_d, started from x_{d-1} prolonged;
///            hanging nodes and (Dirichlet) cube boundary fixed
///   iso <- area-weighted mean of x at the samples
///   x <- hanging nodes from the final coarser values, cube-boundary nodes >= iso
///   mesh <- per octree leaf: marching squares on each leaf face (finest subdivision),
///           one vertex per edge crossing (on its finest sub-edge), face segments chained
///           into loops, each loop a fan from a vertex or from a centre vertex
///   per vertex: sampleDistance, sampleDensity, normals (central differences of x)
/// Every face segment is shared by exactly two leaves, hence watertight, manifold and
/// consistently oriented where the depth changes too.
///
/// @param points   sample positions (>= 10, finite); duplicates are tolerated
/// @param normals  one per point, outward; need not be unit (the length weighs the sample's
///                 flux); zero normals carry no flux but still screen
/// @param options  see PoissonOptions
/// @return mesh and per-vertex arrays in input coordinates; bit-identical for any thread count
/// @throws um::Error on bad input (too few points, non-finite values, wrong normal count,
///         all points identical, an option out of its range); um::Aborted if progress asks to
///         stop
///
/// \bug Degree-1 elements: less smooth than Kazhdan's degree-2 B-splines (faceting at the
///      finest cell size; output normals deviate where the depth changes).
/// \bug The cascadic solve never revisits coarse levels: far from the samples the function is
///      only as accurate as the complete levels.
/// \bug Surfaces invented far from the samples (under airborne scans) follow coarse cells and
///      close on the cube boundary if they reach it; trim them with trimBySampleDistance().
/// \bug Memory peaks during the finest level's solve (neighbour tables and CG vectors per
///      active node); see README.md for figures.
PoissonResult reconstructScreenedPoisson(
  const std::vector<Vec3>& points, const std::vector<Vec3>& normals, const PoissonOptions& options);

/// Which faces trimBySampleDistance() removes.
enum class TrimRule
{
  AnyVertexFar,  ///< remove a face if any of its vertices is farther than maxDistance (default)
  AllVerticesFar ///< remove a face only if all three vertices are farther
};

/// Removes faces far from the samples (by PoissonResult::sampleDistance), drops unused vertices,
/// keeps the per-vertex arrays (normals, sampleDistance, sampleDensity) in step.
///
/// Why: the invented closing surfaces of open scans lie far from any sample.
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
