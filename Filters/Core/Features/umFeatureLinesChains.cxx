// Steps 6 and 7 of the feature lines (umFeatureLines.h): the line graph walked into chains,
// the corners a decimator must not slide (ends, junctions, sharp turns, detector corners), and
// the polylines cut at them.
#include "umFeatureLinesInternal.h"

#include <cmath>
#include <cstddef>
#include <utility>

namespace um::detail::featurelines
{
void chainLines(const LineGraph& g, const std::vector<Vec3>& points,
  const std::vector<std::uint8_t>& featureMask, const CreaseField& field,
  const FeatureLineOptions& options, double h, FeatureLineResult& result)
{
  // Step 6 and 7: chains between nodes of degree != 2 (and loops), corners, polylines.
  std::vector<std::uint8_t> used(g.edge.size(), 0);
  std::vector<std::vector<std::int32_t>> chains; // vertex ids; a loop repeats its first id
  auto walkChain = [&](std::int32_t startVertex, std::int32_t e)
  {
    std::vector<std::int32_t> chain{ startVertex };
    std::int32_t vtx = startVertex;
    while (e >= 0 && !used[e])
    {
      used[e] = 1;
      vtx = g.other(e, vtx);
      chain.push_back(vtx);
      if (vtx == startVertex || g.degree(g.nodeOf[vtx]) != 2)
      {
        break;
      }
      e = g.nextEdge(g.nodeOf[vtx], e);
    }
    chains.push_back(std::move(chain));
  };
  std::vector<std::int32_t> order(g.vertexOf.begin(), g.vertexOf.end());
  std::sort(order.begin(), order.end());
  for (std::int32_t v : order)
  {
    const std::int32_t n = g.nodeOf[v];
    const int d = g.degree(n);
    if (d == 0 || d == 2)
    {
      continue;
    }
    result.isCorner[v] = 1;
    std::vector<std::int32_t> inc;
    for (std::int32_t e : g.incident[n])
    {
      if (g.alive[e] && !used[e])
      {
        inc.push_back(e);
      }
    }
    std::sort(inc.begin(), inc.end(),
      [&](std::int32_t a, std::int32_t b) { return g.other(a, v) < g.other(b, v); });
    for (std::int32_t e : inc)
    {
      if (!used[e])
      {
        walkChain(v, e);
      }
    }
  }
  for (std::int32_t v : order) // loops: every node of degree 2
  {
    const std::int32_t n = g.nodeOf[v];
    if (g.degree(n) != 2)
    {
      continue;
    }
    std::int32_t first = -1;
    for (std::int32_t e : g.incident[n])
    {
      if (g.alive[e] && !used[e] && (first < 0 || g.other(e, v) < g.other(first, v)))
      {
        first = e;
      }
    }
    if (first >= 0)
    {
      walkChain(v, first);
    }
  }

  // Corners along chains: sharp turns (largest of each run) and detector corner runs.
  const double arm = std::max(options.cornerScale * h, 1e-300);
  const double cosTurn = std::cos(options.cornerAngle * kDeg);
  for (const std::vector<std::int32_t>& chain : chains)
  {
    const bool loop = chain.size() > 2 && chain.front() == chain.back();
    const std::size_t m = loop ? chain.size() - 1 : chain.size(); // distinct vertices
    if (m < 3)
    {
      continue;
    }
    auto at = [&](std::ptrdiff_t i) -> const Vec3&
    {
      const std::ptrdiff_t mm = static_cast<std::ptrdiff_t>(m);
      return points[chain[static_cast<std::size_t>(((i % mm) + mm) % mm)]];
    };
    // cosine of the turn at each vertex (1 = straight)
    std::vector<double> turnCos(m, 1.0);
    const std::size_t first = loop ? 0 : 1, last = loop ? m : m - 1;
    for (std::size_t i = first; i < last; ++i)
    {
      const Vec3& p = at(std::ptrdiff_t(i));
      std::ptrdiff_t a = std::ptrdiff_t(i), b = std::ptrdiff_t(i);
      double la = 0, lb = 0;
      while (la < arm && (loop ? (std::ptrdiff_t(i) - a) < std::ptrdiff_t(m / 2) : a > 0))
      {
        la += (at(a) - at(a - 1)).norm();
        --a;
      }
      while (lb < arm &&
        (loop ? (b - std::ptrdiff_t(i)) < std::ptrdiff_t(m / 2) : b + 1 < std::ptrdiff_t(m)))
      {
        lb += (at(b + 1) - at(b)).norm();
        ++b;
      }
      const Vec3 u = p - at(a), w = at(b) - p;
      // only where both arms have their full length: near a chain's end the turn is the mesh's
      // zigzag, and the end is a corner anyway
      if (la >= arm && lb >= arm && u.norm() > 0 && w.norm() > 0)
      {
        turnCos[i] = u.dot(w) / (u.norm() * w.norm());
      }
    }
    // runs of sharp turns: keep the sharpest (smallest cosine, lowest index on ties)
    auto markRuns = [&](const std::vector<std::uint8_t>& flag, bool sharpest)
    {
      std::size_t start = 0;
      if (loop)
      {
        // start the scan at a vertex outside any run (if there is one)
        while (start < m && flag[start])
        {
          ++start;
        }
        if (start == m)
        {
          return; // the whole loop is one run: no distinguished vertex
        }
      }
      std::size_t k = 0;
      while (k < m)
      {
        const std::size_t i = (start + k) % m;
        if (!flag[i])
        {
          ++k;
          continue;
        }
        std::vector<std::size_t> run;
        while (k < m && flag[(start + k) % m])
        {
          run.push_back((start + k) % m);
          ++k;
        }
        std::size_t pick = run[run.size() / 2];
        if (sharpest)
        {
          pick = run[0];
          for (std::size_t j : run)
          {
            if (turnCos[j] < turnCos[pick])
            {
              pick = j;
            }
          }
        }
        result.isCorner[chain[pick]] = 1;
      }
    };
    // Sharp turns, sharpest first, none within `arm` (along the line) of one already taken: a
    // zigzag of the mesh around one bend gives one corner, not several.
    std::vector<double> along(m + 1, 0.0);
    for (std::size_t i = 1; i <= m; ++i)
    {
      along[i] = along[i - 1] + (at(std::ptrdiff_t(i)) - at(std::ptrdiff_t(i) - 1)).norm();
    }
    std::vector<std::size_t> sharp;
    for (std::size_t i = first; i < last; ++i)
    {
      if (turnCos[i] <= cosTurn)
      {
        sharp.push_back(i);
      }
    }
    std::sort(sharp.begin(), sharp.end(),
      [&](std::size_t a, std::size_t b)
      { return turnCos[a] < turnCos[b] || (turnCos[a] == turnCos[b] && a < b); });
    std::vector<std::size_t> taken;
    for (std::size_t i : sharp)
    {
      bool free = true;
      for (std::size_t j : taken)
      {
        double d = std::abs(along[i] - along[j]);
        if (loop)
        {
          d = std::min(d, along[m] - d);
        }
        free = free && d >= arm;
      }
      if (free)
      {
        taken.push_back(i);
        result.isCorner[chain[i]] = 1;
      }
    }
    std::vector<std::uint8_t> flag(m, 0);
    if (options.useDetectorCorners && !featureMask.empty())
    {
      for (std::size_t i = 0; i < m; ++i)
      {
        flag[i] = (i >= first && i < last && featureMask[chain[i]] == kDetectorCorner &&
                    field.cornerLike[chain[i]])
          ? 1
          : 0;
      }
      markRuns(flag, false);
    }
  }

  // Polylines: chains cut at corners; a loop with corners starts at its first corner.
  for (const std::vector<std::int32_t>& chain : chains)
  {
    std::vector<std::int32_t> c = chain;
    const bool loop = c.size() > 2 && c.front() == c.back();
    if (loop)
    {
      c.pop_back();
      const auto it =
        std::find_if(c.begin(), c.end(), [&](std::int32_t v) { return result.isCorner[v] != 0; });
      if (it != c.end())
      {
        std::rotate(c.begin(), it, c.end());
      }
      c.push_back(c.front());
    }
    std::vector<std::int32_t> line{ c[0] };
    for (std::size_t i = 1; i < c.size(); ++i)
    {
      line.push_back(c[i]);
      if (result.isCorner[c[i]] || i + 1 == c.size())
      {
        const std::int32_t id = static_cast<std::int32_t>(result.lines.size());
        for (std::size_t j = 0; j + 1 < line.size(); ++j)
        {
          result.edges.push_back({ line[j], line[j + 1] });
          result.edgeLine.push_back(id);
        }
        result.lines.push_back(std::move(line));
        line.assign(1, c[i]);
      }
    }
  }
}
} // namespace um::detail::featurelines
