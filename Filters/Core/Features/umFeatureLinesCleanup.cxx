// Step 5 of the feature lines (umFeatureLines.h): the clean-up of the line graph. Thinning a
// band leaves stubs where its outline bulges, and specks where noise crossed the threshold.
#include "umFeatureLinesInternal.h"

#include <utility>

namespace um::detail::featurelines
{
namespace
{
/// From end vertex `start` along degree-2 nodes: the edges walked and the vertex reached.
struct Walk
{
  std::vector<std::int32_t> edges;
  std::int32_t last = -1;
  double length = 0;
};

Walk walkFrom(const LineGraph& g, const std::vector<Vec3>& pts, std::int32_t startVertex,
  std::int32_t firstEdge)
{
  Walk w;
  std::int32_t vtx = startVertex, e = firstEdge;
  while (e >= 0)
  {
    w.edges.push_back(e);
    w.length += edgeLength(pts, g.edge[e]);
    vtx = g.other(e, vtx);
    if (vtx == startVertex || g.degree(g.nodeOf[vtx]) != 2)
    {
      break;
    }
    e = g.nextEdge(g.nodeOf[vtx], e);
  }
  w.last = vtx;
  return w;
}
} // namespace

void cutSpurs(
  LineGraph& g, const std::vector<Vec3>& points, const FeatureLineOptions& options, double h)
{
  // Step 5a: cut short free branches off junctions, shortest first, until none is left.
  const double spurMax = options.spurLength * h;
  for (;;)
  {
    std::vector<std::pair<double, std::int32_t>> spurs; // (length, end node)
    for (std::size_t n = 0; n < g.vertexOf.size(); ++n)
    {
      if (g.degree(std::int32_t(n)) == 1)
      {
        const Walk w = walkFrom(g, points, g.vertexOf[n], g.nextEdge(std::int32_t(n), -1));
        if (w.length < spurMax && g.degree(g.nodeOf[w.last]) >= 3)
        {
          spurs.emplace_back(w.length, std::int32_t(n));
        }
      }
    }
    if (spurs.empty())
    {
      break;
    }
    std::sort(spurs.begin(), spurs.end());
    for (const auto& s : spurs)
    {
      if (g.degree(s.second) != 1)
      {
        continue;
      }
      const Walk w = walkFrom(g, points, g.vertexOf[s.second], g.nextEdge(s.second, -1));
      if (w.length < spurMax && g.degree(g.nodeOf[w.last]) >= 3)
      {
        for (std::int32_t e : w.edges)
        {
          g.alive[e] = 0;
        }
      }
    }
  }
}

void dropShortPieces(
  LineGraph& g, const std::vector<Vec3>& points, const FeatureLineOptions& options, double h)
{
  std::vector<std::uint8_t> seen(g.vertexOf.size(), 0);
  std::vector<std::int32_t> stack, pieceEdges;
  for (std::size_t n0 = 0; n0 < g.vertexOf.size(); ++n0)
  {
    if (seen[n0] || g.degree(std::int32_t(n0)) == 0)
    {
      continue;
    }
    seen[n0] = 1;
    stack.assign(1, std::int32_t(n0));
    pieceEdges.clear();
    double length = 0;
    while (!stack.empty())
    {
      const std::int32_t n = stack.back();
      stack.pop_back();
      for (std::int32_t e : g.incident[n])
      {
        if (!g.alive[e])
        {
          continue;
        }
        const std::int32_t m = g.nodeOf[g.other(e, g.vertexOf[n])];
        if (g.vertexOf[n] < g.vertexOf[m])
        {
          pieceEdges.push_back(e);
          length += edgeLength(points, g.edge[e]);
        }
        if (!seen[m])
        {
          seen[m] = 1;
          stack.push_back(m);
        }
      }
    }
    if (length < options.minLineLength * h ||
      pieceEdges.size() < static_cast<std::size_t>(options.minLineEdges))
    {
      for (std::int32_t e : pieceEdges)
      {
        g.alive[e] = 0;
      }
    }
  }
}
} // namespace um::detail::featurelines
