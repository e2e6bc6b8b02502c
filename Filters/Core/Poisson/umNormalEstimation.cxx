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
std::vector<Vec3> recentred(const std::vector<Vec3>& points)
{
  const Vec3 c = centreOf(points);
  std::vector<Vec3> local(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    local[i] = points[i] - c;
  }
  return local;
}

Vec3 pcaNormal(const std::vector<Vec3>& pts, const std::vector<std::uint32_t>& idx)
{
  Vec3 mean = Vec3::Zero();
  for (std::uint32_t j : idx)
  {
    mean += pts[j];
  }
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::uint32_t j : idx)
  {
    const Vec3 d = pts[j] - mean;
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
  int k = 0;
  n.cwiseAbs().maxCoeff(&k);
  if (n[k] < 0)
  {
    n = -n;
  }
  return n;
}

std::size_t kOf(const NormalOptions& o, std::size_t n)
{
  return std::min<std::size_t>(static_cast<std::size_t>(o.neighbours), n);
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

void orientPropagate(const std::vector<Vec3>& local, std::vector<Vec3>& normals,
  const std::vector<std::uint32_t>& graph, std::size_t k, std::vector<char>& done)
{
  const std::size_t n = local.size();
  // symmetric adjacency: kNN graph is not symmetric; collect reverse edges too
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
  std::vector<std::uint32_t> adj(deg[n]);
  std::vector<std::uint32_t> fill(deg.begin(), deg.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (std::size_t j = 0; j < k; ++j)
    {
      const std::uint32_t o = graph[i * k + j];
      if (o != i)
      {
        adj[fill[i]++] = o;
        adj[fill[o]++] = static_cast<std::uint32_t>(i);
      }
    }
  }
  // Prim's algorithm from the already oriented points (done) - or, per component, from the
  // highest point - with weight 1 - |n_i.n_j|; ties broken by index (deterministic).
  using Item = std::pair<double, std::pair<std::uint32_t, std::uint32_t>>; // w, (to, from)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  auto pushFrom = [&](std::uint32_t i) {
    for (std::uint32_t a = deg[i]; a < deg[i + 1]; ++a)
    {
      const std::uint32_t o = adj[a];
      if (!done[o])
      {
        const double w = 1.0 - std::abs(normals[i].dot(normals[o]));
        heap.push({ w, { o, i } });
      }
    }
  };
  auto drain = [&]() {
    while (!heap.empty())
    {
      const Item it = heap.top();
      heap.pop();
      const std::uint32_t o = it.second.first, from = it.second.second;
      if (done[o])
      {
        continue;
      }
      if (normals[o].dot(normals[from]) < 0)
      {
        normals[o] = -normals[o];
      }
      done[o] = 1;
      pushFrom(o);
    }
  };
  for (std::size_t i = 0; i < n; ++i)
  {
    if (done[i])
    {
      pushFrom(static_cast<std::uint32_t>(i));
    }
  }
  drain();
  // remaining components: seed each at its highest point, normal up
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    order[i] = static_cast<std::uint32_t>(i);
  }
  std::stable_sort(order.begin(), order.end(),
    [&](std::uint32_t a, std::uint32_t b) { return local[a].z() > local[b].z(); });
  for (std::uint32_t s : order)
  {
    if (done[s])
    {
      continue;
    }
    if (normals[s].z() < 0)
    {
      normals[s] = -normals[s];
    }
    done[s] = 1;
    pushFrom(s);
    drain();
  }
}
} // namespace

void orientNormals(
  const std::vector<Vec3>& points, std::vector<Vec3>& normals, const NormalOptions& options)
{
  checkPoints(points, options);
  if (normals.size() != points.size())
  {
    throw Error("orientNormals: " + std::to_string(normals.size()) + " normals for " +
      std::to_string(points.size()) + " points");
  }
  const std::size_t n = points.size();
  const std::vector<Vec3> local = recentred(points);
  const KdTree tree(local);
  const std::size_t k = kOf(options, n);
  reportProgress(options.progress, 0.0);
  const std::vector<std::uint32_t> graph = knnGraph(local, tree, k, options.threads);
  reportProgress(options.progress, 0.4);

  // 1. re-normalise; replace bad normals by PCA normals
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
        std::vector<std::uint32_t> idx(graph.begin() + i * k, graph.begin() + (i + 1) * k);
        nm = pcaNormal(local, idx);
      }
    },
    options.threads);
  reportProgress(options.progress, 0.6);

  // 2. orientation
  switch (options.orientation)
  {
    case NormalOrientation::Viewpoint:
      parallelFor(
        n,
        [&](std::size_t i) {
          if (normals[i].dot(options.viewpoint - points[i]) < 0)
          {
            normals[i] = -normals[i];
          }
        },
        options.threads);
      break;
    case NormalOrientation::Propagate:
    {
      std::vector<char> done(n, 0);
      orientPropagate(local, normals, graph, k, done);
      break;
    }
    case NormalOrientation::Up:
    {
      std::vector<char> done(n, 0);
      const double wall = options.wallThreshold;
      // non-walls: up. Walls next to non-walls: away from the neighbourhood's horizontal centroid
      parallelFor(
        n,
        [&](std::size_t i) {
          Vec3& nm = normals[i];
          if (std::abs(nm.z()) >= wall)
          {
            if (nm.z() < 0)
            {
              nm = -nm;
            }
            done[i] = 1;
            return;
          }
          Vec3 c = Vec3::Zero();
          double spread = 0;
          for (std::size_t j = 0; j < k; ++j)
          {
            c += local[graph[i * k + j]];
          }
          c /= static_cast<double>(k);
          for (std::size_t j = 0; j < k; ++j)
          {
            spread += (local[graph[i * k + j]] - c).norm();
          }
          spread /= static_cast<double>(k);
          Vec3 nh(nm.x(), nm.y(), 0.0);
          const double nhl = nh.norm();
          if (nhl == 0)
          {
            return;
          }
          nh /= nhl;
          const double off = nh.dot(Vec3(c.x() - local[i].x(), c.y() - local[i].y(), 0.0));
          if (std::abs(off) > 0.2 * spread)
          {
            if (off > 0)
            {
              nm = -nm; // centroid (roof side) must be behind the wall
            }
            done[i] = 1;
          }
        },
        options.threads);
      orientPropagate(local, normals, graph, k, done);
      break;
    }
  }
  reportProgress(options.progress, 1.0);
}

std::vector<Vec3> estimateNormals(const std::vector<Vec3>& points, const NormalOptions& options)
{
  checkPoints(points, options);
  std::vector<Vec3> normals(points.size(), Vec3(0, 0, 0)); // all replaced by PCA normals
  orientNormals(points, normals, options);
  return normals;
}
} // namespace um
