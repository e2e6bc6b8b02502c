// orientNormals() and estimateNormals(): the order of the steps (umNormalEstimation.h); the
// steps themselves are listed in umNormalEstimationInternal.h.
#include "umNormalEstimation.h"
#include "umNormalEstimationInternal.h"

#include "umKdTree.h"
#include "umParallel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace um
{
void orientNormals(const std::vector<Vec3>& points, std::vector<Vec3>& normals,
  const NormalOptions& options, NormalReport* report)
{
  using namespace detail::normals;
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
    [&](std::size_t i)
    {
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
  const NormalOrientation rule =
    ruleSeeds(local, normals, spacing, options, viewLocal, seed, threads);
  rep.rule = rule;
  const RuleAgrees ruleAgrees{ rule, viewLocal, local, normals };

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
  using namespace detail::normals;
  checkPoints(points, options);
  std::vector<Vec3> normals(points.size(), Vec3(0, 0, 0)); // all replaced by PCA normals
  orientNormals(points, normals, options, report);
  return normals;
}
} // namespace um
