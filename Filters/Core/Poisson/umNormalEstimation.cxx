#include "umNormalEstimation.h"

#include "umKdTree.h"
#include "umParallel.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <unordered_map>

namespace um
{
namespace
{
void checkPoints(const std::vector<Vec3>& points, const NormalOptions& options)
{
  if (points.size() < 3)
  {
    throw Error("normal estimation: at least 3 points are needed, got " +
      std::to_string(points.size()));
  }
  if (!allFinite(points))
  {
    throw Error("normal estimation: points contain NaN or Inf coordinates");
  }
  if (options.neighbours < 3)
  {
    throw Error("normal estimation: neighbours must be >= 3");
  }
}

Vec3 centreOf(const std::vector<Vec3>& points)
{
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 0.5 * (lo + hi);
}

// Local (recentred) copy of the points: kd-tree and covariances in well-conditioned numbers.
std::vector<Vec3> recentred(const std::vector<Vec3>& points, const Vec3& c)
{
  std::vector<Vec3> local(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    local[i] = points[i] - c;
  }
  return local;
}

Vec3 pcaNormal(const std::vector<Vec3>& pts, const std::uint32_t* idx, std::size_t k)
{
  Vec3 mean = Vec3::Zero();
  for (std::size_t j = 0; j < k; ++j)
  {
    mean += pts[idx[j]];
  }
  mean /= static_cast<double>(k);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < k; ++j)
  {
    const Vec3 d = pts[idx[j]] - mean;
    cov += d * d.transpose();
  }
  if (!(cov.norm() > 0))
  {
    return Vec3(0, 0, 1);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.compute(cov / cov.norm()); // iterative solver: robust for nearly degenerate cases
  Vec3 n = es.eigenvectors().col(0);
  if (!n.allFinite() || n.norm() == 0)
  {
    return Vec3(0, 0, 1);
  }
  n.normalize();
  // deterministic sign before orientation: largest component positive
  int m = 0;
  n.cwiseAbs().maxCoeff(&m);
  if (n[m] < 0)
  {
    n = -n;
  }
  return n;
}

// kNN lists for all points (row-major, k per point; fewer only if n < k).
std::vector<std::uint32_t> knnGraph(
  const std::vector<Vec3>& local, const KdTree& tree, std::size_t k, int threads)
{
  std::vector<std::uint32_t> graph(local.size() * k);
  parallelChunks(
    local.size(), 2048,
    [&](std::size_t, std::size_t b, std::size_t e) {
      std::vector<std::uint32_t> idx;
      std::vector<double> d2;
      for (std::size_t i = b; i < e; ++i)
      {
        tree.knn(local[i], k, idx, d2);
        for (std::size_t j = 0; j < k; ++j)
        {
          graph[i * k + j] = j < idx.size() ? idx[j] : static_cast<std::uint32_t>(i);
        }
      }
    },
    threads);
  return graph;
}

// Symmetric neighbour lists (CSR, sorted, without duplicates or self): the kNN relation is not
// symmetric, and a propagation must be able to cross from either side.
struct Adjacency
{
  std::vector<std::uint32_t> offset, list;
  std::uint32_t begin(std::size_t i) const { return offset[i]; }
  std::uint32_t end(std::size_t i) const { return offset[i + 1]; }
};

Adjacency symmetric(const std::vector<std::uint32_t>& graph, std::size_t n, std::size_t k, int threads)
{
  std::vector<std::uint32_t> deg(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::size_t j = 0; j < k; ++j)
    {
      const std::uint32_t o = graph[i * k + j];
      if (o != i)
      {
        ++deg[i + 1];
        ++deg[o + 1];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    deg[i + 1] += deg[i];
  }
  std::vector<std::uint32_t> raw(deg[n]);
  std::vector<std::uint32_t> fill(deg.begin(), deg.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::size_t j = 0; j < k; ++j)
    {
      const std::uint32_t o = graph[i * k + j];
      if (o != i)
      {
        raw[fill[i]++] = o;
        raw[fill[o]++] = static_cast<std::uint32_t>(i);
      }
    }
  }
  // sort and deduplicate each row in place; count the unique entries
  std::vector<std::uint32_t> unique(n + 1, 0);
  parallelFor(
    n,
    [&](std::size_t i) {
      auto b = raw.begin() + deg[i], e = raw.begin() + deg[i + 1];
      std::sort(b, e);
      unique[i + 1] = static_cast<std::uint32_t>(std::unique(b, e) - b);
    },
    threads);
  Adjacency a;
  a.offset.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    a.offset[i + 1] = a.offset[i] + unique[i + 1];
  }
  a.list.resize(a.offset[n]);
  parallelFor(
    n,
    [&](std::size_t i) {
      std::copy(raw.begin() + deg[i], raw.begin() + deg[i] + unique[i + 1],
        a.list.begin() + a.offset[i]);
    },
    threads);
  return a;
}

// How far the two points are off each other's tangent plane, relative to their distance:
// 0 for neighbours on one smooth sheet, large across a thin plate or a step.
double offSheet(const Vec3& pi, const Vec3& ni, const Vec3& pj, const Vec3& nj)
{
  const Vec3 d = pj - pi;
  const double len = d.norm();
  if (!(len > 0))
  {
    return 0.0;
  }
  return std::max(std::abs(ni.dot(d)), std::abs(nj.dot(d))) / len;
}

// Should normal `to` be flipped to be consistent with the (oriented) normal `from`?
// Nearly parallel normals: the sign of their dot product. Across a sharp edge the dot product
// says little; there a consistent pair has the two points on opposite sides of each other's
// tangent plane ((n_f.d)(n_t.d) < 0 for convex and concave edges alike).
bool mustFlip(const Vec3& pf, const Vec3& nf, const Vec3& pt, const Vec3& nt)
{
  const double dd = nf.dot(nt);
  if (std::abs(dd) >= 0.5)
  {
    return dd < 0;
  }
  const Vec3 d = pt - pf;
  const double len = d.norm();
  if (len > 0)
  {
    const double a = nf.dot(d) / len, b = nt.dot(d) / len;
    if (std::abs(a) > 0.1 && std::abs(b) > 0.1)
    {
      return a * b > 0;
    }
  }
  return dd < 0;
}

// Minimum spanning tree weight: low for pairs whose sign transfer is reliable. Nearly parallel
// normals: 1 - |n_i.n_j| plus a penalty when the points are off each other's plane (a thin
// plate's two sides, a step). Sharp edges: in [1, 2], lower when both points are clearly off
// each other's plane (the convexity test of mustFlip() then decides).
double edgeWeight(const Vec3& pi, const Vec3& ni, const Vec3& pj, const Vec3& nj)
{
  const double dd = std::abs(ni.dot(nj));
  if (dd >= 0.5)
  {
    return 1.0 - dd + dd * offSheet(pi, ni, pj, nj);
  }
  const Vec3 d = pj - pi;
  const double len = d.norm();
  if (!(len > 0))
  {
    return 2.0;
  }
  const double off = std::min(std::abs(ni.dot(d)), std::abs(nj.dot(d))) / len;
  return 2.0 - std::min(1.0, off);
}

// Prim's algorithm over the symmetric kNN graph from every point already `done`; each newly
// reached point takes its sign from the tree edge that reached it. Sequential: the tree, and so
// the result, is unique (ties broken by indices).
class Propagation
{
public:
  Propagation(const std::vector<Vec3>& local, std::vector<Vec3>& normals, const Adjacency& adj,
    std::vector<char>& done)
    : Local(local)
    , Normals(normals)
    , Adj(adj)
    , Done(done)
  {
  }

