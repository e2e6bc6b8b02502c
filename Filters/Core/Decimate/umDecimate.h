// Garland-Heckbert quadric edge-collapse decimation with a feature penalty (thesis eq. 4.5).
// VTK-free core of vtkFeaturePreservingDecimate: plain C++17 + Eigen.
#pragma once

#include "umTypes.h"

#include <array>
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
  Lock,
  /// Feature lines (DecimateOptions::featureEdges) are simplified as curves: a line vertex
  /// slides along its line and merges only with its neighbours on it, corners stay, every
  /// other vertex is plain QEM (no penalty; featureMask is not read).
  Lines
};

/// What the Additive penalty (FeaturePenalty::Additive) is proportional to.
enum class PenaltyReference
{
  /// Penalty(t) = penaltyScale * C(t), where C(t) tracks the cost of the collapses being
  /// performed now (see decimate(), "Current penalty reference"). Quadric costs grow by orders
  /// of magnitude during decimation, so this is what keeps protecting features at real budgets.
  Current,
  /// Thesis-literal eq. 4.5: penalty = penaltyScale * meanVertexCost of the INPUT, constant.
  /// Negligible at real budgets: the costs soon exceed it by orders of magnitude.
  Input
};

/// Cost and placement policy of a collapse (umDecimateCost.h).
enum class DecimateCost
{
  /// Garland-Heckbert 1997: quadrics of the input planes accumulated in the vertices.
  GarlandHeckbert,
  /// Lindstrom-Turk 1998 (memoryless): the cost of a pair from the CURRENT faces around its two
  /// ends (volume, boundary and shape terms), the placement by LT's ordered linear constraints
  /// (boundary preservation, volume preservation, volume + boundary optimisation, link
  /// centroid). After a collapse every pair at a neighbour of the survivor is re-costed.
  /// Serial: the parallel phase is off (partitions treated as 1). Queue keys, maxError and
  /// meanVertexCost-based penalties are in its units (length^6).
  LindstromTurk
};

/// Options of decimate(). Defaults are those of vtkFeaturePreservingDecimate.
struct DecimateOptions
{
  /// Cost policy. LindstromTurk: see DecimateCost; its weights below (CGAL's defaults).
  /// Default: LindstromTurk with the lazy update (ltTwoRing false), penalty Lines and free line
  /// ends, the combination with the best crease recall at a mean distance close to CGAL LT's
  /// (Documentation/FeaturePreservingDecimate.md, "Which mode"). GarlandHeckbert with Additive
  /// is the thesis' mode (the default until 20 December 2026).
  DecimateCost cost = DecimateCost::LindstromTurk;
  /// LindstromTurk: weight of the volume term (sum over the current faces around the pair of
  /// the squared volume of the tetrahedron the moved vertex makes with the face).
  double ltVolumeWeight = 0.5;
  /// LindstromTurk: weight of the boundary term (squared area swept by the boundary edges at
  /// the pair, times the squared edge length).
  double ltBoundaryWeight = 0.5;
  /// LindstromTurk: weight of the shape term (squared distances to the link vertices, times
  /// the edge length^4); 0 uses the link centroid only for what the constraints leave free.
  double ltShapeWeight = 0;
  /// LindstromTurk: true re-costs every pair at a neighbour of the survivor after a collapse
  /// (exact LT); false re-costs only the survivor's pairs and re-prices a pair lazily when it
  /// reaches the top of the queue (a pair whose cost fell stays too deep: an approximation,
  /// faster, parallel; the default).
  bool ltTwoRing = false;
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
  /// vertex when either endpoint was one. Default Lines (featureMask is then not read by the
  /// collapses, only by the final fit's fitFeatureWeight; with no featureEdges it is the plain
  /// cost, no penalty).
  FeaturePenalty penalty = FeaturePenalty::Lines;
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

