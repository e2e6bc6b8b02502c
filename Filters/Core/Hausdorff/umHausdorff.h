// Hausdorff / mesh-to-mesh distances: the VTK-free core of vtkHausdorffCompare.
// Plain C++17 + Eigen, no VTK.
//
// Definition (the thesis'): the one-sided distance from mesh A to mesh B samples A (its
// vertices, optionally also area-uniform points on its faces, Metro-style) and measures, for
// every sample, the exact Euclidean distance to the closest point of B's surface (the union of
// its triangles, not its vertices). The symmetric Hausdorff distance is the larger of the two
// one-sided maxima.
//
// How: a TriangleBVH of the measured-against mesh; samples are queried in Morton (Z-curve)
// order, cut into fixed chunks of 1024 spread over the threads, each query starting from the
// distance to the previous sample's triangle. Every output is per sample index and the stats use
// fixed-chunk sums, so all results are bit-identical for any thread count.
#pragma once

#include "umTriangleBVH.h"
#include "umTypes.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace um
{
/// Shorthand for what is sampled on the `from` mesh; see optionsFor().
enum class SampleMode
{
  Vertices,         ///< the vertices only (the thesis' definition)
  VerticesAndFaces, ///< the vertices plus area-uniform face samples
};

/// Options of oneSidedDistance() / hausdorffDistance().
struct DistanceOptions
{
  /// Sample every point of `from` (also points no triangle uses). The thesis' definition:
  /// vertices of the sampled mesh against the faces of the other.
  bool sampleVertices = true;
  /// Extra area-uniform samples on the faces of `from` (Metro-style): total count.
  std::size_t faceSamples = 0;
  /// Or samples per unit area (used when faceSamples == 0): count = round(density * total
  /// area of `from`).
  double faceSampleDensity = 0;
  /// Face samples repeat for the same seed, whatever the thread count.
  std::uint64_t seed = 1;
  /// Worker threads (0: um::defaultThreadCount(), then hardware concurrency).
  int threads = 0;
  /// Progress in [0,1], called from the calling thread only, between blocks of 65536 queries;
  /// returning false aborts (um::Aborted is thrown). The mesh-taking variant first reports 0,
  /// builds the hierarchy (a share estimated from the sizes; no report or abort inside the
  /// build), then maps the queries onto the rest.
  ProgressCallback progress;
  /// Also fill OneSidedDistance::closestPoints (24 bytes per sample).
  bool storeClosestPoints = false;
};

/// Options for a SampleMode: Vertices, or VerticesAndFaces with `faceSamples` face samples.
///
/// @param[in] mode         what to sample
/// @param[in] faceSamples  total face samples for VerticesAndFaces (ignored for Vertices)
/// @return options with sampleVertices = true and faceSamples set
inline DistanceOptions optionsFor(SampleMode mode, std::size_t faceSamples = 0)
{
  DistanceOptions o;
  o.sampleVertices = true;
  o.faceSamples = mode == SampleMode::VerticesAndFaces ? faceSamples : 0;
  return o;
}

/// Summary of a set of distances. mean and rms are sums over fixed chunks of 8192 values
/// combined in chunk order: bit-identical for any thread count. All zero when samples == 0.
struct DistanceStats
{
  std::size_t samples = 0;
  double min = 0, max = 0, mean = 0, rms = 0;
};

/// Result of oneSidedDistance(): one entry per sample, in sample order.
struct OneSidedDistance
{
  std::vector<Vec3> samples;                 ///< vertices first, then face samples
  std::vector<double> distances;             ///< distance of each sample to the other surface
  std::vector<std::int32_t> closestTriangle; ///< triangle of `to` realising it
  std::vector<Vec3> closestPoints;           ///< closest points on `to` (storeClosestPoints)
  std::size_t vertexSamples = 0;             ///< samples [0, vertexSamples) are vertices
  DistanceStats stats;
  /// Sample index realising stats.max (the first one in sample order), -1 when empty.
  std::int64_t argMax = -1;
};

/// Distance from samples of `from` to the surface of `to`.
///
/// Far-apart meshes are not special: every distance is simply large (up to the distance
/// between the bounding boxes plus their sizes); nothing is clipped or rejected.
///
/// @param[in] from     mesh to sample (its points; its triangles only for face samples)
/// @param[in] to       surface measured against (needs triangles)
/// @param[in] options  sampling, seed, threads, progress
/// @return per-sample distances and their stats
/// @throws um::Error   empty mesh, no triangles in `to` (or in `from` when face samples are
///                     asked), NaN/Inf coordinates, out-of-range indices; um::Aborted
///
/// \bug Face samples need positive total area in `from`; a mesh of only degenerate triangles
/// gets no face samples (no error). When several triangles are equally close, which one
/// closestTriangle names depends on the whole sample set (query order and hints), never on the
/// thread count; the distance does not. Samples are all the points of `from`, also points no
/// triangle uses (so distances[i] belongs to from.points[i] for i < vertexSamples).
OneSidedDistance oneSidedDistance(
  const TriangleMesh& from, const TriangleMesh& to, const DistanceOptions& options);

/// Same, against a prebuilt hierarchy of `to` (reuse it for many `from` meshes).
///
/// @param[in] from     mesh to sample
/// @param[in] to       hierarchy of the surface measured against
/// @param[in] options  sampling, seed, threads, progress
OneSidedDistance oneSidedDistance(
  const TriangleMesh& from, const TriangleBVH& to, const DistanceOptions& options);

/// Distances from arbitrary points to the surface of `to` (parallel, deterministic, same
/// Morton-order scheme as oneSidedDistance()).
///
/// @param[in] points   query points (must be finite)
/// @param[in] to       hierarchy of the surface
/// @param[in] threads  worker threads (0: default)
/// @param[out] triangle  if not null, resized and filled with the closest triangles
/// @return one distance per point
/// @throws um::Error   on a NaN/Inf point
std::vector<double> pointDistances(const std::vector<Vec3>& points, const TriangleBVH& to,
  int threads = 0, std::vector<std::int32_t>* triangle = nullptr);

/// Area-uniform samples on the faces of `mesh`, deterministic from `seed` and independent of the
/// thread count: sample i is stratified in cumulative area ((i + u_i) / count of the total) and
/// placed uniformly in its triangle; u_i and the barycentrics come from a counter-based
/// splitmix64 hash of (seed, i). Samples are in triangle order.
///
/// @param[in] mesh     mesh with triangles (validated)
/// @param[in] count    number of samples
/// @param[in] seed     random seed
/// @param[in] threads  worker threads (0: default); the samples do not depend on it
/// @return `count` points (none if the total area is zero)
std::vector<Vec3> sampleFaces(
  const TriangleMesh& mesh, std::size_t count, std::uint64_t seed, int threads = 0);

/// Stats of `values` with fixed-chunk partial sums combined in order: bit-identical for any
/// `threads`.
///
/// @param[in] values   distances
/// @param[in] threads  worker threads (0: default)
DistanceStats computeStats(const std::vector<double>& values, int threads = 0);

/// Both one-sided distances and the symmetric Hausdorff distance.
struct HausdorffDistance
{
  OneSidedDistance aToB; ///< samples of a against the surface of b
  OneSidedDistance bToA; ///< samples of b against the surface of a
  double hausdorff = 0;  ///< max(aToB.stats.max, bToA.stats.max)
};

/// Symmetric Hausdorff distance between the surfaces of a and b (both need triangles).
///
/// @param[in] a,b      the meshes
/// @param[in] options  used for both directions (the same seed for both)
/// @throws um::Error   as oneSidedDistance()
HausdorffDistance hausdorffDistance(
  const TriangleMesh& a, const TriangleMesh& b, const DistanceOptions& options);
} // namespace um
