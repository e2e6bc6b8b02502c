// A final fitting pass of a decimated mesh: its vertices move (connectivity fixed) to lower the
// squared distance from the input's points to its surface (the distance energy of Hoppe et al.
// 1993, "Mesh optimization"). Plain C++17 + Eigen, no VTK. Used by decimate() through
// DecimateOptions::fitIterations; callable on its own.
#pragma once

#include "umTypes.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace um
{
/// Options of fitToPoints().
struct FitOptions
{
  /// Rounds (closest points found again on the moved surface each round); 0: nothing moves.
  int iterations = 0;
  /// Pull of a vertex to its position before the round, relative to the weight of the samples
  /// on its faces (> 0): keeps the vertices of flat regions, where the samples' planes leave
  /// the tangential directions free, where they are.
  double pull = 0.05;
  /// Largest move of a vertex in one round, as a fraction of the mean length of its edges.
  double stepCap = 0.25;
  /// A move is refused when a face at the vertex would turn more than this (degrees) from its
  /// normal before the fit, or lose its area.
  double maxTurnDeg = 30;
  /// ... or when its quality 4 sqrt(3) area / (sum of squared edges) would fall below this and
  /// below its quality before the round (the decimator's minTriangleQuality rule).
  double minQuality = 0.05;
  /// > 0 (with FitExtras::sampleNormals): a face is also pulled toward the mean normal m of the
  /// samples on it, each corner toward the plane with normal m through the face's centroid,
  /// with this weight against the distance term of the same samples.
  double normalWeight = 0;
  /// Worker threads (0: um::defaultThreadCount()); the result does not depend on them.
  int threads = 0;
};

/// Per-sample data of fitToPoints() (all optional).
struct FitExtras
{
  /// Empty, or one weight (>= 0) per entry of sampleIds (per sample when sampleIds is empty):
  /// the sample's share of the data term (e.g. more for the input's feature vertices).
  std::vector<float> sampleWeights;
  /// Empty, or one unit normal per sample (as sampleWeights; zero: none): the input's normal
  /// there, read by FitOptions::normalWeight.
  std::vector<Vec3> sampleNormals;
};

/// What fitToPoints() did.
struct FitResult
{
  /// Mean squared distance of the samples to the surface before the first round and before the
  /// last one (the closest points of the last round are not searched again).
  double meanSquaredBefore = 0, meanSquaredLastRound = 0;
  /// Vertices moved in the last round, and moves refused (reverted because a face at them would
  /// flip or degenerate) summed over the rounds.
  std::size_t moved = 0, refused = 0;
};

/// Moves the free vertices of `mesh` so that the surface comes closer to the sample points.
///
/// Each round: the closest point q of the surface to every sample p (a triangle BVH, the hint
/// being the sample's triangle of the round before) gives a triangle, barycentrics b and the
/// direction u from q to p (the face normal when p lies on the surface). The move d_v of every
/// free vertex v, with all other vertices at their old positions (Jacobi), solves
///   (sum_s b_sv u_s u_s^T + pull * W_v I) d_v = sum_s b_sv |p_s - q_s| u_s,  W_v = sum_s b_sv,
/// over the samples s on the faces at v: the weights b (not b^2) make a uniform shift of a face
/// exact, so simultaneous moves of its three corners do not overshoot. d_v is capped at
/// stepCap times v's mean edge length. A face whose new normal turns more than maxTurnDeg from
/// its normal before the fit, or whose quality falls below min(minQuality, its quality before
/// the round), reverts all of its corners' moves, repeated until no face fails.
///
/// Why: the collapses place every survivor once, from the quadrics or LT's constraints of the
/// moment; nothing ever looks at the input again, and the mean input->output distance is what
/// users and benchmarks measure.
///
/// Deterministic: closest points per sample, per-vertex gathers in a fixed order, per-face
/// checks; the result does not depend on the thread count. Memory: about 32 bytes per sample
/// and 60 per triangle (the BVH) besides the mesh.
///
/// @param[in,out] mesh   triangle mesh whose points move; triangles are not changed
/// @param[in] samples    the points to fit (e.g. the input of the decimation)
/// @param[in] sampleIds  indices into samples to use, or empty for all of them
/// @param[in] fixed      empty, or one entry per mesh point: non-zero never moves (bitwise)
/// @param[in] options    see FitOptions
/// @return counters, see FitResult
/// @throws um::Error when fixed has the wrong size or an index is out of range
///
/// \bug The fit sees the sample points only, not the input's faces: where the input is sampled
///      unevenly it follows the dense parts more. Checks are local (normals, quality): distant
///      parts may come to intersect. A sample whose closest output face is on another part of
///      the surface (a removed thin part) pulls that face; the step cap bounds how far.
FitResult fitToPoints(TriangleMesh& mesh, const std::vector<Vec3>& samples,
  const std::vector<std::int32_t>& sampleIds, const std::vector<std::uint8_t>& fixed,
  const FitOptions& options);

/// The same with per-sample weights and normals (see FitExtras): a sample of weight w counts
/// as w samples in the sums above.
///
/// @param[in] extras  see FitExtras
/// @throws um::Error also when sampleWeights or sampleNormals have the wrong size
FitResult fitToPoints(TriangleMesh& mesh, const std::vector<Vec3>& samples,
  const std::vector<std::int32_t>& sampleIds, const std::vector<std::uint8_t>& fixed,
  const FitOptions& options, const FitExtras& extras);
} // namespace um
