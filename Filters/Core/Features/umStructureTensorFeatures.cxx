#include "umStructureTensorFeatures.h"

#include "umKdTree.h"
#include "umParallel.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace um
{
namespace
{
using Neighbours = std::vector<std::pair<std::uint32_t, double>>;

/// Ascending eigenvalues of a symmetric 3x3 matrix, negatives clamped to 0.
Eigen::Vector3d eigenvaluesSym(const Eigen::Matrix3d& m)
{
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(m, Eigen::EigenvaluesOnly);
  Eigen::Vector3d e = es.eigenvalues();
  for (int a = 0; a < 3; ++a)
  {
    if (!(e[a] > 0)) // also NaN
    {
      e[a] = 0;
    }
  }
  std::sort(e.data(), e.data() + 3);
  return e;
}

/// Neighbour lists of the first pass, kept per chunk of kGrain points for the two later passes
/// when the chunk holds at most maxPerPoint neighbours per point on average (this bounds
/// the memory to ~4*maxPerPoint bytes per point); other chunks search again. Both paths
/// visit the same neighbours in the same order (same query, same radius), so the results do not
/// depend on which chunks were cached, and that only depends on the data.
class NeighbourCache
{
public:
  static constexpr std::size_t kGrain = 1024;

  NeighbourCache(
    const KdTree& tree, const std::vector<Vec3>& pts, double radius, std::size_t maxPerPoint)
    : MaxPerPoint(maxPerPoint)
    , Tree(tree)
    , Pts(pts)
    , Radius(radius)
    , Lists(chunkCount(pts.size(), kGrain))
    , Starts(Lists.size())
  {
  }

  /// Searches the neighbours of p_i and records them into the chunk's list; call for every i
  /// of chunk c in order, then close(c, count).
  const Neighbours& search(std::size_t c, std::size_t i, Neighbours& nb)
  {
    Tree.radius(Pts[i], Radius, nb, false);
    std::vector<std::uint32_t>& list = Lists[c];
    std::vector<std::uint32_t>& start = Starts[c];
    if (start.empty())
    {
      start.push_back(0);
    }
    for (const auto& e : nb)
    {
      list.push_back(e.first);
    }
    start.push_back(static_cast<std::uint32_t>(list.size()));
    return nb;
  }

  void close(std::size_t c, std::size_t count)
  {
    if (Lists[c].size() > MaxPerPoint * count)
    {
      std::vector<std::uint32_t>().swap(Lists[c]);
      std::vector<std::uint32_t>().swap(Starts[c]);
    }
    else
    {
      Lists[c].shrink_to_fit();
    }
  }

  /// Calls fn(j) for every neighbour j of p_i (i in chunk c, which starts at b).
  template <class Fn>
  void visit(std::size_t c, std::size_t b, std::size_t i, Neighbours& nb, Fn&& fn) const
  {
    if (!Starts[c].empty())
    {
      const std::vector<std::uint32_t>& list = Lists[c];
      const std::uint32_t e = Starts[c][i - b + 1];
      for (std::uint32_t k = Starts[c][i - b]; k < e; ++k)
      {
        fn(list[k]);
      }
      return;
    }
    Tree.radius(Pts[i], Radius, nb, false);
    for (const auto& e : nb)
    {
      fn(e.first);
    }
  }

private:
  std::size_t MaxPerPoint;
  const KdTree& Tree;
  const std::vector<Vec3>& Pts;
  double Radius;
  std::vector<std::vector<std::uint32_t>> Lists, Starts;
};

double measureMeanSpacing(const std::vector<Vec3>& pts, const KdTree& tree, int kNeighbours)
{
  const std::size_t n = pts.size();
  const std::size_t maxSamples = 100000;
  const std::size_t stride = std::max<std::size_t>(1, (n + maxSamples - 1) / maxSamples);
  const std::size_t k = static_cast<std::size_t>(std::max(1, kNeighbours));
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; i += stride)
  {
    tree.knn(pts[i], k + 1, idx, d2);
    std::size_t used = 0;
    for (std::size_t m = 0; m < idx.size() && used < k; ++m)
    {
      if (d2[m] > 0)
      {
        sum += std::sqrt(d2[m]);
        ++used;
        ++count;
      }
    }
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}
} // namespace

FeatureResult computeStructureTensorFeatures(
  const std::vector<Vec3>& points, const FeatureOptions& options)
{
  const std::size_t n = points.size();
  if (n < kMinFeaturePoints)
  {
    throw Error("computeStructureTensorFeatures: " + std::to_string(n) + " points, at least " +
      std::to_string(kMinFeaturePoints) + " needed");
  }
  if (n > std::numeric_limits<std::uint32_t>::max())
  {
    throw Error("computeStructureTensorFeatures: too many points");
  }
  if (!allFinite(points))
  {
    throw Error("computeStructureTensorFeatures: NaN or Inf coordinate");
  }
  if (options.scales.empty())
  {
    throw Error("computeStructureTensorFeatures: no scale given");
  }
  std::vector<double> scales = options.scales;
  std::sort(scales.begin(), scales.end());
  if (!(scales.front() > 0) || !std::isfinite(scales.back()))
  {
    throw Error("computeStructureTensorFeatures: scales must be positive and finite");
  }
  if (options.meanSpacing < 0 || !std::isfinite(options.meanSpacing))
  {
    throw Error("computeStructureTensorFeatures: meanSpacing must be >= 0 and finite");
  }
  if (options.gradientScale < 0 || !std::isfinite(options.gradientScale))
  {
    throw Error("computeStructureTensorFeatures: gradientScale must be >= 0 and finite");
  }
  const int threads = options.threads;
  reportProgress(options.progress, 0.0);

  // 0. Recentre on the bounding-box centre.
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 centre = 0.5 * (lo + hi);
  std::vector<Vec3> pts(n);
  parallelFor(
    n, [&](std::size_t i) { pts[i] = points[i] - centre; }, threads, 1 << 16);
  const KdTree tree(pts);

  // 1. Mean spacing.
  double h = options.meanSpacing;
  if (h == 0)
  {
    h = measureMeanSpacing(pts, tree, options.spacingNeighbours);
  }
  if (!(h > 0))
  {
    throw Error("computeStructureTensorFeatures: all points coincide (zero mean spacing)");
  }
  const double invH = 1.0 / h;
  reportProgress(options.progress, 0.1);

  FeatureResult res;
  res.meanSpacing = h;
  res.confidence.resize(n);
  res.gradient.resize(n);
  res.eigenvalues.resize(n);
  res.response.resize(n);
  res.featureClass.assign(n, None);
  res.isFeature.assign(n, 0);

  const std::size_t ns = scales.size();
  // Squared radii in units of h (offsets are divided by h before comparison).
  std::vector<double> r2(ns);
  for (std::size_t s = 0; s < ns; ++s)
  {
    r2[s] = scales[s] * scales[s];
  }
  const double searchR = scales.back() * h;
  const double minPts = std::max(3, options.minScalePoints); // usable covariance
  const double gScale = options.gradientScale > 0 ? options.gradientScale : scales.back();
  const double gradR = gScale * h;
  const double sigma = 0.5 * gScale; // in units of h
  const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
  const double gR2 = gScale * gScale;
  NeighbourCache cache(tree, pts, std::max(searchR, gradR),
    static_cast<std::size_t>(std::max(0, options.maxCachedNeighbours)));
  constexpr std::size_t grain = NeighbourCache::kGrain;

  // 2. Confidence (eq. 4.2), all scales from one search: every neighbour lands in the bin of the
  //    smallest scale containing it, bins are prefix-summed in ascending scale order.
  parallelChunks(
    n, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      Neighbours nb;
      std::vector<double> cnt(ns), sx(ns * 3), sxx(ns * 6);
      for (std::size_t i = b; i < e; ++i)
      {
        cache.search(chunk, i, nb);
        std::fill(cnt.begin(), cnt.end(), 0.0);
        std::fill(sx.begin(), sx.end(), 0.0);
        std::fill(sxx.begin(), sxx.end(), 0.0);
        const Vec3& pi = pts[i];
        for (const auto& e2 : nb)
        {
          const Vec3 d = (pts[e2.first] - pi) * invH;
          const double q = d.squaredNorm();
          std::size_t s = 0;
          while (s < ns && !(q < r2[s]))
          {
            ++s;
          }
          if (s == ns)
          {
            continue; // rounding at the rim of the search sphere
          }
          cnt[s] += 1;
          sx[3 * s] += d.x();
          sx[3 * s + 1] += d.y();
          sx[3 * s + 2] += d.z();
          double* m = &sxx[6 * s];
          m[0] += d.x() * d.x();
          m[1] += d.x() * d.y();
          m[2] += d.x() * d.z();
          m[3] += d.y() * d.y();
          m[4] += d.y() * d.z();
          m[5] += d.z() * d.z();
        }
        double c = 0, ccount = 0, sum = 0;
        double acc[10] = { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
        for (std::size_t s = 0; s < ns; ++s)
        {
          acc[0] += cnt[s];
          for (int a = 0; a < 3; ++a)
          {
            acc[1 + a] += sx[3 * s + a];
          }
          for (int a = 0; a < 6; ++a)
          {
            acc[4 + a] += sxx[6 * s + a];
          }
          const double m = acc[0];
          if (m < minPts)
          {
            continue;
          }
          const Eigen::Vector3d mu(acc[1] / m, acc[2] / m, acc[3] / m);
          Eigen::Matrix3d cov;
          cov << acc[4] / m, acc[5] / m, acc[6] / m, acc[5] / m, acc[7] / m, acc[8] / m, acc[6] / m,
            acc[8] / m, acc[9] / m;
          cov -= mu * mu.transpose();
          const Eigen::Vector3d l = eigenvaluesSym(cov);
          const double tr = l.sum();
          if (!(tr > 1e-24))
          {
            continue; // all duplicates
          }
          const double cf = l[0] / tr;
          const double cs = l[2] > 0 ? l[1] / l[2] : 0.0;
          sum += (1.0 - 3.0 * cf) * cs;
          ccount += 1;
        }
        c = ccount > 0 ? 1.0 - sum / ccount : 1.0;
        res.confidence[i] = static_cast<float>(std::clamp(c, 0.0, 1.0));
      }
      cache.close(chunk, e - b);
    },
    threads);
  reportProgress(options.progress, 0.4);

  // 3-4. Scalar gradient G (units of 1/h) and gradient vector g (units of 1/h).
  std::vector<std::array<float, 3>> grad(n);
  const bool hybrid = options.gradientVector == GradientVector::Hybrid;
  const bool lsq = options.gradientVector == GradientVector::LeastSquares || hybrid;
  const double ridge = 0.1; // Tikhonov weight of the least-squares gradient, times trace(A)/3
  parallelChunks(
    n, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      Neighbours nb;
      for (std::size_t i = b; i < e; ++i)
      {
        const Vec3& pi = pts[i];
        const double ci = res.confidence[i];
        double gmax = -std::numeric_limits<double>::infinity();
        Eigen::Vector3d gdir = Eigen::Vector3d::Zero();
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
        cache.visit(chunk, b, i, nb,
          [&](std::uint32_t j)
          {
            const Eigen::Vector3d d = (pts[j] - pi) * invH;
            const double q = d.squaredNorm();
            if (!(q > 0) || !(q < gR2))
            {
              return; // self, duplicates, outside the gradient sphere
            }
            const double dist = std::sqrt(q);
            const double dc = ci - res.confidence[j];
            const double quot = dc / dist;
            if (quot > gmax)
            {
              gmax = quot;
              gdir = -d / dist; // from p_j towards p_i
            }
            if (lsq)
            {
              const double w = std::exp(-q * inv2s2);
              A.noalias() += w * d * d.transpose();
              rhs.noalias() -= (w * dc) * d; // (C_j - C_i) d
            }
          });
        Eigen::Vector3d g = Eigen::Vector3d::Zero();
        if (gmax == -std::numeric_limits<double>::infinity())
        {
          gmax = 0; // no neighbour at d > 0
        }
        else if (lsq)
        {
          const double eps = ridge * A.trace() / 3.0;
          A.diagonal().array() += eps;
          g = A.ldlt().solve(rhs);
          if (!g.allFinite())
          {
            g.setZero();
          }
        }
        else
        {
          g = gmax * gdir;
        }
        if (hybrid && gmax != 0)
        {
          g = g.norm() * gdir; // least-squares magnitude, steepest-difference direction
        }
        res.gradient[i] = static_cast<float>(gmax);
        grad[i] = { static_cast<float>(g.x()), static_cast<float>(g.y()),
          static_cast<float>(g.z()) };
      }
    },
    threads);
  reportProgress(options.progress, 0.7);

  // 5-8. Tensor, response, dual threshold, class.
  const bool relative = options.mode == ThresholdMode::Relative;
  const double k = options.k;
  // Relative thresholds are stated in units of the gradient radius rho = gScale*h; the outputs
  // are in units of h: G_h = G_rho / gScale, |R(h^2 M)| = |R(rho^2 M)| / gScale^6.
  const double g6 = std::pow(gScale, 6);
  const double tG =
    relative ? options.relativeGradientThreshold / gScale : options.gradientThreshold;
  const double tRbase =
    relative ? options.relativeResponseThreshold / g6 : options.responseThreshold;
  res.usedGradientThreshold = tG;
  const double ratio = options.eigenRatio;
  const double cornerRatio = std::max(options.cornerRatio, options.eigenRatio);
  // Absolute: G in 1/length = G~ / h; M in 1/length^2 = M~ / h^2.
  const double gUnit = relative ? 1.0 : invH;
  const double mUnit = relative ? 1.0 : invH * invH;
  parallelChunks(
    n, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      Neighbours nb;
      for (std::size_t i = b; i < e; ++i)
      {
        const Vec3& pi = pts[i];
        Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
        double wsum = 0;
        cache.visit(chunk, b, i, nb,
          [&](std::uint32_t j)
          {
            const double q = ((pts[j] - pi) * invH).squaredNorm();
            if (!(q < gR2))
            {
              return;
            }
            const double w = std::exp(-q * inv2s2);
            const Eigen::Vector3d g(grad[j][0], grad[j][1], grad[j][2]);
            M.noalias() += w * g * g.transpose();
            wsum += w;
          });
        if (relative && wsum > 0)
        {
          M /= wsum;
        }
        M *= mUnit;
        const Eigen::Vector3d ev = eigenvaluesSym(M);
        const double tr = ev.sum();
        const double R = ev[0] * ev[1] * ev[2] - k * tr * tr * tr;
        res.eigenvalues[i] = { static_cast<float>(ev[0]), static_cast<float>(ev[1]),
          static_cast<float>(ev[2]) };
        res.response[i] = static_cast<float>(R);
        res.gradient[i] = static_cast<float>(res.gradient[i] * gUnit);
      }
    },
    threads);

  // 7. Dual threshold (Relative: the response threshold adapts to the median |R|).
  double tR = tRbase;
  if (relative && options.relativeResponseMedianFactor > 0)
  {
    std::vector<float> absR(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      absR[i] = std::abs(res.response[i]);
    }
    auto mid = absR.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(absR.begin(), mid, absR.end());
    tR = std::max(tR, options.relativeResponseMedianFactor * static_cast<double>(*mid));
  }
  res.usedResponseThreshold = tR;
  parallelFor(
    n,
    [&](std::size_t i)
    {
      const double R = res.response[i];
      const bool feature = res.gradient[i] >= tG && (relative ? std::abs(R) >= tR : R >= tR);
      if (feature)
      {
        const auto& ev = res.eigenvalues[i];
        res.isFeature[i] = 1;
        const bool two = ev[1] >= ratio * ev[2];
        res.featureClass[i] = two && ev[0] >= cornerRatio * ev[2] ? Corner : two ? Edge : Boundary;
      }
    },
    threads);
  reportProgress(options.progress, 1.0);
  return res;
}
} // namespace um
