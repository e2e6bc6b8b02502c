// um_decimate_bench [mesh.ply] [keepFraction ...] [--threads N] [--out prefix] [--move] [--quality
// Q] [--normal DEG] [--boundary-weight W] [--partitions P] [--area-weighting A] [--cost
// gh|lt|lt-lazy] [--cut-handles]
//                   [--virtual-pairs D (also turns the link condition and topology check off)]
//                   [--mask points.u8 (one byte per input point, non-zero: feature; the default
//                    Additive penalty then applies, as with vtkStructureTensorFeatures' IsFeature)]
// Decimates a mesh to the given fractions of its faces (default 0.10 and 0.03) and prints time,
// peak RSS (VmHWM), face counts, non-manifold edges and orientation conflicts.
#include "umDecimate.h"
#include "umDecimateTestUtil.h"
#include "umKdTree.h"
#include "umParallel.h"
#include "umProcessStats.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include <ctime>

namespace
{
double cpuSeconds()
{
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
} // namespace

// Approximate mean / max distance from the points of `from` to the surface `to`: exact
// point-triangle distance to the 16 faces of `to` with the nearest centroids (an upper bound of
// the true distance; the same estimator for every mesh compared).
std::pair<double, double> meanDistance(const um::TriangleMesh& from, const um::TriangleMesh& to)
{
  std::vector<um::Vec3> cent(to.triangles.size());
  for (std::size_t f = 0; f < to.triangles.size(); ++f)
  {
    const auto& t = to.triangles[f];
    cent[f] = (to.points[t[0]] + to.points[t[1]] + to.points[t[2]]) / 3.0;
  }
  um::KdTree tree(cent);
  std::vector<double> dist(from.points.size());
  um::parallelChunks(from.points.size(), 4096,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::uint32_t> idx;
      std::vector<double> d2;
      for (std::size_t i = b; i < e; ++i)
      {
        tree.knn(from.points[i], 16, idx, d2);
        double best = 1e300;
        for (std::uint32_t f : idx)
        {
          const auto& t = to.triangles[f];
          best = std::min(best,
            umtest::pointTriangleDist2(
              from.points[i], to.points[t[0]], to.points[t[1]], to.points[t[2]]));
        }
        dist[i] = std::sqrt(best);
      }
    });
  double s = 0, m = 0;
  for (double d : dist)
  {
    s += d;
    m = std::max(m, d);
  }
  return { s / double(dist.size()), m };
}

