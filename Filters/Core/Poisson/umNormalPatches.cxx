// Step 4 of orientNormals(): trusted given normals grouped into patches; a patch keeps its
// sign or flips as a whole, so a correct normal is never flipped alone.
#include "umNormalEstimationInternal.h"

#include "umDisjointSets.h"

#include <limits>
#include <utility>

namespace um
{
namespace detail
{
namespace normals
{
// Step 4 of orientNormals().
void settlePatches(const std::vector<Vec3>& local, std::vector<Vec3>& normals, const Adjacency& adj,
  const std::vector<char>& trusted, const std::vector<char>& seed, const RuleAgrees& ruleAgrees,
  NormalReport& rep)
{
  const std::size_t n = local.size();
  // 4. trusted normals form patches (smooth, agreeing neighbours). A patch is a unit: it keeps
  // its given sign unless the rule's seeds in it clearly disagree (a whole roof face given
  // pointing down), or, without seeds, its neighbouring patches say it is flipped (a wall given
  // pointing into the building next to a roof).
  if (rep.kept == 0)
  {
    return;
  }
  {
    DisjointSets<std::uint32_t> sets(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      if (!trusted[i])
      {
        continue;
      }
      for (std::uint32_t a = adj.begin(i); a < adj.end(i); ++a)
      {
        const std::uint32_t j = adj.list[a];
        if (j > i && trusted[j] && normals[i].dot(normals[j]) >= 0.5 &&
          offSheet(local[i], normals[i], local[j], normals[j]) < 0.5)
        {
          sets.join(static_cast<std::uint32_t>(i), j);
        }
      }
    }
    std::vector<std::uint32_t> patch(n, 0);
    std::vector<std::uint32_t> idOfRoot(n, std::numeric_limits<std::uint32_t>::max());
    std::uint32_t patches = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (trusted[i])
      {
        const std::uint32_t r = sets.find(static_cast<std::uint32_t>(i));
        if (idOfRoot[r] == std::numeric_limits<std::uint32_t>::max())
        {
          idOfRoot[r] = patches++;
        }
        patch[i] = idOfRoot[r];
      }
    }
    std::vector<long long> seedVotes(patches, 0), seedCount(patches, 0);
    struct Link
    {
      std::uint32_t p, q;
      double e;
    };
    std::vector<Link> links;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (!trusted[i])
      {
        continue;
      }
      if (seed[i])
      {
        seedVotes[patch[i]] += ruleAgrees(i) ? 1 : -1;
        ++seedCount[patch[i]];
      }
      for (std::uint32_t a = adj.begin(i); a < adj.end(i); ++a)
      {
        const std::uint32_t j = adj.list[a];
        if (j > i && trusted[j] && patch[j] != patch[i])
        {
          const double w = transferReliability(local[i], normals[i], local[j], normals[j]);
          if (w > 0)
          {
            const double c = mustFlip(local[i], normals[i], local[j], normals[j]) ? -w : w;
            links.push_back({ std::min(patch[i], patch[j]), std::max(patch[i], patch[j]), c });
          }
        }
      }
    }
    std::sort(links.begin(), links.end(),
      [](const Link& x, const Link& y) {
        return x.p != y.p ? x.p < y.p : x.q != y.q ? x.q < y.q : x.e < y.e;
      });
    // reduce to one link per patch pair, as CSR over patches
    std::vector<Link> merged;
    for (const Link& l : links)
    {
      if (!merged.empty() && merged.back().p == l.p && merged.back().q == l.q)
      {
        merged.back().e += l.e;
      }
      else
      {
        merged.push_back(l);
      }
    }
    std::vector<std::uint32_t> pOff(patches + 1, 0);
    for (const Link& l : merged)
    {
      ++pOff[l.p + 1];
      ++pOff[l.q + 1];
    }
    for (std::uint32_t p = 0; p < patches; ++p)
    {
      pOff[p + 1] += pOff[p];
    }
    std::vector<std::pair<std::uint32_t, double>> pAdj(pOff[patches]);
    {
      std::vector<std::uint32_t> f(pOff.begin(), pOff.end() - 1);
      for (const Link& l : merged)
      {
        pAdj[f[l.p]++] = { l.q, l.e };
        pAdj[f[l.q]++] = { l.p, l.e };
      }
    }
    // signs: clearly seeded patches decide, the others follow their strongest link (Prim on
    // |evidence|), patches reached by nothing keep their given sign
    const double minLink = 1.0; // about one reliable neighbour pair
    std::vector<signed char> sign(patches, 0);
    using PItem = std::pair<double, std::pair<std::uint32_t, std::uint32_t>>; // |e|, (to, from)
    std::priority_queue<PItem> heap;
    auto pushPatch = [&](std::uint32_t p)
    {
      for (std::uint32_t a = pOff[p]; a < pOff[p + 1]; ++a)
      {
        if (!sign[pAdj[a].first] && std::abs(pAdj[a].second) >= minLink)
        {
          heap.push({ std::abs(pAdj[a].second), { pAdj[a].first, p } });
        }
      }
    };
    for (std::uint32_t p = 0; p < patches; ++p)
    {
      if (seedCount[p] >= 3 && 2 * std::abs(seedVotes[p]) >= seedCount[p])
      {
        sign[p] = seedVotes[p] > 0 ? 1 : -1;
      }
    }
    for (std::uint32_t p = 0; p < patches; ++p)
    {
      if (sign[p])
      {
        pushPatch(p);
      }
    }
    while (!heap.empty())
    {
      const PItem it = heap.top();
      heap.pop();
      const std::uint32_t q = it.second.first, from = it.second.second;
      if (sign[q])
      {
        continue;
      }
      double e = 0;
      for (std::uint32_t a = pOff[q]; a < pOff[q + 1]; ++a)
      {
        if (pAdj[a].first == from)
        {
          e = pAdj[a].second;
        }
      }
      sign[q] = static_cast<signed char>(e >= 0 ? sign[from] : -sign[from]);
      pushPatch(q);
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      if (trusted[i] && sign[patch[i]] < 0)
      {
        normals[i] = -normals[i];
        --rep.kept;
      }
    }
  }
}
} // namespace normals
} // namespace detail
} // namespace um