  /// FeaturePenalty::Lines: the mesh edges on creases, as pairs of input point ids (either
  /// order; duplicates and pairs that are not mesh edges are ignored). A vertex with exactly two
  /// feature edges is a line vertex, one with another number a corner (line ends, junctions).
  /// Rules: every feature edge adds, for each face at it, the plane through the edge
  /// perpendicular to the face (weight featureEdgeWeight times its squared length, as the
  /// boundary planes); a line vertex merges only along one of its feature edges (the merged
  /// vertex on the segment between them) or takes a non-line neighbour onto its own position;
  /// corners never move nor disappear; two line vertices not joined by a feature edge never
  /// merge, and neither do two whose lines would fold (a shared feature neighbour); the
  /// survivor inherits the feature edges of the vertex removed. Ignored by the other modes.
  std::vector<std::array<std::int32_t, 2>> featureEdges;
  /// FeaturePenalty::Lines: weight of the feature edges' constraint planes (>= 0).
  double featureEdgeWeight = 10;
  /// FeaturePenalty::Lines: true: a line end (one feature edge) is a corner (locked). false
  /// (default): it is a line vertex that may merge into its neighbour on the line (the line
  /// shortens from its ends); only junctions (three or more feature edges) are corners.
  bool lockLineEnds = false;
  /// FeaturePenalty::Lines: true (default): when the queue runs dry above the face target
  /// with the line rules in force (locked corners, line vertices that may not leave their
  /// lines), the rules are dropped (DecimateResult::linesReleased) and the decimation goes on
  /// as FeaturePenalty::None to the target; the lines simplified so far stay as they are.
  /// false: it stops there (targetNotReached). Why: many feature edges at a small budget (every
  /// sharp edge of a Poisson mesh at 1%) lock more corners than the target has vertices.
  bool releaseBlockedLines = true;
  /// FeaturePenalty::Lines: > 0: before decimating, every line vertex (not the corners) moves
  /// to the closest point of the intersection of its crease's two side planes, fit (area
  /// weighted) from the faces whose centroids lie between 0.4 and 1 times this radius from it,
  /// in mean input edge lengths; a vertex stays where its side planes are less than 20 degrees
  /// apart, the move would exceed the radius or flip a face. 0 (default): the line vertices keep
  /// their input positions. Why: a Poisson reconstruction rounds a sharp edge over a band of a
  /// few edges, and the rules keep a line vertex on its line, so the output crease stays as far
  /// inside the rounding as the input's sharp edges (DecimateResult::lineVerticesMoved).
  /// \bug On the Poisson scans measured (Testing/Benchmarks/results/2026-12-20_crease_s11.md)
  /// most moves flip a face of the band and are refused, and the rest lower crease recall: the
  /// recall samples lie inside the rounding, not at its apex. Hence off by default.
  double lineApexRadius = 0;

  /// > 0: after the collapses, this many rounds of a fitting pass move the output vertices
  /// (connectivity fixed) to lower the squared distance from the input's points to the output
  /// surface (umDecimateFit.h, Hoppe et al. 1993's distance energy, point-to-plane Jacobi steps
  /// with a pull to the current position and a step cap). Locked vertices (lockedMask,
  /// lockBoundary, the tiled pipeline's seams) and line vertices (the lines are constraints) never
  /// move; a move that would turn a face more than maxNormalDeviationDeg or lower its quality below
  /// minTriangleQuality is refused; boundary vertices move like the others (the connectivity
  /// does not change, so no crack opens inside the mesh, and locked neighbours stay where they
  /// are). Default 3 everywhere (core, VTK filter, plugin, CLI, tiled pipeline, district
  /// tileset): it lowered the mean distance at every budget and scan measured
  /// (Documentation/FeaturePreservingDecimate.md, "Final fit"). 0: the vertices keep their
  /// collapse placements (the rule tests that check those placements set it). Counters:
  /// DecimateResult::fitMoved, fitRefused.
  /// \bug The fit sees the input's points, not its faces; line vertices keep their collapse
  /// placements (a 1-D fit of them to the input's line points and letting them follow the surface
  /// were measured: Testing/Benchmarks/results/2026-12-20_fit_lines.md), and it rounds creases a
  /// little.
  int fitIterations = 3;

  /// Weight (>= 0) in the final fit of an input point that featureMask marks, against 1 for the
  /// others: the output surface follows the feature vertices more closely, at some cost of mean
  /// distance elsewhere. Read in every penalty mode (with Lines, featureMask is read for this
  /// only); 1, or no featureMask: every point counts the same. Default 4: on the scans measured
  /// it lowered the feature-vertex error from 0.80-0.98x LT's to 0.72-0.92x for 0.7-2.1% of
  /// LT's mean (results/2026-12-20_fit_lines.md).
  double fitFeatureWeight = 4.0;

