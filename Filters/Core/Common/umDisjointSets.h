// Union-find over 0..n-1 with path halving. The root of a set is its smallest index, so the
// roots (and anything numbered from them) do not depend on the order of the joins' arguments.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace um
{
template <typename Index>
struct DisjointSets
{
  explicit DisjointSets(std::size_t n)
    : parent(n)
  {
    std::iota(parent.begin(), parent.end(), Index(0));
  }
  /// The root of i's set.
  Index find(Index i)
  {
    while (parent[i] != i)
    {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  }
  /// Merges the sets of a and b.
  void join(Index a, Index b)
  {
    a = this->find(a);
    b = this->find(b);
    if (a != b)
    {
      parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<Index> parent;
};
} // namespace um