  void fromAllDone()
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

  void fromSeed(std::uint32_t s)
  {
    Done[s] = 1;
    push(s);
    drain();
  }

private:
  struct Item
  {
    float w;
    std::uint32_t to, from;
    bool operator>(const Item& o) const
    {
      return w != o.w ? w > o.w : to != o.to ? to > o.to : from > o.from;
    }
  };

  void push(std::uint32_t i)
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

  void drain()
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

  const std::vector<Vec3>& Local;
  std::vector<Vec3>& Normals;
  const Adjacency& Adj;
  std::vector<char>& Done;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> Heap;
};

// Typical sample spacing: the median distance to the 4th nearest neighbour.
double spacingOf(const std::vector<Vec3>& local, const std::vector<std::uint32_t>& graph,
  std::size_t k)
{
  const std::size_t n = local.size();
  const std::size_t col = std::min<std::size_t>(4, k - 1);
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    d[i] = (local[graph[i * k + col]] - local[i]).norm();
  }
  std::nth_element(d.begin(), d.begin() + n / 2, d.end());
  return d[n / 2];
}

// Up seeds: near-horizontal points with no sample above them in their vertical column. The
// column is the 3x3 block of grid cells of width 2 spacings around the point; a sample counts
// as "above" when it is higher than the point's own tangent plane can explain.
void upSeeds(const std::vector<Vec3>& local, const std::vector<Vec3>& normals, double spacing,
  std::vector<char>& seed, int threads)
{
  const std::size_t n = local.size();
  const double s = spacing;
  if (!(s > 0))
  {
    return;
  }
  const double cell = 2.0 * s;
  auto keyOf = [&](long long cx, long long cy) {
    return (static_cast<std::uint64_t>(cx) << 32) ^ (static_cast<std::uint64_t>(cy) & 0xffffffffu);
  };
  auto cellOf = [&](double v) { return static_cast<long long>(std::floor(v / cell)); };
  std::unordered_map<std::uint64_t, double> top;
  top.reserve(n / 4 + 16);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::uint64_t key = keyOf(cellOf(local[i].x()), cellOf(local[i].y()));
    auto it = top.find(key);
    if (it == top.end())
    {
      top.emplace(key, local[i].z());
    }
    else
    {
      it->second = std::max(it->second, local[i].z());
    }
  }
  parallelFor(
    n,
    [&](std::size_t i) {
      const Vec3& nm = normals[i];
      const double nz = std::abs(nm.z());
      if (nz < 0.5)
      {
        return;
      }
      const double slope = std::sqrt(std::max(0.0, 1.0 - nz * nz)) / nz;
      const double tol = 2.0 * s + 1.5 * cell * slope;
      const long long cx = cellOf(local[i].x()), cy = cellOf(local[i].y());
      double highest = -std::numeric_limits<double>::infinity();
      for (long long dx = -1; dx <= 1; ++dx)
      {
        for (long long dy = -1; dy <= 1; ++dy)
        {
          auto it = top.find(keyOf(cx + dx, cy + dy));
          if (it != top.end())
          {
            highest = std::max(highest, it->second);
          }
        }
      }
      seed[i] = highest <= local[i].z() + tol;
    },
    threads);
}

