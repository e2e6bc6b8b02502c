// Screened Poisson reconstruction: input checks, the steps in order, per-vertex arrays, the
// mapping back to input coordinates. The steps are in umPoisson*.cxx (umPoissonInternal.h).
#include "umScreenedPoisson.h"
#include "umPoissonInternal.h"

#include "umKdTree.h"
#include "umParallel.h"
#include "umProcessStats.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace um
{
namespace detail
{
namespace poisson
{
ProcessMemory processMemory()
{
  const long rss = residentKiB(), hwm = peakResidentKiB();
  return { rss > 0 ? rss / 1024.0 : 0.0, hwm > 0 ? hwm / 1024.0 : 0.0 };
}
} // namespace poisson
} // namespace detail
} // namespace um

namespace um
{
namespace
{
using namespace detail::poisson;

/// Gives freed heap pages back to the system (glibc keeps them otherwise).
inline void releaseMemory()
{
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

void validate(
  const std::vector<Vec3>& points, const std::vector<Vec3>& normals, const PoissonOptions& o)
{
  if (points.size() < 10)
  {
    throw Error("reconstructScreenedPoisson: at least 10 points are needed, got " +
      std::to_string(points.size()));
  }
  if (normals.size() != points.size())
  {
    throw Error("reconstructScreenedPoisson: " + std::to_string(normals.size()) + " normals for " +
      std::to_string(points.size()) + " points");
  }
  if (!allFinite(points))
  {
    throw Error("reconstructScreenedPoisson: points contain NaN or Inf coordinates");
  }
  if (!allFinite(normals))
  {
    throw Error("reconstructScreenedPoisson: normals contain NaN or Inf (repair them with "
                "um::orientNormals)");
  }
  if (o.depth < 1 || o.depth > 12)
  {
    throw Error(
      "reconstructScreenedPoisson: depth must be in 1..12, got " + std::to_string(o.depth));
  }
  if (!(o.samplesPerNode > 0) || !std::isfinite(o.samplesPerNode))
  {
    throw Error("reconstructScreenedPoisson: samplesPerNode must be > 0");
  }
  if (!(o.pointWeight >= 0) || !std::isfinite(o.pointWeight))
  {
    throw Error("reconstructScreenedPoisson: pointWeight must be >= 0");
  }
  if (!(o.scale >= 1.0) || !std::isfinite(o.scale))
  {
    throw Error("reconstructScreenedPoisson: scale must be >= 1");
  }
  if (o.fullDepth < 0 || o.fullDepth > 8)
  {
    throw Error("reconstructScreenedPoisson: fullDepth must be in 0..8");
  }
  if (o.cgIterations < 1 || !(o.cgTolerance > 0))
  {
    throw Error("reconstructScreenedPoisson: cgIterations must be >= 1, cgTolerance > 0");
  }
}

/// Distance to the nearest sample, samples within one finest cell and (if outputNormals) unit
/// normals, per vertex of result.mesh (still in unit-cube coordinates).
void perVertexArrays(const Reconstructor& R, bool outputNormals, PoissonResult& result)
{
  const std::size_t nv = result.mesh.points.size();
  const KdTree tree(R.P);
  const double radius = R.lv[R.D].h;
  result.sampleDistance.resize(nv);
  result.sampleDensity.resize(nv);
  if (outputNormals)
  {
    result.normals.resize(nv);
  }
  parallelChunks(
    nv, 2048,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::uint32_t> idx;
      std::vector<double> d2;
      std::vector<std::pair<std::uint32_t, double>> within;
      for (std::size_t i = b; i < e; ++i)
      {
        const Vec3& p = result.mesh.points[i];
        tree.knn(p, 1, idx, d2);
        result.sampleDistance[i] =
          static_cast<float>((d2.empty() ? 0.0 : std::sqrt(d2[0])) * R.worldScale);
        tree.radius(p, radius, within, false);
        result.sampleDensity[i] = static_cast<float>(within.size());
        if (outputNormals)
        {
          // central differences over one leaf cell each way: smoother than the gradient of
          // the single trilinear cell the vertex lies on
          const double hl = R.lv[R.leafAt(p).first].h;
          Vec3 g;
          for (int a = 0; a < 3; ++a)
          {
            Vec3 q0 = p, q1 = p;
            q0[a] = std::max(0.0, p[a] - hl);
            q1[a] = std::min(1.0, p[a] + hl);
            g[a] = (R.evaluate(q1, nullptr) - R.evaluate(q0, nullptr)) / (q1[a] - q0[a]);
          }
          const double len = g.norm();
          result.normals[i] = len > 0 ? Vec3(g / len) : Vec3(0, 0, 1);
        }
      }
    },
    R.threads);
}

PoissonResult reconstruct(
  const std::vector<Vec3>& points, const std::vector<Vec3>& normals, const PoissonOptions& options)
{
  validate(points, normals, options);
  reportProgress(options.progress, 0.0);
  const bool verbose = detail::poisson::verbose();
  auto tick = std::chrono::steady_clock::now();
  auto stage = [&](const char* name)
  {
    if (verbose)
    {
      const auto now = std::chrono::steady_clock::now();
      const ProcessMemory mem = processMemory();
      std::fprintf(stderr, "[poisson] %-12s %.3f s  RSS %.1f MB  peak %.1f MB\n", name,
        std::chrono::duration<double>(now - tick).count(), mem.rssMB, mem.peakMB);
      tick = now;
    }
  };
  Reconstructor R(options);
  R.D = options.depth;
  R.L0 = std::min(options.fullDepth, options.depth);
  R.threads = resolveThreads(options.threads);
  R.normalise(points, normals);
  R.sampleDepths();
  stage("depths");
  R.buildOctree();
  stage("octree");
  // no malloc_trim between the steps: the later ones reuse the pages the earlier ones freed
  // (README.md, "Memory"); they are given back once, at the end
  R.buildRhs();
  stage("rhs");
  R.solve();
  stage("solve");
  R.computeIso();
  for (Level& L : R.lv)
  {
    release(L.active);
    release(L.combo);
  }
  stage("iso");
  reportProgress(options.progress, 0.75);
  PoissonResult result;
  result.mesh = R.extract();
  stage("extract");
  result.isoValue = R.iso;
  result.maxDepthUsed = *std::max_element(R.sdepth.begin(), R.sdepth.end());
  reportProgress(options.progress, 0.9);
  perVertexArrays(R, options.outputNormals, result);
  stage("per-vertex");
  for (Vec3& p : result.mesh.points)
  {
    p = (p - Vec3::Constant(0.5)) * R.worldScale + R.centre;
  }
  reportProgress(options.progress, 1.0);
  return result;
}
} // namespace

PoissonResult reconstructScreenedPoisson(
  const std::vector<Vec3>& points, const std::vector<Vec3>& normals, const PoissonOptions& options)
{
  PoissonResult result = reconstruct(points, normals, options);
  // the reconstruction's buffers are freed now: give their pages back to the system (glibc
  // keeps them otherwise, and the host application, ParaView, lives on)
  releaseMemory();
  return result;
}
} // namespace um
