// Steps 2 and 3 of the feature lines (umFeatureLines.h): the candidate vertices (crease angle
// with hysteresis) and their ordered homotopic thinning to a set one vertex wide.
#include "umFeatureLinesInternal.h"

#include <functional>
#include <queue>
#include <utility>

namespace um::detail::featurelines
{
namespace
{
/// Step 3 test: v lies on the border of S, has >= 2 neighbours in S and they are connected
/// through the edges of v's link.
bool removable(std::int32_t v, const std::vector<std::uint8_t>& inS, const VertexFaces& vf,
  const std::vector<Tri>& tris, std::vector<std::int32_t>& nb, std::vector<std::int32_t>& parent)
{
  neighbours(v, vf, tris, nb);
  std::size_t inCount = 0;
  for (std::int32_t w : nb)
  {
    inCount += inS[w] ? 1 : 0;
  }
  const bool openLink = vf.size(v) != nb.size(); // border or non-manifold vertex
  if (inCount < 2 || (inCount == nb.size() && !openLink))
  {
    return false;
  }
  parent.resize(nb.size());
  for (std::size_t i = 0; i < nb.size(); ++i)
  {
    parent[i] = static_cast<std::int32_t>(i);
  }
  auto find = [&](std::int32_t i)
  {
    while (parent[i] != i)
    {
      i = parent[i] = parent[parent[i]];
    }
    return i;
  };
  auto index = [&](std::int32_t w)
  { return static_cast<std::int32_t>(std::lower_bound(nb.begin(), nb.end(), w) - nb.begin()); };
  std::size_t components = inCount;
  for (const std::int32_t* f = vf.begin(v); f != vf.end(v); ++f)
  {
    std::int32_t a = -1, b = -1;
    for (std::int32_t w : tris[*f])
    {
      if (w != v)
      {
        (a < 0 ? a : b) = w;
      }
    }
    if (inS[a] && inS[b])
    {
      const std::int32_t ra = find(index(a)), rb = find(index(b));
      if (ra != rb)
      {
        parent[ra] = rb;
        --components;
      }
    }
  }
  return components == 1;
}
} // namespace

std::vector<std::uint8_t> selectCandidates(const CreaseField& field, const VertexFaces& vf,
  const std::vector<Tri>& triangles, const FeatureLineOptions& options, FeatureLineResult& result)
{
  std::vector<std::uint8_t> inS(result.creaseAngle.size(), 0);
  const float minAngle = static_cast<float>(options.creaseAngle);
  const float weakAngle = static_cast<float>(options.creaseAngle * options.weakCreaseFactor);
  std::vector<std::int32_t> stack, nb;
  for (std::int32_t v : field.todo)
  {
    if (result.creaseAngle[v] >= minAngle && vf.size(v) > 0)
    {
      inS[v] = 1;
      stack.push_back(v);
    }
  }
  while (!stack.empty())
  {
    const std::int32_t v = stack.back();
    stack.pop_back();
    neighbours(v, vf, triangles, nb);
    for (std::int32_t w : nb)
    {
      if (!inS[w] && field.masked(std::size_t(w)) && result.creaseAngle[w] >= weakAngle)
      {
        inS[w] = 1;
        stack.push_back(w);
      }
    }
  }
  for (std::int32_t v : field.todo)
  {
    result.candidateVertices += inS[v];
  }
  return inS;
}

// Weakest first (ties: lower id first), so what is left is the ridge of every band.
void thinCandidates(std::vector<std::uint8_t>& inS, const CreaseField& field, const VertexFaces& vf,
  const std::vector<Tri>& triangles, const FeatureLineResult& result)
{
  using Item = std::pair<float, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (std::int32_t v : field.todo)
  {
    if (inS[v])
    {
      heap.emplace(result.creaseAngle[v], v);
    }
  }
  std::vector<std::int32_t> nb, parent;
  while (!heap.empty())
  {
    const std::int32_t v = heap.top().second;
    heap.pop();
    if (!inS[v] || !removable(v, inS, vf, triangles, nb, parent))
    {
      continue;
    }
    inS[v] = 0;
    for (std::int32_t w : nb)
    {
      if (inS[w])
      {
        heap.emplace(result.creaseAngle[w], w);
      }
    }
  }
}
} // namespace um::detail::featurelines