// Flips: output faces whose normal points against the normal of the input face whose centroid
// is nearest to their centroid.
void evaluate(const um::TriangleMesh& mesh, const um::TriangleMesh& out)
{
  const auto st = umtest::edgeStats(out);
  std::printf(
    "  eval: faces %zu, non-manifold edges %zu, boundary edges %zu, orientation conflicts "
    "%zu\n",
    out.triangles.size(), st.nonManifold, st.boundary, umtest::orientationConflicts(out));
  std::vector<um::Vec3> cent(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
  {
    const auto& t = mesh.triangles[f];
    cent[f] = (mesh.points[t[0]] + mesh.points[t[1]] + mesh.points[t[2]]) / 3.0;
  }
  um::KdTree tree(cent);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  std::size_t flips = 0, strong = 0;
  for (const auto& t : out.triangles)
  {
    const um::Vec3 c = (out.points[t[0]] + out.points[t[1]] + out.points[t[2]]) / 3.0;
    const um::Vec3 n = umtest::faceNormal(out, t).normalized();
    tree.knn(c, 16, idx, d2);
    // the input face closest to the centroid (exact point-triangle distance)
    double best = 1e300;
    std::uint32_t bf = idx[0];
    for (std::uint32_t f : idx)
    {
      const auto& it = mesh.triangles[f];
      const double d =
        umtest::pointTriangleDist2(c, mesh.points[it[0]], mesh.points[it[1]], mesh.points[it[2]]);
      if (d < best)
      {
        best = d;
        bf = f;
      }
    }
    const um::Vec3 m = umtest::faceNormal(mesh, mesh.triangles[bf]).normalized();
    const double dot = n.dot(m);
    flips += dot < 0;
    strong += dot < -0.5;
  }
  std::printf("  eval: faces facing against the input face closest to their centroid: %zu (%zu "
              "with dot < -0.5)\n",
    flips, strong);
  const auto a = meanDistance(mesh, out);
  const auto b = meanDistance(out, mesh);
  std::printf("  eval: distance input points -> output mean %.6f max %.5f; output points -> input "
              "mean %.6f max %.5f\n",
    a.first, a.second, b.first, b.second);
}

int main(int argc, char** argv)
{
  std::string path =
    std::string(URBANMESH_SHARED_DEFAULT) + "/data/meshes/ahn3_02533_poisson_d11.ply";
  std::vector<double> keep;
  int threads = 0;
  std::string outPrefix, evalPath, maskPath;
  um::DecimateOptions base;
  // The bench's reference mode stays Garland-Heckbert with the Additive penalty (a --mask is
  // read; figures in the results files compare with it); --cost picks the others.
  base.cost = um::DecimateCost::GarlandHeckbert;
  base.penalty = um::FeaturePenalty::Additive;
  base.lockLineEnds = true;
  bool moveInput = false, eval = true;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc)
      threads = std::stoi(argv[++i]);
    else if (a == "--quality" && i + 1 < argc)
      base.minTriangleQuality = std::stod(argv[++i]);
    else if (a == "--normal" && i + 1 < argc)
      base.maxNormalDeviationDeg = std::stod(argv[++i]);
    else if (a == "--boundary-weight" && i + 1 < argc)
      base.boundaryWeight = std::stod(argv[++i]);
    else if (a == "--partitions" && i + 1 < argc)
      base.partitions = std::stoi(argv[++i]);
    else if (a == "--virtual-pairs" && i + 1 < argc)
    {
      // Virtual pairs need both safeguards that forbid joining parts off.
      base.virtualPairDistance = std::stod(argv[++i]);
      base.preventNonManifold = false;
      base.preserveTopology = false;
    }
    else if (a == "--cut-handles")
      base.cutHandles = true;
    else if (a == "--move")
      moveInput = true; // hand decimate() a copy by rvalue, as the VTK filter does
    else if (a == "--cost" && i + 1 < argc)
    {
      const std::string c = argv[++i];
      base.cost = c == "gh" ? um::DecimateCost::GarlandHeckbert : um::DecimateCost::LindstromTurk;
      base.ltTwoRing = c != "lt-lazy";
    }
    else if (a == "--area-weighting" && i + 1 < argc)
      base.areaWeighting = std::stod(argv[++i]);
    else if (a == "--mask" && i + 1 < argc)
      maskPath = argv[++i]; // one byte per input point, non-zero: feature (Additive penalty)
    else if (a == "--no-eval")
      eval = false; // timing and profiling of decimate() alone
    else if (a == "--eval" && i + 1 < argc)
      evalPath = argv[++i];
    else if (a == "--out" && i + 1 < argc)
      outPrefix = argv[++i];
    else if (a.size() > 4 && a.substr(a.size() - 4) == ".ply")
      path = a;
    else
      keep.push_back(std::stod(a));
  }
  if (keep.empty())
    keep = { 0.10, 0.03 };
  try
  {
    auto t0 = std::chrono::steady_clock::now();
    um::TriangleMesh mesh = umtest::readPly(path);
    auto t1 = std::chrono::steady_clock::now();
    const long rssRead = um::peakResidentKiB();
    std::printf("input %s: %zu points, %zu faces, read %.2f s, VmHWM after read %.1f MB\n",
      path.c_str(), mesh.points.size(), mesh.triangles.size(),
      std::chrono::duration<double>(t1 - t0).count(), rssRead / 1024.0);
    if (!evalPath.empty())
    {
      std::printf("evaluating %s against the input\n", evalPath.c_str());
      evaluate(mesh, umtest::readPly(evalPath));
      return 0;
    }
    if (!maskPath.empty())
    {
      std::ifstream mf(maskPath, std::ios::binary);
      if (!mf)
      {
        throw std::runtime_error(maskPath + ": cannot open the mask file");
      }
      base.featureMask.resize(mesh.points.size());
      if (!mf.read(reinterpret_cast<char*>(base.featureMask.data()),
            static_cast<std::streamsize>(base.featureMask.size())) ||
        mf.peek() != std::ifstream::traits_type::eof())
      {
        throw std::runtime_error(
          maskPath + ": not one byte per input point (" + std::to_string(mesh.points.size()) + ")");
      }
      std::size_t n = 0;
      for (const std::uint8_t m : base.featureMask)
      {
        n += m != 0;
      }
      std::printf("feature mask %s: %zu feature points\n", maskPath.c_str(), n);
    }
    const auto in = umtest::edgeStats(mesh);
    std::printf(
      "input edges %zu, boundary %zu, non-manifold %zu\n", in.edges, in.boundary, in.nonManifold);
    for (double k : keep)
    {
      um::DecimateOptions opt = base;
      opt.targetReduction = 1.0 - k;
      opt.threads = threads;
      const double c0 = cpuSeconds();
      auto s = std::chrono::steady_clock::now();
      um::DecimateResult r =
        moveInput ? um::decimate(um::TriangleMesh(mesh), opt) : um::decimate(mesh, opt);
      auto e = std::chrono::steady_clock::now();
      const double cpu = cpuSeconds() - c0;
      const auto st = umtest::edgeStats(r.mesh);
      std::printf("keep %.3f: %.3f s wall, %.3f s CPU (all threads), faces %zu -> %zu (target "
                  "%.0f), points %zu, collapses %zu, "
                  "VmHWM %.1f MB (%.1f B/input face over the input's read peak)\n",
        k, std::chrono::duration<double>(e - s).count(), cpu, mesh.triangles.size(),
        r.mesh.triangles.size(), std::ceil(mesh.triangles.size() * k), r.mesh.points.size(),
        r.collapses, um::peakResidentKiB() / 1024.0,
        (um::peakResidentKiB() - rssRead) * 1024.0 / double(mesh.triangles.size()));
      std::printf("  non-manifold edges %zu, boundary edges %zu, orientation conflicts %zu, "
                  "rejected link %zu topo %zu normal %zu quality %zu, meanVertexCost %.3g\n",
        st.nonManifold, st.boundary, umtest::orientationConflicts(r.mesh), r.rejectedLink,
        r.rejectedTopology, r.rejectedNormal, r.rejectedQuality, r.meanVertexCost);
      if (opt.cutHandles)
        std::printf(
          "  handle cuts %zu%s\n", r.handleCuts, r.targetNotReached ? ", target not reached" : "");
      if (opt.virtualPairDistance > 0)
        std::printf(
          "  virtual pairs %zu, virtual contractions %zu\n", r.virtualPairs, r.virtualCollapses);
      if (eval)
        evaluate(mesh, r.mesh);
      if (!outPrefix.empty())
        umtest::writePlyAscii(outPrefix + std::to_string(k) + ".ply", r.mesh);
    }
  }
  catch (const std::exception& ex)
  {
    std::fprintf(stderr, "error: %s\n", ex.what());
    return 1;
  }
  return 0;
}
