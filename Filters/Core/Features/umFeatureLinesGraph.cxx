// Steps 4 and 4b of the feature lines (umFeatureLines.h): the line graph over the thinned
// candidates, and the bridging of gaps between pieces of one crease.
#include "umFeatureLinesInternal.h"

#include <cmath>
#include <utility>

namespace um::detail::featurelines
{
LineGraph buildLineGraph(const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
  const VertexFaces& vf, const std::vector<std::uint8_t>& inS, const CreaseField& field,
  const FeatureLineOptions& options, const FeatureLineResult& result)
{
  const std::size_t nv = points.size();
  LineGraph g;
  g.nodeOf.assign(nv, -1);
  const double cosDev = std::cos(options.maxDirectionDeviation * kDeg);
  auto follows = [&](std::int32_t v, const Vec3& d)
  {
    if (field.cornerLike[v])
    {
      return true;
    }
    const auto& t = field.direction[v];
    return std::abs(d[0] * t[0] + d[1] * t[1] + d[2] * t[2]) >= cosDev;
  };
  {
    std::vector<std::int32_t> nb;
    for (std::int32_t v : field.todo)
    {
      if (!inS[v])
      {
        continue;
      }
      neighbours(v, vf, triangles, nb);
      for (std::int32_t w : nb)
      {
        if (w > v && inS[w])
        {
          const Vec3 d = (points[w] - points[v]).normalized();
          if (follows(v, d) || follows(w, d))
          {
            g.edge.push_back({ v, w });
          }
        }
      }
    }
  }
  g.alive.assign(g.edge.size(), 1);
  for (std::size_t e = 0; e < g.edge.size(); ++e)
  {
    for (std::int32_t v : g.edge[e])
    {
      if (g.nodeOf[v] < 0)
      {
        g.nodeOf[v] = static_cast<std::int32_t>(g.vertexOf.size());
        g.vertexOf.push_back(v);
        g.incident.emplace_back();
      }
      g.incident[g.nodeOf[v]].push_back(static_cast<std::int32_t>(e));
    }
  }
  auto findEdge = [&](std::int32_t a, std::int32_t b) -> std::int32_t
  {
    if (g.nodeOf[a] < 0)
    {
      return -1;
    }
    for (std::int32_t e : g.incident[g.nodeOf[a]])
    {
      if (g.alive[e] && g.other(e, a) == b)
      {
        return e;
      }
    }
    return -1;
  };
  // Faces with all three edges on lines (a line is one edge wide): the weakest corner (lowest
  // crease angle, the one off the ridge) loses the longer of its two edges, so that the line
  // runs along the direct edge and the corner is left as a stub for the spur cut.
  for (const Tri& t : triangles)
  {
    if (degenerate(t) || !inS[t[0]] || !inS[t[1]] || !inS[t[2]])
    {
      continue;
    }
    std::array<std::int32_t, 3> es{ findEdge(t[0], t[1]), findEdge(t[1], t[2]),
      findEdge(t[2], t[0]) };
    if (es[0] < 0 || es[1] < 0 || es[2] < 0)
    {
      continue;
    }
    int weak = 0;
    for (int k = 1; k < 3; ++k)
    {
      const float ak = result.creaseAngle[t[k]], aw = result.creaseAngle[t[weak]];
      if (ak < aw || (ak == aw && t[k] < t[weak]))
      {
        weak = k;
      }
    }
    // edges at t[weak]: es[weak] (weak, weak+1) and es[(weak+2)%3] (weak+2, weak)
    const std::int32_t e1 = es[weak], e2 = es[(weak + 2) % 3];
    const double l1 = edgeLength(points, g.edge[e1]), l2 = edgeLength(points, g.edge[e2]);
    g.alive[(l1 > l2 || (l1 == l2 && e1 > e2)) ? e1 : e2] = 0;
  }
  return g;
}

// Step 4b: bridge gaps. From each line end (in vertex id order) a breadth-first walk over the
// mesh, within gapLength of the end and not through line vertices, looks for a vertex of
// another piece ahead of the end (within 45 degrees of the line's direction over its last
// cornerScale spacings) whose crease runs the same way (within 45 degrees, or a corner-like
// vertex): the gap of a crease, not a stub meeting another crease. The walk's path to the
// first one found becomes line edges.
void bridgeGaps(LineGraph& g, const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
  const VertexFaces& vf, const CreaseField& field, const FeatureLineOptions& options, double h)
{
  if (!(options.gapLength > 0 && !g.vertexOf.empty()))
  {
    return;
  }
  const double gapMax = options.gapLength * h;
  const double armBack = std::max(options.cornerScale, 1.0) * h;
  std::vector<std::int32_t> piece(g.vertexOf.size());
  for (std::size_t i = 0; i < piece.size(); ++i)
  {
    piece[i] = static_cast<std::int32_t>(i);
  }
  auto findPiece = [&](std::int32_t i)
  {
    while (piece[i] != i)
    {
      i = piece[i] = piece[piece[i]];
    }
    return i;
  };
  auto unite = [&](std::int32_t a, std::int32_t b) { piece[findPiece(a)] = findPiece(b); };
  for (std::size_t e = 0; e < g.edge.size(); ++e)
  {
    if (g.alive[e])
    {
      unite(g.nodeOf[g.edge[e][0]], g.nodeOf[g.edge[e][1]]);
    }
  }
  auto nodeFor = [&](std::int32_t v)
  {
    if (g.nodeOf[v] < 0)
    {
      g.nodeOf[v] = static_cast<std::int32_t>(g.vertexOf.size());
      g.vertexOf.push_back(v);
      g.incident.emplace_back();
      piece.push_back(g.nodeOf[v]);
    }
    return g.nodeOf[v];
  };
  auto onLine = [&](std::int32_t v) { return g.nodeOf[v] >= 0 && g.degree(g.nodeOf[v]) > 0; };
  std::vector<std::int32_t> ends;
  for (std::size_t n = 0; n < g.vertexOf.size(); ++n)
  {
    if (g.degree(std::int32_t(n)) == 1)
    {
      ends.push_back(g.vertexOf[n]);
    }
  }
  std::sort(ends.begin(), ends.end());
  const double cos45 = std::sqrt(0.5);
  std::vector<std::int32_t> queue, nb;
  std::vector<std::pair<std::int32_t, std::int32_t>> parentOf; // (vertex, parent), sorted
  for (std::int32_t v : ends)
  {
    const std::int32_t n = g.nodeOf[v];
    if (g.degree(n) != 1)
    {
      continue;
    }
    // the line's direction at its end
    std::int32_t back = v, e = g.nextEdge(n, -1);
    double walked = 0;
    while (e >= 0 && walked < armBack)
    {
      const std::int32_t next = g.other(e, back);
      walked += edgeLength(points, g.edge[e]);
      back = next;
      if (back == v || g.degree(g.nodeOf[back]) != 2)
      {
        break;
      }
      e = g.nextEdge(g.nodeOf[back], e);
    }
    const Vec3 dir = points[v] - points[back];
    if (!(dir.norm() > 0))
    {
      continue;
    }
    const Vec3 d = dir.normalized();
    const std::int32_t own = findPiece(n);
    queue.assign(1, v);
    parentOf.assign(1, { v, -1 });
    std::int32_t target = -1;
    auto parent = [&](std::int32_t w) -> std::int32_t
    {
      for (const auto& pw : parentOf)
      {
        if (pw.first == w)
        {
          return pw.second;
        }
      }
      return -2; // not visited
    };
    for (std::size_t q = 0; q < queue.size() && target < 0; ++q)
    {
      neighbours(queue[q], vf, triangles, nb);
      for (std::int32_t w : nb)
      {
        if (parent(w) != -2)
        {
          continue;
        }
        const Vec3 off = points[w] - points[v];
        if (off.norm() > gapMax)
        {
          continue;
        }
        parentOf.emplace_back(w, queue[q]);
        if (onLine(w))
        {
          const auto& t = field.direction[w];
          const bool parallel =
            field.cornerLike[w] || std::abs(d[0] * t[0] + d[1] * t[1] + d[2] * t[2]) >= cos45;
          if (findPiece(g.nodeOf[w]) != own && off.dot(d) >= cos45 * off.norm() && parallel)
          {
            target = w;
            break;
          }
          continue; // do not walk through lines
        }
        queue.push_back(w);
      }
    }
    if (target < 0)
    {
      continue;
    }
    for (std::int32_t w = target; w != v;)
    {
      const std::int32_t pw = parent(w);
      const std::int32_t a = std::min(w, pw), b = std::max(w, pw);
      const std::int32_t id = static_cast<std::int32_t>(g.edge.size());
      g.edge.push_back({ a, b });
      g.alive.push_back(1);
      g.incident[nodeFor(a)].push_back(id);
      g.incident[nodeFor(b)].push_back(id);
      unite(g.nodeOf[a], g.nodeOf[b]);
      w = pw;
    }
  }
}
} // namespace um::detail::featurelines