// Viewpoint seeds: points seen face-on from the viewpoint (their sign: toward it).
void viewpointSeeds(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  const Vec3& viewLocal, std::vector<char>& seed, int threads)
{
  parallelFor(
    local.size(),
    [&](std::size_t i) {
      const Vec3 v = viewLocal - local[i];
      const double len = v.norm();
      seed[i] = len > 0 && std::abs(normals[i].dot(v)) >= 0.3 * len;
    },
    threads);
}

// Union-find with path halving; the root of a set is its smallest index (deterministic).
struct DisjointSets
{
  explicit DisjointSets(std::size_t n)
    : Parent(n)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      Parent[i] = static_cast<std::uint32_t>(i);
    }
  }
  std::uint32_t find(std::uint32_t i)
  {
    while (Parent[i] != i)
    {
      Parent[i] = Parent[Parent[i]];
      i = Parent[i];
    }
    return i;
  }
  void unite(std::uint32_t a, std::uint32_t b)
  {
    a = find(a);
    b = find(b);
    if (a != b)
    {
      Parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<std::uint32_t> Parent;
};

// How much a neighbour pair says about the relative sign of its normals, in [0, 1]: smooth
// pairs on one sheet say a lot, sharp-edge pairs as much as the convexity test can see.
double transferReliability(const Vec3& pi, const Vec3& ni, const Vec3& pj, const Vec3& nj)
{
  const double dd = std::abs(ni.dot(nj));
  if (dd >= 0.5)
  {
    return dd * std::max(0.0, 1.0 - 2.0 * offSheet(pi, ni, pj, nj));
  }
  const Vec3 d = pj - pi;
  const double len = d.norm();
  if (!(len > 0))
  {
    return 0.0;
  }
  const double off = std::min(std::abs(ni.dot(d)), std::abs(nj.dot(d))) / len;
  return off > 0.1 ? std::min(1.0, off) : 0.0;
}

// The outward test of a consistently oriented part: do its normals point away from its
// centroid (weighted by how radial they are)? True for closed objects oriented outward.
bool outward(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  const std::vector<std::uint32_t>& part)
{
  Vec3 c = Vec3::Zero();
  for (std::uint32_t p : part)
  {
    c += local[p];
  }
  c /= static_cast<double>(part.size());
  double sum = 0;
  for (std::uint32_t p : part)
  {
    sum += normals[p].dot(local[p] - c);
  }
  return sum >= 0;
}
// Step 2 of orientNormals(): which valid given normals agree with their neighbourhood.
std::vector<char> trustedGiven(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  const Adjacency& adj, const std::vector<char>& valid, double spacing,
  double maxInconsistentFraction, int threads, NormalReport& rep)
{
  const std::size_t n = local.size();
  // does each valid normal agree with its valid neighbours on the same sheet? Nearer
  // neighbours count more. Pass 1 with all of them, pass 2 with those that agreed in pass 1.
  const double invS2 = spacing > 0 ? 1.0 / (spacing * spacing) : 0.0;
  auto vote = [&](std::size_t i, const std::vector<char>& voters) -> double {
    double num = 0, den = 0;
    for (std::uint32_t a = adj.begin(i); a < adj.end(i); ++a)
    {
      const std::uint32_t j = adj.list[a];
      if (!voters[j])
      {
        continue;
      }
      const double dd = normals[i].dot(normals[j]);
      const double w = std::abs(dd) *
        std::max(0.0, 1.0 - 2.0 * offSheet(local[i], normals[i], local[j], normals[j])) /
        (1.0 + (local[j] - local[i]).squaredNorm() * invS2);
      num += dd < 0 ? -w : w;
      den += w;
    }
    return den > 1e-9 ? num / den : 1.0; // no evidence against it: keep it
  };
  std::vector<char> agree1(n, 0), trusted(n, 0);
  parallelFor(
    n, [&](std::size_t i) { agree1[i] = valid[i] && vote(i, valid) >= 0.0; }, threads);
  std::size_t nValid = 0, nInconsistent = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    nValid += valid[i];
    nInconsistent += valid[i] && !agree1[i];
  }
  rep.replaced = n - nValid;
  rep.inconsistent = nInconsistent;
  const bool useGiven = nValid > 0 &&
    static_cast<double>(nInconsistent) <= maxInconsistentFraction * static_cast<double>(nValid);
  if (useGiven)
  {
    parallelFor(
      n, [&](std::size_t i) { trusted[i] = agree1[i] && vote(i, agree1) > 0.0; }, threads);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    rep.kept += trusted[i];
  }
  rep.givenTrusted = rep.kept > 0;

  return trusted;
}

