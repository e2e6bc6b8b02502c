// Normal estimation and orientation for point clouds (VTK-free core of vtkPoissonSurface).
#pragma once

#include "umTypes.h"

#include <cstddef>
#include <vector>

namespace um
{
/// Which rule decides the sign of the normals that have no trustworthy sign of their own
/// (estimated normals, replaced invalid normals, given normals that disagree with their
/// neighbourhood). Every rule only *seeds* a propagation over the kNN graph: it is applied
/// where it is reliable, and the rest of the cloud takes its sign from the seeds along a
/// minimum spanning tree of smooth neighbour pairs (Hoppe et al. 1992).
///  - Auto (default): Viewpoint when NormalOptions::viewpointKnown, otherwise Up; a connected
///    part that the Up rule cannot seed is seeded by an outward test (its most radial point
///    points away from the part's centroid), which is right for closed objects.
///  - Up: seeds are near-horizontal points with nothing above them (no sample higher in their
///    vertical column): the outside is above such a point in an airborne scan (the sky) and in
///    any closed object (a vertical ray upward leaves it without crossing the surface), so
///    their normal points up. Down-facing surfaces (eaves, balconies, the lower half of an
///    object) have something above them and are oriented by propagation, never flipped up.
///  - Viewpoint: seeds are points seen face-on from NormalOptions::viewpoint (a terrestrial
///    scanner station), their normal toward it.
///  - Propagate: no rule seeds; each connected part is seeded at its highest point, up.
enum class NormalOrientation
{
  Auto,
  Up,
  Viewpoint,
  Propagate
};

struct NormalOptions
{
  int neighbours = 16; ///< k of the kNN neighbourhoods (>= 3)
  NormalOrientation orientation = NormalOrientation::Auto;
  Vec3 viewpoint{ 0, 0, 0 };   ///< for Viewpoint (and Auto, see below)
  bool viewpointKnown = false; ///< Auto: the cloud is a scan from viewpoint
  int threads = 0;             ///< 0: default thread count
  ProgressCallback progress;
  /// Given normals are ignored as a whole (all re-oriented by the rule) when more than this
  /// fraction of them disagrees with its neighbourhood: their signs carry no information then.
  double maxInconsistentFraction = 0.25;
  /// Auto without a viewpoint uses Up when at least this fraction of the points are Up seeds
  /// (near-horizontal, nothing above: roofs and ground, the top of a closed object), else
  /// Propagate with the outward test.
  double minUpSeedFraction = 0.1;
};

/// What orientNormals() did (for tests, logs and the docs' figures).
struct NormalReport
{
  std::size_t points = 0;
  std::size_t replaced = 0;     ///< invalid normals (zero, NaN, Inf) replaced by PCA normals
  std::size_t inconsistent = 0; ///< valid given normals that disagreed with their neighbourhood
  std::size_t kept = 0;         ///< given normals trusted and kept exactly as given
  std::size_t flipped = 0;      ///< valid given normals whose sign was changed
  std::size_t seeds = 0;        ///< points oriented by the rule itself (not by propagation)
  bool givenTrusted = false;    ///< false: no given normal was trusted (none, or too inconsistent)
  NormalOrientation rule = NormalOrientation::Auto; ///< the seeding rule used (Auto resolved)
};

/// PCA normals for every point, oriented as asked (see NormalOrientation).
///
/// The normal of a point is the eigenvector of the smallest eigenvalue of the covariance of its
/// `neighbours` nearest neighbours (itself included). Coordinates are recentred on the cloud's
/// centre before the covariance is formed, so UTM-sized coordinates lose no precision.
///
/// @param points   input points (at least 3, finite)
/// @param options  neighbourhood size, orientation rule, threads, progress
/// @param report   optional: what was done
/// @return one unit normal per point; identical for any thread count
/// @throws um::Error on too few points, non-finite coordinates or neighbours < 3
///
/// \bug A point whose neighbourhood is degenerate (all neighbours identical or collinear) gets
///      an arbitrary but deterministic normal (+Z when the covariance is zero). A plate thinner
///      than about the neighbourhood radius mixes its two sides: the sign may then pass from
///      one side to the other.
std::vector<Vec3> estimateNormals(
  const std::vector<Vec3>& points, const NormalOptions& options, NormalReport* report = nullptr);

/// Repairs given normals without destroying correct ones.
///
/// 1. Normals that are zero, NaN or Inf are replaced by PCA normals (unsigned); the others are
///    re-normalised.
/// 2. Each given normal votes with its neighbours (weighted by |n_i.n_j|, neighbours on the same
///    sheet only, in two passes so that a wrong minority does not vote): a normal that agrees
///    with its neighbourhood is trusted and **kept exactly as given**, whatever the rule says.
/// 3. The other normals take their sign by propagation from the trusted ones over a minimum
///    spanning tree of the kNN graph (weights 1 - |n_i.n_j| plus an off-sheet penalty; across
///    sharp edges the sign is carried by the convex/concave test (n_i.d)(n_j.d) < 0).
/// 4. Parts of the cloud without any trusted normal are seeded by the orientation rule and
///    propagated the same way. When more than options.maxInconsistentFraction of the given
///    normals disagree with their neighbourhood, none is trusted (step 4 for the whole cloud).
///
/// @param points        input points (at least 3, finite)
/// @param[in,out] normals one per point, repaired in place
/// @param options       neighbourhood size, orientation rule, viewpoint, threads
/// @param report        optional: what was done
/// @throws um::Error when normals.size() != points.size() or the points are invalid
///
/// \bug A whole patch whose given normals are consistently wrong (all of it flipped) agrees
///      with itself and is kept. Sign transfer across a sharp edge needs both normals clearly
///      off the line joining the two points; with no such pair the sign can be wrong.
void orientNormals(const std::vector<Vec3>& points, std::vector<Vec3>& normals,
  const NormalOptions& options, NormalReport* report = nullptr);
} // namespace um
