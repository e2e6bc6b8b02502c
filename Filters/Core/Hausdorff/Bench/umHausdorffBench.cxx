// Benchmark of the Hausdorff core on the shared seed-scale meshes (not a test).
//
//   um_hausdorff_bench [A.ply B.ply] [--threads N] [--faces N] [--check N] [--shuffle]
//                      [--translate T] [--leaf N] [--cluster FACES] [--morton]
//                      [--ablation]
//
// Defaults: A = ahn3_02533_poisson_d11.ply, B = ahn3_02533_poisson_d10.ply from
// <shared>/data/meshes. Prints BVH build times, query times, stats for A->B (vertices),
// B->A (vertices), the symmetric value, optional face-sampled runs, a brute-force check of a few
// samples, and the peak RSS (VmHWM).
#include "umHausdorff.h"
#include "umPointTriangle.h"
#include "umProcessStats.h"
#include "umTestPly.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifdef UM_BVH_COUNTERS
#include <atomic>
namespace um::detail
{
extern std::atomic<std::uint64_t> gNodes, gTris, gQueries;
}
static void printCounters(const char* label)
{
  const double q = static_cast<double>(um::detail::gQueries.exchange(0));
  std::printf("  [%s] per query: %.1f nodes, %.1f triangles\n", label,
    um::detail::gNodes.exchange(0) / q, um::detail::gTris.exchange(0) / q);
}
#else
static void printCounters(const char*) {}
#endif

namespace
{
using um::cpuSeconds;
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

void printStats(const char* label, const um::DistanceStats& s, double diag)
{
  std::printf("  %-28s n=%zu min=%.6g max=%.6g mean=%.6g rms=%.6g (max/diag=%.3e)\n", label,
    s.samples, s.min, s.max, s.mean, s.rms, s.max / diag);
}

/// Crude decimation for the benchmark: vertex clustering on a grid of cell size h (cluster
/// point = mean), triangles remapped, degenerate and duplicate ones dropped.
um::TriangleMesh clusterMesh(const um::TriangleMesh& m, double h)
{
  um::Vec3 lo = m.points[0];
  for (const um::Vec3& p : m.points)
    lo = lo.cwiseMin(p);
  std::map<std::array<std::int64_t, 3>, std::int32_t> cells;
  std::vector<std::int32_t> cellOf(m.points.size());
  std::vector<um::Vec3> sum;
  std::vector<int> count;
  for (std::size_t i = 0; i < m.points.size(); ++i)
  {
    const um::Vec3 c = (m.points[i] - lo) / h;
    const std::array<std::int64_t, 3> key{ static_cast<std::int64_t>(c.x()),
      static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z()) };
    auto it = cells.find(key);
    if (it == cells.end())
    {
      it = cells.emplace(key, static_cast<std::int32_t>(sum.size())).first;
      sum.push_back(um::Vec3::Zero());
      count.push_back(0);
    }
    cellOf[i] = it->second;
    sum[it->second] += m.points[i];
    count[it->second]++;
  }
  um::TriangleMesh out;
  out.points.resize(sum.size());
  for (std::size_t c = 0; c < sum.size(); ++c)
    out.points[c] = sum[c] / count[c];
  std::set<std::array<std::int32_t, 3>> seen;
  for (const um::Tri& t : m.triangles)
  {
    um::Tri r{ cellOf[t[0]], cellOf[t[1]], cellOf[t[2]] };
    if (r[0] == r[1] || r[1] == r[2] || r[0] == r[2])
      continue;
    std::array<std::int32_t, 3> key{ r[0], r[1], r[2] };
    std::sort(key.begin(), key.end());
    if (seen.insert(key).second)
      out.triangles.push_back(r);
  }
  return out;
}

um::TriangleMesh translated(um::TriangleMesh m, const um::Vec3& t)
{
  for (um::Vec3& p : m.points)
    p += t;
  return m;
}

/// Brute force over all triangles for `count` samples spread over the result; returns max error.
double bruteCheck(const um::OneSidedDistance& r, const um::TriangleMesh& to, std::size_t count)
{
  double worst = 0;
  const std::size_t n = r.samples.size();
  for (std::size_t k = 0; k < count && n > 0; ++k)
  {
    const std::size_t i = (k * 2654435761ull) % n;
    double best = std::numeric_limits<double>::infinity();
    const um::Vec3 o = to.points[0];
    const um::Vec3 p = r.samples[i] - o;
    for (const um::Tri& t : to.triangles)
    {
      best = std::min(best,
        um::pointTriangleDistanceSquared(
          p, to.points[t[0]] - o, to.points[t[1]] - o, to.points[t[2]] - o));
    }
    worst = std::max(worst, std::abs(std::sqrt(best) - r.distances[i]));
  }
  return worst;
}
} // namespace

