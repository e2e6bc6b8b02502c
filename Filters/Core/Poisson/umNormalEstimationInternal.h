// Internal to the normal estimation (umNormalEstimation.h): the neighbour graph, the sign
// transfer tests every step shares (inline: they run once per neighbour pair, inside the
// propagation heap and the votes), and the steps of orientNormals(), one file per concept:
//   umNormalNeighbours.cxx   input checks, recentring, kNN graph, symmetric adjacency, spacing
//   umNormalPCA.cxx          the PCA normal of a neighbourhood
//   umNormalVotes.cxx        step 2: which given normals agree with their neighbourhood
//   umNormalRules.cxx        step 3: the orientation rules' seeds (Up, Viewpoint, Auto), outward
//   test umNormalPatches.cxx      step 4: trusted patches flipped only as a whole
//   umNormalPropagation.cxx  steps 5, 6: the spanning-tree propagation, the unseeded parts
// The driver is umNormalEstimation.cxx. Not an interface: the contract is umNormalEstimation.h.
#pragma once

#include "umNormalEstimation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

namespace um
{
class KdTree;
namespace detail
{
namespace normals
{
/// @throws um::Error on too few points, NaN/Inf coordinates or neighbours < 3
void checkPoints(const std::vector<Vec3>& points, const NormalOptions& options);
/// Centre of the bounding box.
Vec3 centreOf(const std::vector<Vec3>& points);
// Local (recentred) copy of the points: kd-tree and covariances in well-conditioned numbers.
std::vector<Vec3> recentred(const std::vector<Vec3>& points, const Vec3& c);
/// Unit normal of the covariance of pts[idx[0..k)], largest component positive; +Z when the
/// neighbourhood is degenerate.
Vec3 pcaNormal(const std::vector<Vec3>& pts, const std::uint32_t* idx, std::size_t k);
// kNN lists for all points (row-major, k per point; fewer only if n < k).
std::vector<std::uint32_t> knnGraph(
  const std::vector<Vec3>& local, const KdTree& tree, std::size_t k, int threads);

// Symmetric neighbour lists (CSR, sorted, without duplicates or self): the kNN relation is not
// symmetric, and a propagation must be able to cross from either side.
struct Adjacency
{
  std::vector<std::uint32_t> offset, list;
  std::uint32_t begin(std::size_t i) const { return offset[i]; }
  std::uint32_t end(std::size_t i) const { return offset[i + 1]; }
};

Adjacency symmetric(
  const std::vector<std::uint32_t>& graph, std::size_t n, std::size_t k, int threads);
// Typical sample spacing: the median distance to the 4th nearest neighbour.
double spacingOf(
  const std::vector<Vec3>& local, const std::vector<std::uint32_t>& graph, std::size_t k);

// How far the two points are off each other's tangent plane, relative to their distance:
// 0 for neighbours on one smooth sheet, large across a thin plate or a step.
inline double offSheet(const Vec3& pi, const Vec3& ni, const Vec3& pj, const Vec3& nj)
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
inline bool mustFlip(const Vec3& pf, const Vec3& nf, const Vec3& pt, const Vec3& nt)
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
inline double edgeWeight(const Vec3& pi, const Vec3& ni, const Vec3& pj, const Vec3& nj)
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

// How much a neighbour pair says about the relative sign of its normals, in [0, 1]: smooth
// pairs on one sheet say a lot, sharp-edge pairs as much as the convexity test can see.
inline double transferReliability(const Vec3& pi, const Vec3& ni, const Vec3& pj, const Vec3& nj)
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

/// Does normals[i] have the sign the rule wants at point i? Read at call time: the answer
/// follows the normals as they are flipped.
struct RuleAgrees
{
  NormalOrientation rule;
  const Vec3& viewLocal;
  const std::vector<Vec3>& local;
  const std::vector<Vec3>& normals;
  bool operator()(std::size_t i) const
  {
    return rule == NormalOrientation::Viewpoint ? normals[i].dot(viewLocal - local[i]) > 0
                                                : normals[i].z() > 0;
  }
};

// Prim's algorithm over the symmetric kNN graph from every point already `done`; each newly
// reached point takes its sign from the tree edge that reached it. Sequential: the tree, and so
// the result, is unique (ties broken by indices). Defined in umNormalPropagation.cxx.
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

  /// Grows the tree from every point already done.
  void fromAllDone();
  /// Marks s done (its normal as it is) and grows the tree from it.
  void fromSeed(std::uint32_t s);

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

  void push(std::uint32_t i);
  void drain();

  const std::vector<Vec3>& Local;
  std::vector<Vec3>& Normals;
  const Adjacency& Adj;
  std::vector<char>& Done;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> Heap;
};

// Step 2 of orientNormals(): which valid given normals agree with their neighbourhood.
std::vector<char> trustedGiven(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  const Adjacency& adj, const std::vector<char>& valid, double spacing,
  double maxInconsistentFraction, int threads, NormalReport& rep);

// Step 3 of orientNormals(): the rule actually used, and where it is reliable (seed).
NormalOrientation ruleSeeds(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  double spacing, const NormalOptions& options, const Vec3& viewLocal, std::vector<char>& seed,
  int threads);

// The outward test of a consistently oriented part: do its normals point away from its
// centroid (weighted by how radial they are)? True for closed objects oriented outward.
bool outward(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  const std::vector<std::uint32_t>& part);

// Step 4 of orientNormals(): trusted normals form patches (smooth, agreeing neighbours), each
// flipped only as a whole, by the rule's seeds in it or by its neighbouring patches.
void settlePatches(const std::vector<Vec3>& local, std::vector<Vec3>& normals, const Adjacency& adj,
  const std::vector<char>& trusted, const std::vector<char>& seed, const RuleAgrees& ruleAgrees,
  NormalReport& rep);

// Step 6 of orientNormals(): each part still unoriented, from its highest point, signed by its
// Up seeds' vote, the outward test (outwardTest) or up.
void orientParts(const std::vector<Vec3>& local, std::vector<Vec3>& normals, const Adjacency& adj,
  std::vector<char>& done, const std::vector<char>& seed, NormalOrientation rule, bool outwardTest,
  const RuleAgrees& ruleAgrees, Propagation& prop, NormalReport& rep);
} // namespace normals
} // namespace detail
} // namespace um
