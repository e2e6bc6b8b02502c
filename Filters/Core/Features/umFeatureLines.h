// Feature lines of a triangle mesh: the feature vertices of the structure-tensor detector
// (umStructureTensorFeatures.h) chained along mesh edges into thin polylines that follow the
// creases, with their corners. Plain C++17 + Eigen, no VTK (the VTK adapter is the second
// output port of vtkStructureTensorFeatures).
//
// Why: the detector marks points, in bands a few vertices wide; a decimator that lets crease
// vertices slide along their crease needs the crease itself, one edge wide, and the points where
// it must not slide (corners).
//
// Method (h = spacing, the mean mesh edge length unless given; r = creaseScale * h):
//  1. Crease angle at scale. On Poisson meshes a crease is rounded over a few edges, so the
//     dihedral angle of one edge says little. For each vertex v of the mask grown by maskDilation
//     rings the area-weighted normal tensor T = sum_f A_f n_f n_f^T / sum_f A_f of the faces met by
//     a breadth-first walk over the mesh from v that stays within distance r of v (so a thin wall's
//     other side is not reached) is decomposed, mu0 <= mu1 <= mu2; its eigenvector of mu0 is the
//     crease direction t_v (for a crease-like tensor). The faces are split by the plane through
//     v spanned by t_v and their mean normal (faces whose centroid lies within h/4 of the plane
//     left out: the rounded band itself) and theta_v is the angle between the area-weighted mean
//     normals of the two sides. It is largest on the ridge of the band (the split falls on the
//     crease) and falls off to each side; noise averages out in the means (the spread of the
//     normals itself, e.g. 2 atan(sqrt(mu1/mu2)), would read noise as a crease).
//  2. Candidates S: the mask grown by maskDilation rings, and theta_v >= creaseAngle, or
//     theta_v >= weakCreaseFactor * creaseAngle when connected to such vertices (hysteresis).
//  3. Thinning: ordered homotopic thinning of S on the mesh (weakest theta first): a vertex of S
//     is removed when it lies on the border of S, has at least two S neighbours and its S
//     neighbours are connected through the edges of its link (so removing it changes neither
//     the connectivity nor the ends of S). What is left is one vertex wide and follows the
//     ridge (the vertices of largest theta) of every band.
//  4. Line graph: the mesh edges between remaining vertices, except edges whose direction is
//     more than maxDirectionDeviation away from the crease direction t of both of their ends (a
//     vertex whose tensor is not crease-like, mu0 > 0.25 mu1 and > 0.03 mu2, accepts every
//     direction); of a face whose three edges all remain, the vertex of lowest theta loses the
//     longer of its two edges (the line takes the direct edge; the stub goes in step 5).
//  4b. Gaps: from each line end a walk over the mesh (within gapLength, not through lines)
//     looks for a vertex of another piece ahead of the end (within 45 degrees of the line's
//     direction) whose crease direction t agrees (within 45 degrees); the path to the first one
//     found is added to the lines.
//  5. Clean-up: branches that end freely within spurLength of a junction are cut (repeated
//     until none is left), then connected pieces shorter than minLineLength (in h) or with fewer
//     than minLineEdges edges are dropped (specks, stubs).
//  6. Corners: line ends, junctions (three or more line edges), vertices where the line turns by
//     at least cornerAngle measured between the chords to the points cornerScale * h before and
//     after (only where both arms have that length; sharpest first, none within cornerScale * h
//     of another), and, when useDetectorCorners, the middle vertex of each run of the detector's
//     Corner vertices along a line whose normals also spread in three directions.
//  7. Polylines: the line graph cut at corners; a loop without corner is one closed polyline.
//
// Pseudocode:
//   h = spacing or mean edge length; M = dilate(mask != 0, maskDilation rings)
//   for v in M (parallel): theta[v], t[v] = twoSidedCreaseAngle(walk(v, creaseScale*h))
//   S = hysteresis(theta >= creaseAngle, theta >= weakCreaseFactor*creaseAngle) within M
//   heap = S by (theta, id); while heap: v = pop; if removable(v): S -= v, push S-neighbours
//   G = mesh edges inside S following t; in full triangles cut the weakest vertex's longer edge
//   for each end of G: add the mesh path to another piece ahead within gapLength*h
//   cut spurs < spurLength*h; drop pieces < minLineLength*h or < minLineEdges edges
//   corners = ends + junctions + sharp turns (+ detector corners); lines = G cut at corners
//
// Cost: O(V + F) memory (vertex-to-face table, per-vertex angle, direction and flags, and
// 4 bytes per vertex and face of visit marks per worker thread); time
// dominated by step 1, ~ (r/h)^2 faces per candidate vertex, parallel over vertices. Steps 3-7
// are sequential over the (few) candidate vertices. The result is identical whatever the thread
// count.
#pragma once

#include "umTypes.h"

#include <array>
#include <cstdint>
#include <vector>