  /// > 0: the final fit also turns each output face toward the mean normal of the input points
  /// nearest it (umDecimateFit.h, FitOptions::normalWeight), with this weight against their
  /// distance term; input vertices whose faces turn more than 20 degrees from their normal (on a
  /// crease) give no normal. It sharpens creases (higher crease recall, lower normal deviation) at
  /// a cost of mean distance. Default 0.05: against fitFeatureWeight 4 alone, on the scans
  /// measured, +0.2 to +0.7 points of crest recall and 0.02-0.05 deg less normal deviation (at or
  /// below LT's at 5% and 3%) for 0-1.2% of LT's mean (results/2026-12-20_fit_lines.md; 0.1
  /// costs more mean than the 1.05x LT of issue 16 at 1%). 0: off (no input normals are kept).
  double fitNormalWeight = 0.05;

  /// Empty, or one entry per input point; non-zero = locked: never moves nor disappears. A pair
  /// with one locked endpoint collapses onto it; a pair of two locked vertices never collapses.
  /// A locked border keeps its edges: a collapse onto a locked boundary vertex that would join it
  /// to another locked vertex (lockedMask or lockBoundary) by a new edge is refused (counted in
  /// rejectedLink), so a border decimated apart from its copy on another mesh (the tiled
  /// pipeline's seams) welds to it without a third face on an edge.
  std::vector<std::uint8_t> lockedMask;

  /// > 0: Garland-Heckbert virtual pairs: every pair of input vertices closer than this
  /// (Euclidean distance, strictly) that shares no edge is also a candidate. Contracting one
  /// merges the two vertices (optimal placement of Q1+Q2, same cost, feature and lock rules as an
  /// edge) and removes no face: it joins separate parts, so the output may be non-manifold.
  /// Needs preventNonManifold = false, preserveTopology = false and a penalty other than Lines
  /// (the default) (um::Error otherwise), and
  /// turns the parallel phase off (partitions is treated as 1). See decimate(), "Virtual pairs".
  /// 0 (default): mesh edges only.
  double virtualPairDistance = 0;

  /// Weight of the quadric of each face plane, in [0,1]: areaWeighting * (face area) +
  /// (1 - areaWeighting) * (mean face area of the input). Costs are area * squared distance for
  /// any value. 1: pure area weighting (GH's choice: independent of the tessellation, but a
  /// small-area part such as a thin spike is cheap to remove whatever its height); 0: every face
  /// alike (costs follow the sampling density, which is what a mean over the input vertices
  /// measures). The blend of 0.5 beat both ends on the benchmark's Poisson meshes, not on every
  /// small mesh (figures: Documentation/FeaturePreservingDecimate.md, "Design notes").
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
  /// points sit at one position one vertex would swallow them all, in quadratic time. Building
  /// meshes do not reach it.
  int maxValence = 64;
  /// Add, for every boundary edge, the quadric of the plane through the edge perpendicular to
  /// its face, weighted by boundaryWeight times the squared edge length (an area, like the face
  /// weights; 1 is about 2.3 times an equilateral face on the edge), so boundaries stay in place
  /// without making every boundary vertex too dear to move: with 1000 the trimmed boundaries of
  /// airborne meshes kept their faces and the interior paid for the whole reduction (see
  /// Documentation/FeaturePreservingDecimate.md, "Boundary weight").
  bool boundaryConstraints = true;
  double boundaryWeight = 1;
  /// true: boundary vertices of the input are locked (and keep their edges, see lockedMask).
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
  /// true: when the link condition refuses a collapse (a,b) because a and b share a neighbour
  /// c with no face abc (the 3-edge loop a-b-c runs around a handle or a neck of the surface)
  /// and the loop does not separate its piece (a handle), the surface is cut along the loop
  /// (its three vertices get copies on one side) and both sides are closed with a triangle:
  /// the genus drops by one, every edge stays manifold, and the collapse is checked again.
  /// A loop that separates (a neck) is not cut: each cut would leave a closed piece that keeps
  /// 4 faces (a thin ring cut at every loop became 14 of them); such refusals are counted in
  /// DecimateResult::necksKept. Why: on Poisson meshes of buildings the handles of the
  /// reconstruction (dozens to hundreds) hold faces the small budgets need, and the target off
  /// at 1%. The output then has the copies as extra points at the positions of others (sharing
  /// their sources). At most input faces / 32 + 64 cuts a run; serial pass only (a pair refused
  /// in the parallel phase is cut when the serial pass meets it). Needs preventNonManifold
  /// (without it nothing is refused); ignored with virtual pairs. false (default): the
  /// topology is kept.
  bool cutHandles = false;

