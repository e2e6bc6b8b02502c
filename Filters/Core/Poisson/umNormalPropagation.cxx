// Steps 5 and 6 of orientNormals(): the sign carried along a minimum spanning tree of the kNN
// graph (Hoppe et al. 1992), from the trusted normals and from each unseeded part's top.
#include "umNormalEstimationInternal.h"

namespace um
{
namespace detail
{
namespace normals
{
void Propagation::fromAllDone()
{
  for (std::size_t i = 0; i < Done.size(); ++i)
  {
    if (Done[i])
    {
      push(static_cast<std::uint32_t>(i));
    }
  }
  drain();
}

void Propagation::fromSeed(std::uint32_t s)
{
  Done[s] = 1;
  push(s);
  drain();
}

void Propagation::push(std::uint32_t i)
{
  for (std::uint32_t a = Adj.begin(i); a < Adj.end(i); ++a)
  {
    const std::uint32_t o = Adj.list[a];
    if (!Done[o])
    {
      const double w = edgeWeight(Local[i], Normals[i], Local[o], Normals[o]);
      Heap.push({ static_cast<float>(w), o, i });
    }
  }
}

void Propagation::drain()
{
  while (!Heap.empty())
  {
    const Item it = Heap.top();
    Heap.pop();
    if (Done[it.to])
    {
      continue;
    }
    if (mustFlip(Local[it.from], Normals[it.from], Local[it.to], Normals[it.to]))
    {
      Normals[it.to] = -Normals[it.to];
    }
    Done[it.to] = 1;
    push(it.to);
  }
}

// Step 6 of orientNormals(): each part still unoriented.
void orientParts(const std::vector<Vec3>& local, std::vector<Vec3>& normals, const Adjacency& adj,
  std::vector<char>& done, const std::vector<char>& seed, NormalOrientation rule, bool outwardTest,
  const RuleAgrees& ruleAgrees, Propagation& prop, NormalReport& rep)
{
  const std::size_t n = local.size();
  // each part still unoriented: a consistent orientation from its highest point, then its
  // sign by the vote of its Up seeds (a few wrong seeds, e.g. an underside close below a roof
  // edge, are outvoted), or by the outward test (Auto), or up
  std::vector<std::uint32_t> order;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!done[i])
    {
      order.push_back(static_cast<std::uint32_t>(i));
    }
  }
  std::stable_sort(order.begin(), order.end(),
    [&](std::uint32_t a, std::uint32_t b) { return local[a].z() > local[b].z(); });
  std::vector<char> inPart(n, 0);
  std::vector<std::uint32_t> part, stack;
  for (std::uint32_t s : order)
  {
    if (done[s])
    {
      continue;
    }
    part.clear();
    stack.assign(1, s);
    inPart[s] = 1;
    while (!stack.empty())
    {
      const std::uint32_t i = stack.back();
      stack.pop_back();
      part.push_back(i);
      for (std::uint32_t a = adj.begin(i); a < adj.end(i); ++a)
      {
        const std::uint32_t j = adj.list[a];
        if (!done[j] && !inPart[j])
        {
          inPart[j] = 1;
          stack.push_back(j);
        }
      }
    }
    std::sort(part.begin(), part.end());
    if (normals[s].z() < 0)
    {
      normals[s] = -normals[s];
    }
    prop.fromSeed(s);
    long long votes = 0;
    std::size_t voters = 0;
    if (rule == NormalOrientation::Up)
    {
      for (std::uint32_t i : part)
      {
        if (seed[i])
        {
          votes += ruleAgrees(i) ? 1 : -1;
          ++voters;
        }
      }
    }
    bool flip = votes < 0;
    if (voters == 0 && outwardTest)
    {
      flip = !outward(local, normals, part);
    }
    rep.seeds += voters;
    if (flip)
    {
      for (std::uint32_t i : part)
      {
        normals[i] = -normals[i];
      }
    }
  }
}
} // namespace normals
} // namespace detail
} // namespace um
