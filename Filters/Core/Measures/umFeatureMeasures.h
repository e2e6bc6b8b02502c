// Measures that see features: how well a simplified (compared) mesh keeps the creases, the
// feature vertices and the normals of a reference mesh. The core of the feature columns of
// vtkHausdorffCompare. Plain C++17 + Eigen, no VTK.
//
// Why: a feature vertex "within half a spacing of the surface" is kept by every decimator at
// the usual ratios, a rounded roof edge included. These measures ask whether the compared mesh
// still has a crease where the reference has one, how far the feature vertices moved, and how
// much the surface orientation changed.
//
// All lengths are in units of the spacing s: the reference's mean edge length unless given.
// Crease angles are measured at the scale of the spacing (umCreaseAngle.h).
#pragma once

#include "umTypes.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace um
{
/// Options of featureMeasures(). Lengths are multiples of the spacing.
struct FeatureMeasureOptions
{
  /// The spacing s in model units; <= 0: the reference's mean edge length.
  double spacing = 0;
  /// A reference edge is a crease at this angle (degrees) or more.
  double referenceCreaseAngle = 30;
  /// A compared edge is a crease at this angle (degrees) or more (lower than the reference's so
  /// that a kept crease which lost a few degrees still counts).
  double comparedCreaseAngle = 20;
  /// Neighbourhood radius of the crease angle (in s): faces this close to the point count.
  double angleRadius = 1.0;
  /// Crease and boundary samples every this much (in s).
  double sampleStep = 0.5;
  /// A reference sample is recalled when a compared crease (or boundary) edge is this close
  /// (in s); also a second, wider tolerance for context.
  double recallTolerance = 0.25;
  double wideRecallTolerance = 0.5;
  /// Shift of the local-maximum test across a crease (in s), see creaseSamples().
  double crestShift = 0.5;
  /// Tolerances (in s) of the retention shares of feature vertices.
  std::vector<double> retentionTolerances{ 0.1, 0.25, 0.5 };
  /// Worker threads (0: default); no result depends on it.
  int threads = 0;
  /// Progress in [0,1] from the calling thread; returning false throws um::Aborted.
  ProgressCallback progress;
};

/// Mean, 95th percentile (nearest rank) and maximum of a set of values; NaN when empty.
struct ValueSummary
{
  std::size_t count = 0;
  double mean = 0, p95 = 0, max = 0;
};

/// How well the crease samples of one kind are recalled by the compared mesh.
struct Recall
{
  std::size_t samples = 0;
  double recall = 0;     ///< share within recallTolerance (NaN when there is no sample)
  double wideRecall = 0; ///< share within wideRecallTolerance (NaN when there is no sample)
};

/// Result of featureMeasures().
struct FeatureMeasures
{
  double spacing = 0; ///< the s used (model units)
  /// Reference: crease edges (edges with a crest sample: the crest edges and the edges that
  /// cross the crest within about 0.25 s of it), boundary and non-manifold edges;
  /// compared: crease (angle >= comparedCreaseAngle, non-manifold included) and boundary edges.
  std::size_t referenceCreaseEdges = 0, referenceBoundaryEdges = 0, referenceNonManifoldEdges = 0;
  std::size_t comparedCreaseEdges = 0, comparedBoundaryEdges = 0;
  std::size_t referenceCreaseVertices = 0;
  /// Crest samples of the reference's creases against the compared crease edges.
  Recall crease;
  /// Samples of the reference's boundary edges against the compared boundary edges.
  Recall boundary;
  /// The reference's marked (IsFeature) vertices against the compared crease edges.
  Recall marked;
  /// Distances to the compared surface of the marked vertices and of the reference's crest
  /// vertices (creaseVertices(): on a crease of referenceCreaseAngle, at its crest).
  ValueSummary markedError, creaseVertexError;
  /// Shares of those vertices within each of options.retentionTolerances (times s).
  std::vector<double> markedRetention, creaseVertexRetention;
  /// Area-weighted mean and 95th percentile of the angle (degrees) between each reference face's
  /// normal and the normal of the compared face closest to its centroid (oriented: a flipped
  /// face counts up to 180). Faces of zero area have no weight.
  double normalDeviationMean = 0, normalDeviationP95 = 0;
};

/// What featureMeasures() needs of the reference, computed once for many compared meshes
/// (the crease analysis of the reference is most of the cost).
struct ReferenceFeatures
{
  double spacing = 0;              ///< s (model units)
  std::vector<Vec3> creaseSamples; ///< crest samples (and samples of non-manifold edges)
  std::vector<Vec3> boundarySamples;
  std::vector<Vec3> markedPoints; ///< positions of the marked vertices
  std::vector<Vec3> creaseVertexPoints;
  bool hasMarks = false;
  /// Faces of positive area: centroid, unit normal, area.
  std::vector<Vec3> faceCentroids, faceNormals;
  std::vector<double> faceAreas;
  std::size_t creaseEdges = 0, boundaryEdges = 0, nonManifoldEdges = 0;
};

/// The reference half of featureMeasures(): uses spacing, referenceCreaseAngle, angleRadius,
/// sampleStep, crestShift, threads and progress of `options`.
///
/// @throws um::Error / um::Aborted as featureMeasures()
ReferenceFeatures analyzeReference(const TriangleMesh& reference,
  const std::vector<std::uint8_t>& marked, const FeatureMeasureOptions& options);

/// Feature measures of `compared` against an analysed reference; uses comparedCreaseAngle,
/// angleRadius (times the reference's spacing), the tolerances, threads and progress.
///
/// @throws um::Error / um::Aborted as featureMeasures()
FeatureMeasures featureMeasures(const ReferenceFeatures& reference, const TriangleMesh& compared,
  const FeatureMeasureOptions& options);

/// Feature measures of `compared` against `reference`.
///
/// @param[in] reference  the original surface (triangles needed)
/// @param[in] compared   the simplified surface (triangles needed)
/// @param[in] marked     one flag per reference point (non-zero: a feature vertex, e.g.
///                       IsFeature), or empty (then the marked figures are NaN / empty)
/// @param[in] options    thresholds, tolerances, threads, progress
/// @return the measures; deterministic, whatever options.threads
/// @throws um::Error  empty meshes, no triangles, NaN/Inf coordinates, out-of-range indices,
///                    `marked` of the wrong size, a non-finite or non-positive option, a
///                    reference whose edges all have zero length; um::Aborted
///
/// \bug Creases are judged at one scale (angleRadius): a fillet of radius below about two
/// spacings reads as a crease, one of more than about four spacings does not. Corners where
/// three creases meet have no single crease direction; their samples are judged like the others.
FeatureMeasures featureMeasures(const TriangleMesh& reference, const TriangleMesh& compared,
  const std::vector<std::uint8_t>& marked, const FeatureMeasureOptions& options);

/// ValueSummary of `values` (sorted copy; nearest-rank 95th percentile).
ValueSummary summarize(std::vector<double> values);
} // namespace um
