#include "umHausdorff.h"
#include "umMorton.h"
#include "umRadixSort.h"

#include "umParallel.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace um
{
namespace
{
constexpr std::size_t kStatsChunk = 8192; // fixed: stats do not depend on the thread count
constexpr std::size_t kQueryGrain = 1024; // fixed: hints restart at every chunk
constexpr std::size_t kQueryBlock = 64 * kQueryGrain; // progress granularity

inline std::uint64_t splitmix64(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Uniform double in [0,1) from (seed, sample index, stream): a counter-based hash.
inline double uniform01(std::uint64_t seed, std::uint64_t index, std::uint64_t stream)
{
  const std::uint64_t h =
    splitmix64(splitmix64(seed ^ (stream * 0xD1B54A32D192ED03ull)) + index * 0x9E3779B97F4A7C15ull);
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
}

DistanceStats statsImpl(const std::vector<double>& values, int threads, std::int64_t* argMax)
{
  DistanceStats s;
  const std::size_t n = values.size();
  if (argMax)
  {
    *argMax = -1;
  }
  if (n == 0)
  {
    return s;
  }
  struct Partial
  {
    double Sum = 0, Sum2 = 0;
    double Min = std::numeric_limits<double>::infinity();
    double Max = -std::numeric_limits<double>::infinity();
    std::size_t ArgMax = 0;
  };
  const Partial total = parallelReduce(
    n, kStatsChunk, Partial{},
    [&](std::size_t b, std::size_t e)
    {
      Partial p;
      for (std::size_t i = b; i < e; ++i)
      {
        const double v = values[i];
        p.Sum += v;
        p.Sum2 += v * v;
        p.Min = std::min(p.Min, v);
        if (v > p.Max)
        {
          p.Max = v;
          p.ArgMax = i;
        }
      }
      return p;
    },
    [](Partial acc, const Partial& p)
    {
      acc.Sum += p.Sum;
      acc.Sum2 += p.Sum2;
      acc.Min = std::min(acc.Min, p.Min);
      if (p.Max > acc.Max)
      {
        acc.Max = p.Max;
        acc.ArgMax = p.ArgMax;
      }
      return acc;
    },
    threads);
  s.samples = n;
  s.min = total.Min;
  s.max = total.Max;
  s.mean = total.Sum / static_cast<double>(n);
  s.rms = std::sqrt(total.Sum2 / static_cast<double>(n));
  if (argMax)
  {
    *argMax = static_cast<std::int64_t>(total.ArgMax);
  }
  return s;
}

double totalArea(const TriangleMesh& mesh)
{
  double a = 0;
  for (const Tri& t : mesh.triangles)
  {
    const Vec3& p0 = mesh.points[static_cast<std::size_t>(t[0])];
    a += 0.5 *
      (mesh.points[static_cast<std::size_t>(t[1])] - p0)
        .cross(mesh.points[static_cast<std::size_t>(t[2])] - p0)
        .norm();
  }
  return a;
}
/// Sample indices in Morton (Z-curve) order of their positions, ties by index: consecutive
/// queries are then spatially close, so the BVH nodes and triangles they touch stay in cache and
/// the previous hit is a tight initial bound, whatever the order of the input points.
/// Deterministic (LSD radix sort of 48-bit keys, stable).
std::vector<std::uint32_t> mortonOrder(const std::vector<Vec3>& pts)
{
  const std::size_t n = pts.size();
  Eigen::AlignedBox3d box;
  for (const Vec3& p : pts)
  {
    box.extend(p);
  }
  const Vec3 lo = box.min();
  const Vec3 ext = box.max() - lo;
  Vec3 scale;
  for (int k = 0; k < 3; ++k)
  {
    scale[k] = ext[k] > 0 ? 65535.0 / ext[k] : 0.0;
  }
  std::vector<std::uint64_t> key(n);
  std::vector<std::uint32_t> idx(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    std::uint64_t c[3];
    for (int k = 0; k < 3; ++k)
    {
      const double t = std::min(65535.0, std::max(0.0, (pts[i][k] - lo[k]) * scale[k]));
      c[k] = static_cast<std::uint64_t>(t);
    }
    key[i] = spreadBits3(c[0]) | (spreadBits3(c[1]) << 1) | (spreadBits3(c[2]) << 2);
    idx[i] = static_cast<std::uint32_t>(i);
  }
  radixSortByKey(key, idx);
  return idx;
}

/// Closest points of all `pts` on `to`, in Morton order, fixed chunks (hints restart at every
/// chunk), progress reported between blocks from the calling thread. Outputs are per index.
void queryAll(const std::vector<Vec3>& pts, const TriangleBVH& to, int threads,
  const ProgressCallback& progress, double progressScale, std::vector<double>& distances,
  std::vector<std::int32_t>* triangles, std::vector<Vec3>* points)
{
  const std::size_t n = pts.size();
  distances.resize(n);
  if (triangles)
  {
    triangles->resize(n);
  }
  if (points)
  {
    points->resize(n);
  }
  if (n == 0)
  {
    return;
  }
  if (n > static_cast<std::size_t>(std::numeric_limits<std::uint32_t>::max()))
  {
    throw Error("too many samples (more than 2^32-1)");
  }
  const std::vector<std::uint32_t> order = mortonOrder(pts);
  for (std::size_t b0 = 0; b0 < n; b0 += kQueryBlock)
  {
    const std::size_t b1 = std::min(n, b0 + kQueryBlock);
    parallelChunks(
      b1 - b0, kQueryGrain,
      [&](std::size_t, std::size_t cb, std::size_t ce)
      {
        std::int32_t hint = -1; // restarts at every fixed chunk: thread-count independent
        for (std::size_t k = b0 + cb; k < b0 + ce; ++k)
        {
          const std::size_t i = order[k];
          const TriangleBVH::Hit hit = to.closestWithHint(pts[i], hint);
          distances[i] = hit.distance;
          hint = hit.triangle;
          if (triangles)
          {
            (*triangles)[i] = hit.triangle;
          }
          if (points)
          {
            (*points)[i] = hit.point;
          }
        }
      },
      threads);
    reportProgress(progress, progressScale * static_cast<double>(b1) / static_cast<double>(n));
  }
}
} // namespace

DistanceStats computeStats(const std::vector<double>& values, int threads)
{
  return statsImpl(values, threads, nullptr);
}

std::vector<Vec3> sampleFaces(
  const TriangleMesh& mesh, std::size_t count, std::uint64_t seed, int threads)
{
  validateMesh(mesh, "sampleFaces", true);
  std::vector<Vec3> out;
  if (count == 0)
  {
    return out;
  }
  const std::size_t nt = mesh.triangles.size();
  std::vector<double> cdf(nt);
  double acc = 0;
  std::size_t lastPositive = nt;
  for (std::size_t t = 0; t < nt; ++t)
  {
    const Tri& tri = mesh.triangles[t];
    const Vec3& a = mesh.points[static_cast<std::size_t>(tri[0])];
    const double area = 0.5 *
      (mesh.points[static_cast<std::size_t>(tri[1])] - a)
        .cross(mesh.points[static_cast<std::size_t>(tri[2])] - a)
        .norm();
    if (area > 0)
    {
      lastPositive = t;
    }
    acc += area;
    cdf[t] = acc;
  }
  if (!(acc > 0) || lastPositive == nt)
  {
    return out;
  }
  out.resize(count);
  const double n = static_cast<double>(count);
  parallelFor(
    count,
    [&](std::size_t i)
    {
      // Stratified in cumulative area: sample i lies in the i-th of `count` equal-area strata.
      const double target = (static_cast<double>(i) + uniform01(seed, i, 0)) / n * acc;
      std::size_t t =
        static_cast<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), target) - cdf.begin());
      t = std::min(t, lastPositive);
      // Uniform point in the triangle (sqrt warp).
      const double r1 = std::sqrt(uniform01(seed, i, 1));
      const double r2 = uniform01(seed, i, 2);
      const double v = r1 * (1.0 - r2), w = r1 * r2;
      const Tri& tri = mesh.triangles[t];
      const Vec3& a = mesh.points[static_cast<std::size_t>(tri[0])];
      const Vec3& b = mesh.points[static_cast<std::size_t>(tri[1])];
      const Vec3& c = mesh.points[static_cast<std::size_t>(tri[2])];
      out[i] = a + v * (b - a) + w * (c - a);
    },
    threads, 4096);
  return out;
}