// Step 3 of orientNormals(): the rule actually used, and where it is reliable (seed).
NormalOrientation ruleSeeds(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  double spacing, const NormalOptions& options, const Vec3& viewLocal, std::vector<char>& seed,
  int threads)
{
  const std::size_t n = local.size();
  // 3. the rule's seeds: where it is reliable, and which sign it wants there
  // Auto: the viewpoint when there is one; Up when the cloud looks airborne or closed (many
  // near-horizontal points with nothing above them); otherwise (a facade, a scan from the
  // side) nothing is known above a surface, and consistent propagation with the outward test
  // decides
  NormalOrientation rule = options.orientation;
  if (rule == NormalOrientation::Auto && options.viewpointKnown)
  {
    rule = NormalOrientation::Viewpoint;
  }
  if (rule == NormalOrientation::Auto || rule == NormalOrientation::Up)
  {
    upSeeds(local, normals, spacing, seed, threads);
  }
  if (rule == NormalOrientation::Auto)
  {
    const std::size_t seeds = static_cast<std::size_t>(std::count(seed.begin(), seed.end(), 1));
    rule = static_cast<double>(seeds) >= options.minUpSeedFraction * static_cast<double>(n)
      ? NormalOrientation::Up
      : NormalOrientation::Propagate;
    if (rule == NormalOrientation::Propagate)
    {
      std::fill(seed.begin(), seed.end(), 0);
    }
  }
  if (rule == NormalOrientation::Viewpoint)
  {
    viewpointSeeds(local, normals, viewLocal, seed, threads);
  }
  return rule;
}