namespace um
{
struct FeatureLineOptions
{
  /// Spacing h in input units, the length unit of the scales below; 0: the mean edge length.
  double spacing = 0;
  /// Radius of the neighbourhood of the crease angle, in h. Two spacings see past the rounding
  /// of a Poisson crease (1-2 edges) while a window reveal of three spacings still stands out.
  double creaseScale = 2.0;
  /// Smallest crease angle (degrees, between the normals of the two sides, measured at
  /// creaseScale) of a line vertex. 25 keeps a 15-degree-pitch roof ridge (30 degrees) and
  /// rejects the faceting of Poisson meshes and noise of a few percent of h.
  double creaseAngle = 25.0;
  /// Hysteresis: a vertex with a crease angle of at least weakCreaseFactor * creaseAngle is a
  /// candidate too when it is connected to one above creaseAngle through other candidates, so a
  /// crease that weakens for a few vertices is not cut (1: no hysteresis).
  double weakCreaseFactor = 0.6;
  /// The feature mask is grown by this many rings of mesh neighbours before step 1: the
  /// detector's bands have gaps of a vertex or two (0: the mask as given).
  int maskDilation = 1;
  /// A line edge may deviate from the crease direction of one of its ends by at most this
  /// (degrees). Lenient because crease edges of a marching-cubes mesh zigzag by up to 45 degrees.
  double maxDirectionDeviation = 60.0;
  /// Gaps up to this (in h) between a line end and another line ahead of it running the same
  /// way (both within 45 degrees) are bridged by the shortest mesh path; 0: no bridging.
  double gapLength = 4.0;
  /// Free branches shorter than this (in h) hanging off a junction are cut (the thinning of a
  /// band leaves such stubs where its outline bulges).
  double spurLength = 8.0;
  /// Connected pieces shorter than this (in h, summed edge length) are dropped.
  double minLineLength = 6.0;
  /// Connected pieces with fewer edges are dropped.
  int minLineEdges = 3;
  /// A line vertex where the line turns by at least this (degrees) is a corner. 60: a building
  /// corner turns by ~90 degrees, the zigzag of a Poisson crease over 3 h by up to ~45.
  double cornerAngle = 60.0;
  /// Arm length (in h) on each side of a vertex over which its turn angle is measured; also the
  /// smallest distance along a line between two turn corners.
  double cornerScale = 3.0;
  /// Mark the middle vertex of each run of detector Corner vertices (mask value um::Corner)
  /// along a line as a corner too, where the normals around it also spread in three directions
  /// (mu0 > 0.25 mu1): under noise the detector calls many crease points corners.
  bool useDetectorCorners = true;
  int threads = 0; ///< 0: um::defaultThreadCount() / hardware
  ProgressCallback progress;
};

struct FeatureLineResult
{
  /// The line edges: mesh edges (both point ids index the input points), each once, grouped by
  /// line and in line order (edges[k][1] == edges[k+1][0] within a line).
  std::vector<std::array<std::int32_t, 2>> edges;
  /// Line id of every edge (index into `lines`).
  std::vector<std::int32_t> edgeLine;
  /// Per input point: 1 at line ends, junctions, sharp turns and kept detector corners.
  std::vector<std::uint8_t> isCorner;
  /// Polylines as ordered point ids, from corner to corner; a closed line repeats its first id
  /// at the end. lines[i] has the edges of edgeLine == i, in order.
  std::vector<std::vector<std::int32_t>> lines;
  /// Per input point: crease angle at scale (degrees, step 1) where it was computed (the mask
  /// grown by maskDilation rings; every point for an empty mask), 0 elsewhere.
  std::vector<float> creaseAngle;
  double spacing = 0;                ///< h used, input unit
  std::size_t candidateVertices = 0; ///< |S| before thinning
};

/// Chains feature vertices along mesh edges into thin crease lines (see the method above).
///
/// @param points      mesh vertices
/// @param triangles   triangles indexing `points` (any orientation; non-manifold edges and
///                    open borders are tolerated)
/// @param featureMask per point: 0 = not a feature, any other value = feature; the value
///                    um::Corner (3) also marks the detector's corner class. Pass
///                    FeatureResult::featureClass (or an IsFeature 0/1 mask, then no detector
///                    corners). Empty: every vertex is a candidate (pure crease-angle lines).
/// @param options     see FeatureLineOptions
/// @return line edges, their line ids, corner mask, polylines, per-point crease angle
/// @throws um::Error  a mask of the wrong size, a triangle index out of range, a NaN/Inf
///                    coordinate, a negative or non-finite option
/// @throws um::Aborted when options.progress returns false
///
/// \bug On real Poisson meshes the lines are broken up at junctions, small zigzags (read as
///      turn corners) and roof clutter: on dales3d_00017 / ahn3_02533 (trimmed, depth 9) a line
///      between corners has 5 / 8 edges on average (Documentation/StructureTensorFeatures.md);
///      gaps longer than gapLength are not bridged. A crease
///      gentler than creaseAngle at creaseScale (a low-pitch ridge, a crease rounded over more
///      than ~creaseScale spacings) gives no line. Two creases closer than ~creaseScale
///      spacings (a shallow window reveal) blur into one band whose skeleton may run between
///      them. A closed loop without sharp turn (a round feature) gets no corner. A mesh border
///      is not a line by itself (the walk sees one side only; the decimator keeps borders on its
///      own), but a crease next to a border or a hole is.
FeatureLineResult extractFeatureLines(const std::vector<Vec3>& points,
  const std::vector<Tri>& triangles, const std::vector<std::uint8_t>& featureMask,
  const FeatureLineOptions& options = FeatureLineOptions());
} // namespace um
