// The neighbourhood structure of the normal estimation: input checks, the recentred copy of
// the points, the kNN graph, its symmetric closure and the typical spacing.
#include "umNormalEstimationInternal.h"

#include "umKdTree.h"
#include "umParallel.h"

#include <string>

namespace um
{
namespace detail
{
namespace normals
{
void checkPoints(const std::vector<Vec3>& points, const NormalOptions& options)
{
  if (points.size() < 3)
  {
    throw Error(
      "normal estimation: at least 3 points are needed, got " + std::to_string(points.size()));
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

// kNN lists for all points (row-major, k per point; fewer only if n < k).
std::vector<std::uint32_t> knnGraph(
  const std::vector<Vec3>& local, const KdTree& tree, std::size_t k, int threads)
{
  std::vector<std::uint32_t> graph(local.size() * k);
  parallelChunks(
    local.size(), 2048,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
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

Adjacency symmetric(
  const std::vector<std::uint32_t>& graph, std::size_t n, std::size_t k, int threads)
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
    [&](std::size_t i)
    {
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
    [&](std::size_t i)
    {
      std::copy(
        raw.begin() + deg[i], raw.begin() + deg[i] + unique[i + 1], a.list.begin() + a.offset[i]);
    },
    threads);
  return a;
}

// Typical sample spacing: the median distance to the 4th nearest neighbour.
double spacingOf(
  const std::vector<Vec3>& local, const std::vector<std::uint32_t>& graph, std::size_t k)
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
} // namespace normals
} // namespace detail
} // namespace um