std::vector<double> pointDistances(const std::vector<Vec3>& points, const TriangleBVH& to,
  int threads, std::vector<std::int32_t>* triangle)
{
  if (!allFinite(points))
  {
    throw Error("pointDistances: a query point has a NaN or infinite coordinate");
  }
  std::vector<double> d;
  queryAll(points, to, threads, ProgressCallback(), 1.0, d, triangle, nullptr);
  return d;
}

OneSidedDistance oneSidedDistance(
  const TriangleMesh& from, const TriangleBVH& to, const DistanceOptions& options)
{
  reportProgress(options.progress, 0.0);
  std::size_t faceCount = options.faceSamples;
  const bool wantFaces = options.faceSamples > 0 || options.faceSampleDensity > 0;
  validateMesh(from, "oneSidedDistance: `from`", wantFaces);
  if (!(options.faceSampleDensity >= 0) || !std::isfinite(options.faceSampleDensity))
  {
    throw Error("oneSidedDistance: faceSampleDensity must be finite and >= 0");
  }
  if (faceCount == 0 && options.faceSampleDensity > 0)
  {
    const double c = std::round(options.faceSampleDensity * totalArea(from));
    if (!(c < 4e9))
    {
      throw Error("oneSidedDistance: faceSampleDensity asks for more than 4e9 samples");
    }
    faceCount = static_cast<std::size_t>(c);
  }

  OneSidedDistance r;
  if (options.sampleVertices)
  {
    r.samples = from.points;
  }
  r.vertexSamples = r.samples.size();
  if (faceCount > 0)
  {
    std::vector<Vec3> fs = sampleFaces(from, faceCount, options.seed, options.threads);
    r.samples.insert(r.samples.end(), fs.begin(), fs.end());
  }

  queryAll(r.samples, to, options.threads, options.progress, 0.99, r.distances, &r.closestTriangle,
    options.storeClosestPoints ? &r.closestPoints : nullptr);
  r.stats = statsImpl(r.distances, options.threads, &r.argMax);
  reportProgress(options.progress, 1.0);
  return r;
}