  /// Parallel phase: the vertices (in a Morton order) are cut into this many fixed ranges
  /// decimated independently with frozen borders (see decimate()). -1: automatic (1 below
  /// 200000 faces, else the smallest power of two >= 8 giving at most 50000 faces a range);
  /// 1: purely serial global greedy. The result depends on this value, never on the thread
  /// count. Ignored (1) when virtualPairDistance > 0.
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
  /// kept an input position exactly has sourceA == sourceB and sourceT == 0 (its position is
  /// then the input's unless the final fit moved it, DecimateOptions::fitIterations; locked
  /// vertices it never moves). Otherwise A and B are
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
  std::size_t rejectedLink = 0;     ///< preventNonManifold; a locked border kept (lockedMask)
  std::size_t rejectedTopology = 0; ///< preserveTopology, or a locked vertex would vanish
  std::size_t rejectedNormal = 0;   ///< maxNormalDeviationDeg
  std::size_t rejectedQuality = 0;  ///< minTriangleQuality
  std::size_t rejectedValence = 0;  ///< maxValence
  std::size_t rejectedLine = 0;     ///< FeaturePenalty::Lines rules
  /// DecimateOptions::cutHandles: loops cut (each adds 3 points and 2 faces).
  std::size_t handleCuts = 0;
  /// DecimateOptions::cutHandles: refusals at a loop that separates its piece (a neck), which
  /// is not cut (counted each time such a pair is refused).
  std::size_t necksKept = 0;
  /// FeaturePenalty::Lines: feature edges found in the mesh, line vertices and corners.
  std::size_t lineEdges = 0, lineVertices = 0, lineCorners = 0;
  /// Line vertices moved to their crease's apex (DecimateOptions::lineApexRadius).
  std::size_t lineVerticesMoved = 0;
  /// DecimateOptions::fitIterations: vertices moved in the last round, and moves refused (a
  /// face would flip or degenerate) over all rounds.
  std::size_t fitMoved = 0, fitRefused = 0;
  /// FeaturePenalty::Lines: the line rules were dropped to reach the face target
  /// (DecimateOptions::releaseBlockedLines).
  bool linesReleased = false;
  /// True when the queue ran out (or maxError stopped it) before the face target was reached.
  bool targetNotReached = false;
  /// Number of refresh passes (all costs recomputed after the queue ran dry with blocked pairs).
  int refreshPasses = 0;
  /// Virtual pairs: candidate pairs found on the input, and contractions of a pair that was not
  /// an edge when it was contracted (both 0 when virtualPairDistance is 0).
  std::size_t virtualPairs = 0;
  std::size_t virtualCollapses = 0;
};