// Step 4 of orientNormals().
template <class Agrees>
void settlePatches(const std::vector<Vec3>& local, std::vector<Vec3>& normals,
  const Adjacency& adj, const std::vector<char>& trusted, const std::vector<char>& seed,
  const Agrees& ruleAgrees, NormalReport& rep)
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
    DisjointSets sets(n);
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
          sets.unite(static_cast<std::uint32_t>(i), j);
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
    std::sort(links.begin(), links.end(), [](const Link& x, const Link& y) {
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
    auto pushPatch = [&](std::uint32_t p) {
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

// Step 6 of orientNormals(): each part still unoriented.
template <class Agrees>
void orientParts(const std::vector<Vec3>& local, std::vector<Vec3>& normals, const Adjacency& adj,
  std::vector<char>& done, const std::vector<char>& seed, NormalOrientation rule, bool outwardTest,
  const Agrees& ruleAgrees, Propagation& prop, NormalReport& rep)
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

} // namespace

void orientNormals(const std::vector<Vec3>& points, std::vector<Vec3>& normals,
  const NormalOptions& options, NormalReport* report)
{
  checkPoints(points, options);
  if (normals.size() != points.size())
  {
    throw Error("orientNormals: " + std::to_string(normals.size()) + " normals for " +
      std::to_string(points.size()) + " points");
  }
  const std::size_t n = points.size();
  if (n > std::numeric_limits<std::uint32_t>::max() / 2)
  {
    throw Error("orientNormals: too many points (" + std::to_string(n) + ")");
  }
  const int threads = options.threads;
  const Vec3 centre = centreOf(points);
  const std::vector<Vec3> local = recentred(points, centre);
  const KdTree tree(local);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(options.neighbours), n);
  reportProgress(options.progress, 0.0);
  const std::vector<std::uint32_t> graph = knnGraph(local, tree, k, threads);
  reportProgress(options.progress, 0.3);
  const Adjacency adj = symmetric(graph, n, k, threads);

  NormalReport rep;
  rep.points = n;
  // 1. re-normalise; replace bad normals by (unsigned) PCA normals
  std::vector<char> valid(n, 1);
  parallelFor(
    n,
    [&](std::size_t i) {
      Vec3& nm = normals[i];
      const double len = nm.allFinite() ? nm.norm() : 0.0;
      if (len > 1e-30 && std::isfinite(len))
      {
        nm /= len;
      }
      else
      {
        nm = pcaNormal(local, graph.data() + i * k, k);
        valid[i] = 0;
      }
    },
    threads);
  const std::vector<Vec3> given = normals;
  reportProgress(options.progress, 0.5);

  // 2. votes: trusted given normals are kept as given
  const double spacing = spacingOf(local, graph, k);
  const std::vector<char> trusted = trustedGiven(
    local, normals, adj, valid, spacing, options.maxInconsistentFraction, threads, rep);

  // 3. the rule's seeds: where it is reliable, and which sign it wants there
  const Vec3 viewLocal = options.viewpoint - centre;
  std::vector<char> seed(n, 0);
  const NormalOrientation rule = ruleSeeds(local, normals, spacing, options, viewLocal, seed, threads);
  rep.rule = rule;
  auto ruleAgrees = [&](std::size_t i) {
    return rule == NormalOrientation::Viewpoint ? normals[i].dot(viewLocal - local[i]) > 0
                                                : normals[i].z() > 0;
  };

  // 4. trusted normals form patches (smooth, agreeing neighbours), flipped only as a whole
  settlePatches(local, normals, adj, trusted, seed, ruleAgrees, rep);
  std::vector<char> done = trusted;
  reportProgress(options.progress, 0.7);

  // 5. the others from the trusted ones
  Propagation prop(local, normals, adj, done);
  prop.fromAllDone();

  // 6. parts without trusted normals, by the rule
  if (std::find(done.begin(), done.end(), 0) != done.end())
  {
    if (rule == NormalOrientation::Viewpoint)
    {
      // a single station sees only surfaces that face it: its seeds are reliable one by one
      for (std::size_t i = 0; i < n; ++i)
      {
        if (!done[i] && seed[i])
        {
          if (!ruleAgrees(i))
          {
            normals[i] = -normals[i];
          }
          done[i] = 1;
          ++rep.seeds;
        }
      }
      prop.fromAllDone();
    }
    reportProgress(options.progress, 0.85);

    orientParts(local, normals, adj, done, seed, rule,
      options.orientation == NormalOrientation::Auto, ruleAgrees, prop, rep);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    rep.flipped += valid[i] && normals[i].dot(given[i]) < 0;
  }
  if (report)
  {
    *report = rep;
  }
  reportProgress(options.progress, 1.0);
}

std::vector<Vec3> estimateNormals(
  const std::vector<Vec3>& points, const NormalOptions& options, NormalReport* report)
{
  checkPoints(points, options);
  std::vector<Vec3> normals(points.size(), Vec3(0, 0, 0)); // all replaced by PCA normals
  orientNormals(points, normals, options, report);
  return normals;
}
} // namespace um