OneSidedDistance oneSidedDistance(
  const TriangleMesh& from, const TriangleMesh& to, const DistanceOptions& options)
{
  validateMesh(from, "oneSidedDistance: `from`", false);
  validateMesh(to, "oneSidedDistance: `to`", true);
  // A one-off hierarchy: the cheaper Morton build when it will serve fewer queries than it has
  // triangles (then the build dominates), else SAH. Distances do not depend on the choice.
  double queries = options.sampleVertices ? static_cast<double>(from.points.size()) : 0.0;
  if (options.faceSamples > 0)
  {
    queries += static_cast<double>(options.faceSamples);
  }
  else if (options.faceSampleDensity > 0 && std::isfinite(options.faceSampleDensity))
  {
    queries += options.faceSampleDensity * totalArea(from);
  }
  const BVHBuild method =
    static_cast<double>(to.triangles.size()) > queries ? BVHBuild::Morton : BVHBuild::SAH;
  if (!options.progress)
  {
    const TriangleBVH bvh(to, 4, options.threads, method);
    return oneSidedDistance(from, bvh, options);
  }
  // Progress: the build takes a share estimated from the sizes (a build costs about as much
  // per triangle as two queries), the queries the rest.
  reportProgress(options.progress, 0.0);
  const double nt = static_cast<double>(to.triangles.size());
  const double ns = static_cast<double>(from.points.size() + options.faceSamples);
  const double buildShare = nt / (nt + 2.0 * ns);
  const TriangleBVH bvh(to, 4, options.threads, method);
  DistanceOptions o = options;
  o.progress = [&](double f) { return options.progress(buildShare + (1.0 - buildShare) * f); };
  return oneSidedDistance(from, bvh, o);
}

HausdorffDistance hausdorffDistance(
  const TriangleMesh& a, const TriangleMesh& b, const DistanceOptions& options)
{
  validateMesh(a, "hausdorffDistance: `a`", true);
  validateMesh(b, "hausdorffDistance: `b`", true);
  HausdorffDistance h;
  DistanceOptions o = options;
  if (options.progress)
  {
    o.progress = [&](double f) { return options.progress(0.5 * f); };
  }
  h.aToB = oneSidedDistance(a, b, o);
  if (options.progress)
  {
    o.progress = [&](double f) { return options.progress(0.5 + 0.5 * f); };
  }
  h.bToA = oneSidedDistance(b, a, o);
  h.hausdorff = std::max(h.aToB.stats.max, h.bToA.stats.max);
  return h;
}
} // namespace um
