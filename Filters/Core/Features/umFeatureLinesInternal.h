// Internal to the feature-line extraction (umFeatureLines.h): the mesh adjacency, the per-vertex
// crease field and the line graph that the steps of the method hand on to each other, and the
// step functions, one file per step group. Not installed, not an interface: the contract is
// extractFeatureLines().
#pragma once

#include "umFeatureLines.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace um::detail::featurelines
{
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::uint8_t kDetectorCorner = 3; // um::Corner of umStructureTensorFeatures.h

/// Vertex -> incident faces (faces with a repeated index are left out), in face order.
struct VertexFaces
{
  std::vector<std::int64_t> offset;
  std::vector<std::int32_t> faces;
  std::size_t size(std::int32_t v) const { return std::size_t(offset[v + 1] - offset[v]); }
  const std::int32_t* begin(std::int32_t v) const { return faces.data() + offset[v]; }
  const std::int32_t* end(std::int32_t v) const { return faces.data() + offset[v + 1]; }
};

/// A triangle with a repeated index: no normal, no face of the adjacency.
inline bool degenerate(const Tri& t)
{
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

/// Vertex -> incident faces of `tris` for `nv` points (umFeatureLinesCrease.cxx).
VertexFaces buildVertexFaces(std::size_t nv, const std::vector<Tri>& tris);

/// Sorted distinct neighbours of v (inline: called per vertex in steps 2, 3, 4 and 4b).
inline void neighbours(std::int32_t v, const VertexFaces& vf, const std::vector<Tri>& tris,
  std::vector<std::int32_t>& out)
{
  out.clear();
  for (const std::int32_t* f = vf.begin(v); f != vf.end(v); ++f)
  {
    for (std::int32_t w : tris[*f])
    {
      if (w != v)
      {
        out.push_back(w);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

/// The line graph: edges between kept vertices, with per-vertex incidence lists.
struct LineGraph
{
  std::vector<std::array<std::int32_t, 2>> edge;
  std::vector<std::uint8_t> alive;
  std::vector<std::int32_t> nodeOf;                ///< per input point, -1 if not a node
  std::vector<std::int32_t> vertexOf;              ///< per node
  std::vector<std::vector<std::int32_t>> incident; ///< per node: edge ids

  int degree(std::int32_t node) const
  {
    int d = 0;
    for (std::int32_t e : incident[node])
    {
      d += alive[e] ? 1 : 0;
    }
    return d;
  }
  std::int32_t other(std::int32_t e, std::int32_t vertex) const
  {
    return edge[e][0] == vertex ? edge[e][1] : edge[e][0];
  }
  /// The alive edge of a degree-2 node other than `from`.
  std::int32_t nextEdge(std::int32_t node, std::int32_t from) const
  {
    for (std::int32_t e : incident[node])
    {
      if (alive[e] && e != from)
      {
        return e;
      }
    }
    return -1;
  }
};

inline double edgeLength(const std::vector<Vec3>& pts, const std::array<std::int32_t, 2>& e)
{
  return (pts[e[1]] - pts[e[0]]).norm();
}

/// Step 1's per-vertex output, read by all later steps.
struct CreaseField
{
  /// The feature mask grown by maskDilation rings; empty: every vertex is masked.
  std::vector<std::uint8_t> grown;
  /// The masked vertices, in id order (the order every later step visits them in).
  std::vector<std::int32_t> todo;
  /// Crease direction t (eigenvector of the smallest eigenvalue of the normal tensor).
  std::vector<std::array<float, 3>> direction;
  /// 1 where the normal tensor is not crease-like (mu0 > 0.25 mu1 and > 0.03 mu2): such a
  /// vertex accepts line edges in any direction.
  std::vector<std::uint8_t> cornerLike;
  bool masked(std::size_t v) const { return grown.empty() || grown[v] != 0; }
};

/// Step 1 (umFeatureLinesCrease.cxx): grows the mask and computes the crease angle at scale
/// (into result.creaseAngle), direction and corner-likeness of every masked vertex, in parallel.
/// @param normalArea  per face: its normal times its area (zero for degenerate faces)
/// @param h           the spacing in use
/// @throws um::Aborted when options.progress returns false (reports 0.1 .. 0.8)
CreaseField computeCreaseField(const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
  const VertexFaces& vf, const std::vector<Vec3>& normalArea,
  const std::vector<std::uint8_t>& featureMask, const FeatureLineOptions& options, double h,
  FeatureLineResult& result);

/// Step 2 (umFeatureLinesThinning.cxx): the candidate set S with hysteresis; counts it into
/// result.candidateVertices. @return per point: 1 in S
std::vector<std::uint8_t> selectCandidates(const CreaseField& field, const VertexFaces& vf,
  const std::vector<Tri>& triangles, const FeatureLineOptions& options, FeatureLineResult& result);

/// Step 3 (umFeatureLinesThinning.cxx): ordered homotopic thinning of S in place.
void thinCandidates(std::vector<std::uint8_t>& inS, const CreaseField& field, const VertexFaces& vf,
  const std::vector<Tri>& triangles, const FeatureLineResult& result);

/// Step 4 (umFeatureLinesGraph.cxx): mesh edges of thinned S that follow the crease direction,
/// minus one edge of every full triangle.
LineGraph buildLineGraph(const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
  const VertexFaces& vf, const std::vector<std::uint8_t>& inS, const CreaseField& field,
  const FeatureLineOptions& options, const FeatureLineResult& result);

/// Step 4b (umFeatureLinesGraph.cxx): adds mesh paths across gaps between aligned pieces.
void bridgeGaps(LineGraph& g, const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
  const VertexFaces& vf, const CreaseField& field, const FeatureLineOptions& options, double h);

/// Step 5a (umFeatureLinesCleanup.cxx): cuts free branches shorter than spurLength off
/// junctions, shortest first, until none is left.
void cutSpurs(
  LineGraph& g, const std::vector<Vec3>& points, const FeatureLineOptions& options, double h);

/// Step 5b (umFeatureLinesCleanup.cxx): drops pieces shorter than minLineLength or with fewer
/// than minLineEdges edges.
void dropShortPieces(
  LineGraph& g, const std::vector<Vec3>& points, const FeatureLineOptions& options, double h);

/// Steps 6 and 7 (umFeatureLinesChains.cxx): chains the line graph, marks the corners and
/// fills result.isCorner, result.lines, result.edges and result.edgeLine.
void chainLines(const LineGraph& g, const std::vector<Vec3>& points,
  const std::vector<std::uint8_t>& featureMask, const CreaseField& field,
  const FeatureLineOptions& options, double h, FeatureLineResult& result);
} // namespace um::detail::featurelines