/// Decimates a triangle mesh by quadric edge collapses (Garland & Heckbert 1997) with the
/// feature penalty of the thesis (eq. 4.5), keeping it manifold, unflipped and of the same
/// topology (each safeguard switchable, see DecimateOptions).
///
/// Why: plain QEM spends its budget evenly on error; facades and roofs need their marked
/// feature vertices kept, and a decimator that may not break the mesh it is given.
///
/// Algorithm:
///   Q_v = sum over faces at v of w_f * plane_f plane_f^T  (+ boundary constraint planes)
///   for every edge (a,b): (cost, p) = PairCost::pairCost(a, b)   (umDecimateCost.h)
///     p: locked or snapped feature end, else argmin v^T (Q_a+Q_b) v (3x3 solve, or the best
///        point of the segment, or an endpoint when it is no worse)
///     key = cost, + Penalty if an end is a feature vertex (Additive), * featureWeight (Mult.)
///   heap of vertices by their cheapest pair (key, vertex id)
///   [large inputs: spatial partitions first decimated in parallel, frozen borders]
///   while faces > target:
///     (u,w) = pop; if its key is stale (Penalty grew): re-key, continue
///     if not legal(u, w, p): block (u,w), recompute u and w, continue   (check())
///     collapse w into u at p; Q_u += Q_w; re-evaluate the pairs of u; update the neighbours
///   when the heap runs dry with blocked pairs: recompute all costs (at most 8 passes)
///
/// Feature lines (FeaturePenalty::Lines): the feature edges are marked in the faces; their
/// constraint planes join the quadrics; a pair of two line vertices is legal only along a
/// feature edge (cost inf otherwise) and placed on its segment; a line vertex takes a non-line
/// neighbour onto its own position; corners are locked; a collapse carries the feature edges of
/// the vertex removed to the survivor (the faces are relabelled, edges merged by a dying face
/// are OR-ed).
///
/// Mean vertex cost (eq. 4.5, "mean of v^T Q_v v"; literally 0, since every plane of Q_v passes
/// through v): here the mean over the vertices of the cost of their cheapest collapse on the
/// input (float precision), on the scale of the pair costs it is added to.
///
/// Additive penalty (DecimateOptions::penaltyReference): Input keeps it at
/// penaltyScale * meanVertexCost; Current (default) ratchets it up in steps of 1.25 with an
/// exponential moving average (alpha 1/16) of the costs of the unpenalised collapses done, so it
/// follows the costs as they grow. Stale penalised keys are lower bounds, re-keyed lazily when
/// they reach the top. Unpenalised pairs are never re-keyed: without a feature mask none of
/// this runs.
///
/// Virtual pairs (virtualPairDistance = t > 0, GH 1997): all pairs of input vertices closer than
/// t that share no edge are candidates too (found once with a kd-tree, at most 16 per vertex on
/// average), contracted like edges; the survivor inherits both sets. Serial only.
///
/// Parallel phase (partitions): ranges of the Morton order decimated independently to 90% of
/// their share, the live records compacted, a second round on ranges shifted by half a range
/// taking only the pairs keyed below the global threshold, then the global serial pass.
///
/// Determinism: per-index results and chunk-ordered sums; the output is bit-identical for any
/// thread count. Memory: about 124 bytes per input face at peak (112 with the rvalue overload)
/// on top of the input and output; virtual pairs add 32 bytes per candidate pair.
/// The measurements behind these choices: Documentation/FeaturePreservingDecimate.md,
/// "Design notes and measurements".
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
/// \bug DecimateCost::LindstromTurk with ltTwoRing (exact) is serial and 10-20x GH's time;
///      with ltTwoRing false a pair whose cost fell after a collapse next to it keeps its older,
///      higher key until something re-costs it. Virtual pairs keep the LT cost of their last
///      evaluation at either end (not re-costed around a collapse).
/// \bug The normal and quality checks are local: distant parts may still self-intersect.
/// \bug Virtual pairs need the link condition and the topology check off: the output is then
///      not guaranteed manifold; their candidate set is fixed on the input and capped.
/// \bug Queue keys are floats: pairs whose keys differ by less than float precision are ordered
///      by vertex index.
/// \bug Regions next to a non-manifold edge are decimated little (the link condition).
/// \bug The result depends on DecimateOptions::partitions (never on threads); round 1 departs
///      from a strict global cheapest-first order (0.2% more mean distance on the 1.485M mesh).
/// \bug FeaturePenalty::Lines: a line vertex moves along the chord of its two neighbours, so
///      a curved crease becomes a polyline of its own vertices' chords (the constraint planes
///      price the deviation); lines do not combine with virtual pairs (um::Error).
/// \bug A tiny triangle inside a fan of slivers at the precision of the coordinates can survive
///      (each collapse of its edges would make a sliver worse or turn one over).
DecimateResult decimate(const TriangleMesh& input, const DecimateOptions& options);

/// Same as above, for a caller that no longer needs its mesh: the input's triangle list is freed
/// as soon as the working topology is built (12 bytes per input face off the peak); its points
/// are read until the end. Afterwards `input` holds its points and no triangles.
DecimateResult decimate(TriangleMesh&& input, const DecimateOptions& options);
} // namespace um