int main(int argc, char** argv)
{
  std::string dir = std::string(UM_SHARED_DIR) + "/data/meshes/";
  if (const char* env = std::getenv("URBANMESH_SHARED"))
    dir = std::string(env) + "/data/meshes/";
  std::string pathA = dir + "ahn3_02533_poisson_d11.ply";
  std::string pathB = dir + "ahn3_02533_poisson_d10.ply";
  int threads = 2;
  std::size_t faces = 0, check = 64;
  int leaf = 4;
  um::BVHBuild method = um::BVHBuild::SAH; // of the two prebuilt hierarchies
  std::size_t cluster = 0; // B = A vertex-clustered to about this many faces (instead of pathB)
  bool shuffle = false;
  bool ablation = false; // time queries with and without the previous-hit bound    // permute the
                         // points of A (tests the query-order sensitivity)
  double translate = 0;  // also run A->B with both meshes translated by this (precision)
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (a == "--faces" && i + 1 < argc)
      faces = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--cluster" && i + 1 < argc)
      cluster = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--leaf" && i + 1 < argc)
      leaf = std::atoi(argv[++i]);
    else if (a == "--morton")
      method = um::BVHBuild::Morton;
    else if (a == "--ablation")
      ablation = true;
    else if (a == "--shuffle")
      shuffle = true;
    else if (a == "--translate" && i + 1 < argc)
      translate = std::atof(argv[++i]);
    else if (a == "--check" && i + 1 < argc)
      check = std::strtoull(argv[++i], nullptr, 10);
    else
      pos.push_back(a);
  }
  if (pos.size() == 2)
    pathA = pos[0], pathB = pos[1];
  try
  {
    struct Timer
    {
      Clock::time_point W = Clock::now();
      double C = cpuSeconds();
      /// "wall s (cpu s)"
      std::string str() const
      {
        char buf[64];
        std::snprintf(
          buf, sizeof buf, "%.3f s wall (%.3f s cpu)", seconds(W, Clock::now()), cpuSeconds() - C);
        return buf;
      }
      double wall() const { return seconds(W, Clock::now()); }
    };
    Timer t;
    um::TriangleMesh A = um::readTestPlyMesh(pathA);
    if (shuffle)
    {
      std::vector<std::int32_t> perm(A.points.size());
      for (std::size_t i = 0; i < perm.size(); ++i)
        perm[i] = static_cast<std::int32_t>(i);
      std::mt19937_64 rng(5);
      std::shuffle(perm.begin(), perm.end(), rng);
      std::vector<um::Vec3> pts(A.points.size());
      for (std::size_t i = 0; i < perm.size(); ++i)
        pts[perm[i]] = A.points[i];
      for (um::Tri& tri : A.triangles)
        for (auto& v : tri)
          v = perm[v];
      A.points.swap(pts);
    }
    um::TriangleMesh B;
    if (cluster > 0)
    {
      // Cell size from the mean edge length, then refined towards the face target.
      double h = 0;
      for (std::size_t k = 0; k < A.triangles.size(); k += 97)
        h += (A.points[A.triangles[k][0]] - A.points[A.triangles[k][1]]).norm();
      h *= 97.0 / static_cast<double>(A.triangles.size());
      h *= std::sqrt(static_cast<double>(A.triangles.size()) / static_cast<double>(cluster));
      for (int it = 0; it < 4; ++it)
      {
        B = clusterMesh(A, h);
        h *= std::sqrt(static_cast<double>(B.triangles.size()) / static_cast<double>(cluster));
      }
      pathB = "A vertex-clustered (cell " + std::to_string(h) + ")";
    }
    else
      B = um::readTestPlyMesh(pathB);
    std::printf("A: %s  %zu points, %zu triangles\nB: %s  %zu points, %zu triangles\n",
      pathA.c_str(), A.points.size(), A.triangles.size(), pathB.c_str(), B.points.size(),
      B.triangles.size());
    std::printf("read: %s, threads: %d\n", t.str().c_str(), threads);

    t = Timer{};
    const um::TriangleBVH bvhB(B, leaf, threads, method);
    std::printf("BVH(B) build: %s  (%zu nodes, depth %d, %.1f MB)\n", t.str().c_str(),
      bvhB.nodeCount(), bvhB.depth(), bvhB.memoryBytes() / 1048576.0);
    t = Timer{};
    const um::TriangleBVH bvhA(A, leaf, threads, method);
    std::printf("BVH(A) build: %s  (%zu nodes, depth %d, %.1f MB)\n", t.str().c_str(),
      bvhA.nodeCount(), bvhA.depth(), bvhA.memoryBytes() / 1048576.0);
    const double diag = bvhA.bounds().diagonal().norm();

    um::DistanceOptions o;
    o.threads = threads;
    t = Timer{};
    const um::OneSidedDistance ab = um::oneSidedDistance(A, bvhB, o);
    std::printf("query A vertices -> B: %s (%.0f ns/sample wall)\n", t.str().c_str(),
      1e9 * t.wall() / ab.samples.size());
    printStats("A->B", ab.stats, diag);
    printCounters("A->B");
    t = Timer{};
    const um::OneSidedDistance ba = um::oneSidedDistance(B, bvhA, o);
    std::printf("query B vertices -> A: %s (%.0f ns/sample wall)\n", t.str().c_str(),
      1e9 * t.wall() / ba.samples.size());
    printStats("B->A", ba.stats, diag);
    printCounters("B->A");
    std::printf("  symmetric Hausdorff = %.6g\n", std::max(ab.stats.max, ba.stats.max));

    // Whole pipeline through the mesh-taking entry points (build + query, the build method
    // chosen from the sizes), both directions.
    t = Timer{};
    const um::OneSidedDistance ab2 = um::oneSidedDistance(A, B, o);
    std::printf("oneSidedDistance(A, B) incl. build: %s, identical to above: %s\n", t.str().c_str(),
      ab2.distances == ab.distances ? "yes" : "NO");
    printCounters("A->B again");
    t = Timer{};
    const um::OneSidedDistance ba2 = um::oneSidedDistance(B, A, o);
    std::printf("oneSidedDistance(B, A) incl. build: %s, identical to above: %s\n", t.str().c_str(),
      ba2.distances == ba.distances ? "yes" : "NO");
    printCounters("B->A again");

    if (ablation)
    {
      // Single thread, input order: the previous hit as initial bound vs a search from scratch.
      double s1 = 0, s2 = 0;
      t = Timer{};
      std::int32_t hint = -1;
      for (const um::Vec3& p : A.points)
      {
        const auto h = bvhB.closestWithHint(p, hint);
        hint = h.triangle;
        s1 += h.distance;
      }
      std::printf("ablation, 1 thread: closestWithHint over A's points: %s\n", t.str().c_str());
      printCounters("with hint");
      t = Timer{};
      for (const um::Vec3& p : A.points)
        s2 += bvhB.closest(p).distance;
      std::printf("ablation, 1 thread: closest (no hint) over A's points: %s (same sum: %s)\n",
        t.str().c_str(), s1 == s2 ? "yes" : "no");
      printCounters("no hint");
    }
    if (translate != 0)
    {
      const um::Vec3 shift(translate, translate, 0.0);
      const um::TriangleMesh At = translated(A, shift), Bt = translated(B, shift);
      t = Timer{};
      const um::OneSidedDistance abt = um::oneSidedDistance(At, Bt, o);
      double worst = 0;
      for (std::size_t i = 0; i < abt.distances.size(); ++i)
        worst = std::max(worst, std::abs(abt.distances[i] - ab.distances[i]));
      std::printf("A->B with both meshes translated by (%g, %g, 0): %s, max |difference| = %.3g "
                  "(%.3g of the diagonal)\n",
        translate, translate, t.str().c_str(), worst, worst / diag);
    }
    if (faces > 0)
    {
      um::DistanceOptions of = o;
      of.sampleVertices = false;
      of.faceSamples = faces;
      t = Timer{};
      const um::OneSidedDistance fab = um::oneSidedDistance(A, bvhB, of);
      std::printf("query %zu face samples of A -> B: %s\n", faces, t.str().c_str());
      printStats("A faces->B", fab.stats, diag);
      printCounters("A faces->B");
    }
    if (check > 0)
    {
      t = Timer{};
      const double e1 = bruteCheck(ab, B, check);
      const double e2 = bruteCheck(ba, A, check);
      std::printf("brute-force check of %zu samples each way: max |error| = %.3g, %.3g (%s)\n",
        check, e1, e2, t.str().c_str());
    }
    std::printf("peak RSS (VmHWM): %ld kB\n", um::peakResidentKiB());
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
