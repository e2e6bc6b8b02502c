// Garland-Heckbert quadric edge-collapse decimation with a feature penalty (thesis eq. 4.5).
// VTK-free core of vtkFeaturePreservingDecimate: plain C++17 + Eigen.
#pragma once

#include "umTypes.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace um
{
/// How feature vertices (DecimateOptions::featureMask) are protected.
enum class FeaturePenalty
{
  /// Thesis eq. 4.5: cost(pair) + penaltyScale * meanVertexCost.
  Additive,
  /// cost(pair) * featureWeight. Note: a pair whose QEM cost is 0 (flat region) stays at 0.
  Multiplicative,
  /// Feature vertices are treated like locked vertices: they never move or disappear.
  Lock
};

/// What the Additive penalty (FeaturePenalty::Additive) is proportional to.
enum class PenaltyReference
{
  /// Penalty(t) = penaltyScale * C(t), where C(t) tracks the cost of the collapses being
  /// performed now (see decimate(), "Current penalty reference"). Quadric costs grow by orders
  /// of magnitude during decimation, so this is what keeps protecting features at real budgets.
  Current,
  /// Thesis-literal eq. 4.5: penalty = penaltyScale * meanVertexCost of the INPUT, constant.
  /// Measured: negligible at real budgets (a 10% decimation of a half-marked sphere kept 306
  /// marked vs 320 unmarked vertices), since the costs soon exceed it by orders of magnitude.
  Input
};

/// Options of decimate(). Defaults are those of vtkFeaturePreservingDecimate.
struct DecimateOptions
{
  /// Fraction of the input faces to remove, in [0,1).
  double targetReduction = 0.9;
  /// >= 0: stop at this many faces instead (overrides targetReduction).
  std::int64_t targetFaces = -1;
  /// >= 0: also stop as soon as the cheapest remaining collapse has a queue key (the penalised
  /// cost, same units as DecimateResult::meanVertexCost) larger than this.
  double maxError = -1;

  /// Empty, or one entry per input point; non-zero marks a feature vertex.
  std::vector<std::uint8_t> featureMask;
  /// How a pair with a feature endpoint is penalised. A pair (v1,v2) is penalised once (not
  /// twice) when v1 OR v2 is a feature vertex. After a collapse the merged vertex is a feature
  /// vertex when either endpoint was one.
  FeaturePenalty penalty = FeaturePenalty::Additive;
  /// Additive: penalty = penaltyScale * reference cost (see penaltyReference; with
  /// PenaltyReference::Input and 1.0 this is thesis eq. 4.5 literally).
  double penaltyScale = 1.0;
  /// Additive: what the penalty is proportional to (ignored by the other modes).
  PenaltyReference penaltyReference = PenaltyReference::Current;
  /// Multiplicative: cost factor for penalised pairs.
  double featureWeight = 10.0;
  /// Placement of a penalised pair with exactly one feature endpoint.
  /// true (default): the feature vertex keeps its position and the other endpoint moves onto it
  /// (the feature point is preserved exactly; its cost is v_f^T (Q1+Q2) v_f + penalty).
  /// false: thesis-literal reading "the placement is not changed": the usual optimal QEM
  /// placement, only the cost is penalised.
  /// Pairs of two feature vertices always use the optimal QEM placement.
  bool featureSnap = true;

  /// Empty, or one entry per input point; non-zero = locked: never moves nor disappears. A pair
  /// with one locked endpoint collapses onto it; a pair of two locked vertices never collapses.
  std::vector<std::uint8_t> lockedMask;

  /// > 0: Garland-Heckbert virtual pairs: every pair of input vertices closer than this
  /// (Euclidean distance, strictly) that shares no edge is also a candidate. Contracting one
  /// merges the two vertices (optimal placement of Q1+Q2, same cost, feature and lock rules as an
  /// edge) and removes no face: it joins separate parts, so the output may be non-manifold.
  /// Needs preventNonManifold = false and preserveTopology = false (um::Error otherwise), and
  /// turns the parallel phase off (partitions is treated as 1). See decimate(), "Virtual pairs".
  /// 0 (default): mesh edges only.
  double virtualPairDistance = 0;

  /// Weight of the quadric of each face plane, in [0,1]: areaWeighting * (face area) +
  /// (1 - areaWeighting) * (mean face area of the input). Costs are area * squared distance for
  /// any value. 1: pure area weighting (GH's choice: independent of the tessellation, but a
  /// small-area part such as a thin spike is cheap to remove whatever its height); 0: every face
  /// alike (costs follow the sampling density, which is what a mean over the input vertices
  /// measures). The default blend was better than both ends on the Poisson meshes of the
  /// benchmark (distance of the input vertices to the output, % of the diagonal, at 10% / 3% of
  /// the faces: 1.485M faces, mean 0.002949 / 0.005727 with 1, 0.002967 / 0.005675 with 0,
  /// 0.002932 / 0.005633 with 0.5; 412k faces, max 0.198 / 0.245 with 1, 0.131 / 0.256 with
  /// 0, 0.130 / 0.252 with 0.5). Not better everywhere: on Poisson meshes of the other shared
  /// scans (mean distance 0.5 vs 1, at 10% / 3%) dales3d_00052 (179k faces) -3.3% / -1.6%,
  /// dales3d_00017 (370k) -0.9% / +0.8%, ahn3_00717 (30k) -2.3% / +1.2%, ahn3_00303 (61k)
  /// -0.2% / +1.3%, but vaihingen_00000 (15k) +14% / +68%: small meshes may do better with 1.
  double areaWeighting = 0.5;
  /// Link condition: reject a collapse (a,b) unless the vertices adjacent to both a and b are
  /// exactly the third vertices of the faces containing edge ab; also reject joining two
  /// boundary vertices through an interior edge. A manifold input then stays manifold.
  bool preventNonManifold = true;
  /// Reject collapses that rotate the normal of any surviving incident face by more than this
  /// (degrees), which includes flipping it; also rejects faces that become zero-area. With it,
  /// a face may also never turn more than 90 degrees from the input triangle it descends from
  /// (faces are never created, only their corners move), so small turns cannot add up to a
  /// flip. Faces of zero area in the input have no normal and are exempt (so the collapses that
  /// remove them are allowed). <= 0 turns the check off (then faces may flip).
  double maxNormalDeviationDeg = 60;
  /// Reject collapses creating a triangle whose quality q = 4*sqrt(3)*area / (l0^2+l1^2+l2^2)
  /// (1 = equilateral, 0 = degenerate) is below this AND below the worst quality among the
  /// faces around the two endpoints before the collapse (so a collapse never makes its
  /// neighbourhood's worst triangle worse once below the limit, and slivers of the input can
  /// still be collapsed away). <= 0 turns it off.
  double minTriangleQuality = 0.05;
  /// Reject collapses after which the merged vertex would have more than this many faces
  /// (0: no limit). A guard against degenerate input rather than a quality bound: where many
  /// points sit at one position every collapse there costs 0, one vertex swallows them all and
  /// each collapse next to it re-checks its growing ring, in quadratic time (a 20k-face sphere
  /// with all its points at one place: 8 s without a limit, 0.25 s with 64). On the benchmark's
  /// Poisson meshes (10% and 3%) no collapse reaches 32 faces: the limit changes nothing there.
  int maxValence = 64;
  /// Add, for every boundary edge, the quadric of the plane through the edge perpendicular to
  /// its face, weighted by boundaryWeight times the squared edge length (an area, like the face
  /// weights), so boundaries stay in place.
  bool boundaryConstraints = true;
  double boundaryWeight = 1000;
  /// true: boundary vertices of the input are locked.
  bool lockBoundary = false;
  /// true: a mesh component never degenerates. Rejects a collapse (a,b) when the merged vertex
  /// would be left with no face (a component vanishes), when a and b are both interior and the
  /// merged vertex would keep fewer than 3 faces (a tetrahedron folding into a double-sided
  /// sheet), or when the edge is a boundary edge whose opposite vertex has no other face (a
  /// triangular boundary loop would close). Together with preventNonManifold (both default), on
  /// an edge-manifold input this keeps the number of components, the number of boundary loops
  /// and the Euler characteristic of every component (hence the genus): no hole is opened or
  /// closed. It does not prevent geometric self-intersections.
  bool preserveTopology = true;

  /// Parallel phase: the vertices (in a Morton order) are cut into this many fixed ranges; the
  /// vertices of faces spanning two ranges are frozen and every range is decimated
  /// independently (own queue, same rules) to 90% of its share of the reduction, in parallel;
  /// the live records are then compacted (in order), and a second parallel round with the
  /// ranges of the compacted order shifted by half a range (so the first borders are inside)
  /// does the pairs cheaper than a global cost threshold; a global serial greedy pass then
  /// finishes (borders included). -1: automatic (1 below 200000 faces, else the
  /// smallest power of two >= 8 giving at most 50000 faces a range: 8 up to 400k faces, 16 for
  /// the 412k-face and 32 for the 1.485M-face Poisson mesh); 1: purely serial global greedy. The result depends on
  /// this value, never on the thread count. Ignored (1) when virtualPairDistance > 0.
  int partitions = -1;
  /// Worker threads for the initial quadric/cost computation and the parallel phase
  /// (0: um::defaultThreadCount()). The output is bit-identical for any value.
  int threads = 0;
  /// Called with a fraction in [0,1], from the calling thread only (not during the parallel
  /// phase, so an abort takes effect after it); returning false aborts (decimate throws
  /// um::Aborted).
  ProgressCallback progress;
};

/// Result of decimate().
struct DecimateResult
{
  /// Clean output: only used points, in increasing order of the input index they descend from
  /// (the survivor of their collapses); no face with repeated indices, no unused point. Faces
  /// are in a spatial (Morton) order, not in input order.
  TriangleMesh mesh;
  /// For carrying point data: output vertex i is the interpolation of input vertices
  /// sourceA[i] and sourceB[i] with weight sourceT[i] (0 -> A, 1 -> B). An output vertex that
  /// kept an input position exactly has sourceA == sourceB and sourceT == 0. Otherwise A and B are
  /// input vertices representing the two endpoints of the last collapse that moved it and T is
  /// the position of the new point projected onto the segment between them (clamped to [0,1]).
  std::vector<std::int32_t> sourceA, sourceB;
  std::vector<float> sourceT;

  std::size_t collapses = 0;
  /// The mean QEM vertex cost of eq. 4.5 of the INPUT, see decimate().
  double meanVertexCost = 0;
  /// The penalty added by FeaturePenalty::Additive at the end of the decimation:
  /// penaltyScale * meanVertexCost with PenaltyReference::Input, the final (largest) value of
  /// the running penalty with PenaltyReference::Current; 0 for the other modes.
  double additivePenalty = 0;
  /// Collapses rejected by the safety checks, by reason (a rejected pair is retried after its
  /// neighbourhood changes or in a refresh pass, so the same pair may count more than once).
  std::size_t rejectedLink = 0;     ///< preventNonManifold
  std::size_t rejectedTopology = 0; ///< preserveTopology, or a locked vertex would vanish
  std::size_t rejectedNormal = 0;   ///< maxNormalDeviationDeg
  std::size_t rejectedQuality = 0;  ///< minTriangleQuality
  std::size_t rejectedValence = 0;  ///< maxValence
  /// True when the queue ran out (or maxError stopped it) before the face target was reached.
  bool targetNotReached = false;
  /// Number of refresh passes (all costs recomputed after the queue ran dry with blocked pairs).
  int refreshPasses = 0;
  /// Virtual pairs: candidate pairs found on the input, and contractions of a pair that was not
  /// an edge when it was contracted (both 0 when virtualPairDistance is 0).
  std::size_t virtualPairs = 0;
  std::size_t virtualCollapses = 0;
};

/// Decimates a triangle mesh by quadric edge collapses (Garland & Heckbert 1997) with the feature
/// penalty of the thesis (eq. 4.5).
///
/// Quadrics: each face contributes the quadric of its plane (weighted by a blend of its area
/// and the mean face area, see areaWeighting) to its three vertices; boundary constraint planes are added (see
/// DecimateOptions). A pair (v1,v2) (a mesh edge or a virtual pair) has Q = Q1 + Q2; its placement minimises
/// v^T Q v by solving the 3x3 system; if that is ill-conditioned (or the solution lies farther
/// than 4 edge lengths from the edge), the minimum along the segment v1-v2 is used instead. An
/// endpoint is preferred over the optimum when its cost is no higher (within 1e-12 relative), so
/// vertices in flat regions and on straight creases keep input positions exactly.
/// Locked endpoints / featureSnap fix the placement, see DecimateOptions.
///
/// Mean vertex cost (eq. 4.5, "mean of v^T Q_v v over the n vertices"): taken literally that is
/// 0, since every plane of Q_v passes through v. It is defined here as the mean, over all
/// vertices having at least one collapsible incident edge, of the cheapest unpenalised collapse
/// cost of their incident edges (with the placement that would be used, float precision),
/// computed once on the input: the cost of removing the vertex by its cheapest collapse, the
/// natural per-vertex QEM cost, on the same scale as the pair costs it is added to. The queue
/// key of a penalised pair is cost + Penalty (Additive) or cost * featureWeight (Multiplicative).
///
/// Additive penalty reference (DecimateOptions::penaltyReference):
/// - Input (thesis-literal): Penalty = penaltyScale * meanVertexCost, constant. Quadric costs
///   grow by orders of magnitude during a decimation (about 500x on a sphere at 10%), so this
///   penalty soon stops mattering: it only protects features during the first collapses.
/// - Current (default): Penalty follows M(t) = max over s <= t of penaltyScale * C(s), where C
///   is an exponential moving average, with weight alpha = 1/16 per collapse, of the raw
///   (unpenalised) cost of the unpenalised collapses performed, starting at C(0) =
///   meanVertexCost, in steps: whenever penaltyScale * C passes Penalty, Penalty becomes 1.25
///   times it, so M <= Penalty <= 1.25 M. So the penalty never falls below the Input one and
///   never decreases (it ratchets up with the noise of the recent collapse costs; alpha 1/16
///   was chosen over 1/64 and 1/256, which lag the growing costs too much to protect anything
///   on the test sphere). The steps keep the re-keying below cheap: following M exactly made
///   every penalised key stale after every collapse (1.9M re-keys for 17k checks on the
///   412k-face Poisson mesh at 10%, 0.12M with the steps; that decimation 2.6x faster; counted
///   again with the IsFeature mask of vtkStructureTensorFeatures: 73k in the serial pass, 0.3M
///   with the lanes of the parallel phase). Penalised collapses do not feed C (when every vertex is
///   a feature, Current equals Input). Heap keys of penalised pairs made with an earlier Penalty
///   are lower bounds of their current key; when such a pair reaches the top and its key with the
///   current Penalty is larger, the vertex is re-keyed and the queue is popped again instead of
///   collapsing (at most once per vertex between two collapses): a feature vertex (all of whose
///   pairs are penalised, so all its keys moved alike) keeps its pair and takes the new key; any
///   other vertex has its cheapest pair recomputed, since an unpenalised pair may now be cheaper.
///   Unpenalised pairs are never re-keyed, so without a feature mask (or with Input,
///   Multiplicative, Lock) the decimation is unchanged. In the parallel phase every partition
///   tracks its own C and Penalty; the serial pass continues from the maximum over the partitions
///   (hence deterministic, independent of the threads).
///   Measured on a UV sphere (vtkSphereSource 80x80, 12480 faces, half of the vertices marked
///   by x > 0) at 10%: marked/unmarked output vertices 385/241 at penaltyScale 1, 571/55 at 2
///   (Input: 306/320 at 1, 307/319 at 10; Multiplicative x10 about 2x; Lock cannot reach the
///   target). The protection is steep in penaltyScale because a collapse cost grows like the
///   6th power of the local edge length on a smooth surface: a marked pair is chosen when
///   raw + Penalty <= the unpenalised cost now, so scale 1 only protects when the costs grow
///   fast, scale >= 2 protects strongly. DecimateResult::additivePenalty is the final Penalty.
///
/// Queue: an indexed 4-ary heap holding, for every vertex, its cheapest incident pair, keyed by
/// (key as float, vertex index) so ties break deterministically. The unpenalised cost of every
/// face edge is cached (as float) in the face; after a collapse only the pairs of the merged
/// vertex are re-evaluated (about 7), its neighbours take the new pair when it is cheaper or
/// re-scan their cached edges. The safety checks run when a pair reaches the top; a rejected pair
/// is blocked (cached cost = inf) until a collapse next to it refreshes it, and when the queue
/// runs dry with blocked pairs all costs are recomputed and decimation resumes (at most 8 such
/// refresh passes, only while they make progress).
/// Stops at the face target (faces <= target; at most one face below it), at maxError, or when
/// no valid collapse remains (DecimateResult::targetNotReached).
///
/// Virtual pairs (DecimateOptions::virtualPairDistance = t > 0; GH 1997, thesis Algorithm 1
/// line 3): the candidates are all pairs of (referenced) input vertices with ||v1-v2|| < t that
/// share no edge, except pairs of two locked vertices (they never merge), found once with a
/// kd-tree, deterministically (independent of the thread count). Each pair is stored as two
/// 16-byte directed entries in flat arrays (a linked list per vertex, no per-vertex container);
/// their number is capped at 16 pairs per vertex on average, i.e. at most 512 bytes per vertex
/// on top of the figure under "Memory" (beyond the cap um::Error asks for a smaller t). A
/// vertex's queue entry is its cheapest pair, edge or virtual. A virtual pair is contracted like
/// an edge: the normal-deviation and quality checks (when on) test every face of both vertices
/// (none is removed), a feature endpoint adds the penalty once, a locked endpoint fixes the
/// placement. After a contraction the survivor inherits the virtual pairs of both endpoints;
/// pairs that became edges, pairs of the survivor with itself and duplicates are dropped; a pair
/// whose vertices moved farther apart than t stays a candidate (the pair set is fixed, as in GH;
/// its cost grows with the distance). The link condition and the topology check cannot allow a
/// join, so both must be off (um::Error otherwise): the output may then be non-manifold, have
/// duplicate faces or fewer components, and is only as good as a mesh without those safeguards.
/// The parallel phase is skipped (partitions treated as 1: one global serial greedy order).
/// meanVertexCost is taken over the edges only (it does not depend on t).
/// With t = 0 none of this runs: the output is that of the edge-only decimation.
///
/// Parallel phase (DecimateOptions::partitions, automatic on large inputs): fixed spatial
/// partitions are first decimated independently with frozen borders, to 90% of their share of
/// the reduction. The live vertex and face records (about a fifth) are then moved to the front
/// in their order (index comparisons, so all tie-breaks, are unchanged; the corner lists are
/// rebuilt; the freed memory is returned), so that round 2 and the serial pass read dense
/// records: on the 1.485M-face mesh at 10% this took the parallel phase + serial pass from
/// 1.09 to 0.93 s. Round 2 cuts the compacted order into ranges shifted by half a range and
/// lets every lane do only the pairs keyed below tau, the key of rank (collapses still needed)
/// among the cheapest pairs of all vertices, and at most its share: pairs the global order would take soon anyway, so no share is imposed on
/// a range (a fixed 90% share there made a 1% sphere 7.7% off its radius). The global serial
/// greedy pass then finishes. Round 1 departs from a strict global cheapest-first order (each
/// partition removes its share whatever its costs); measured on the 1.485M-face Poisson mesh
/// (32 ranges) the mean distance is 0.2% above the purely serial order's at 10% of the faces,
/// 0.04% at 3%. Round 2 cut the serial pass from 76,493 to
/// 47,148 pops there at 10% with the mean distance unchanged (0.002950% -> 0.002949% of the
/// diagonal; 3%: 0.005729% -> 0.005725%). A third and fourth round after the compaction did
/// not pay (0.94 and 0.98 s against 0.93 s).
///
/// Determinism: the quadrics and initial costs are computed in parallel with per-index results
/// (and chunk-ordered sums), the partitions do not depend on the thread count and each is
/// processed by one thread. The output is bit-identical for any thread count.
///
/// @param input   triangle mesh; need not be manifold (non-manifold edges are never boundary
///                edges and the link condition rejects most collapses touching them)
/// @param options see DecimateOptions
/// @return the decimated mesh and the point-data mapping
/// @throws um::Error on empty input (no point, no triangle, or only faces with a repeated
///         index), out-of-range indices, NaN/Inf coordinates, a mesh spanning more than 1e9
///         units (its costs would overflow the float queue keys), masks of the wrong size,
///         targetReduction outside [0,1), non-finite weights, a non-finite virtualPairDistance,
///         virtualPairDistance > 0 with preventNonManifold or preserveTopology on, more virtual
///         pairs than the memory cap; um::Aborted when the progress callback asks to stop.
///         Faces with a repeated index are ignored; unreferenced points are dropped.
///
/// Memory: about 124 bytes per input face at peak, 112 with the rvalue overload (measured on the
/// 1.485M-face Poisson mesh; 128-byte vertex records with the quadric,
/// 40-byte face records with corner links, edge costs and the ancestor normal, heap, point-data
/// sources) on top of the input and output meshes; no per-vertex containers. The rvalue
/// overload frees the input triangles once the topology is built. On Linux the big arrays ask
/// for transparent huge pages (madvise). Virtual pairs add 32 bytes per candidate pair (at most
/// 512 per vertex, see above) and, while they are searched, a copy of the positions and a
/// kd-tree (about 30 bytes per vertex) and 8 bytes per pair.
///
/// \bug The normal and quality checks are local: they do not prevent self-intersections between
///      distant parts. Virtual pairs need the link condition and the topology check off, so
///      with them the output is not guaranteed manifold; their candidate set is fixed on the
///      input (no new pair appears as vertices move closer) and capped in number.
///      Queue keys are floats, so pairs whose keys differ by less than float precision are
///      ordered by vertex index. The link condition rejects most collapses next to a
///      non-manifold edge, so such regions are decimated little. The parallel phase makes the
///      result depend on DecimateOptions::partitions (never on threads). The safety checks cost
///      some mean distance (on the 1.485M Poisson mesh at 10%, 0.1% with quality 0.02 and
///      normal 90 instead of the defaults); with the default area weighting it is still below
///      vtkQuadricDecimation's (0.3% at 10% and 1.0% at 3% of the faces on the 1.485M mesh,
///      6% and 7% on the 412k one), which creates non-manifold edges and flips.
///      A tiny triangle inside a fan of slivers at the precision of the input coordinates can
///      survive: on the 1.485M Poisson mesh one of 1.2e-8 m2 (edges 0.1-0.26 mm, one float step
///      of its coordinates) is kept at 10% and at 3%, since each collapse of its edges would make
///      the worst sliver around it worse (quality) or turn one over (normal check).
DecimateResult decimate(const TriangleMesh& input, const DecimateOptions& options);

/// Same as above, for a caller that no longer needs its mesh: the input's triangle list is freed
/// as soon as the working topology is built (12 bytes per input face off the peak); its points
/// are read until the end. Afterwards `input` holds its points and no triangles.
DecimateResult decimate(TriangleMesh&& input, const DecimateOptions& options);
} // namespace um
