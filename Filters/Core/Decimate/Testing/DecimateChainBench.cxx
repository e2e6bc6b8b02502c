// um_decimate_chain_bench [mesh.ply] [--levels 0.1,0.03,0.01] [--repeat 3] [--threads N]
// Benchmark (not a test) of um::decimateChain against um::decimate(): the chain of all levels and
// one decimate() to the smallest level are timed alternately, --repeat times each (median and
// all runs printed; input in memory, the decimation call only); then the mean and max distance
// of the input's vertices to each level (exact, um_hausdorff) for the chain's level and for an
// independent decimate() to the same target. Default options (no feature mask: plain QEM with
// every safeguard). Prints a markdown table.
#include "umDecimate.h"
#include "umDecimateChain.h"
#include "umDecimateTestUtil.h"
#include "umHausdorff.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace
{
double seconds(const std::chrono::steady_clock::time_point& t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::string list(const std::vector<double>& v)
{
  std::string s;
  char buf[32];
  for (const double x : v)
  {
    std::snprintf(buf, sizeof buf, "%s%.3f", s.empty() ? "" : ", ", x);
    s += buf;
  }
  return s;
}
} // namespace

int main(int argc, char** argv)
{
  std::string path =
    std::string(URBANMESH_SHARED_DEFAULT) + "/data/meshes/ahn3_02533_poisson_d11.ply";
  std::vector<double> levels{ 0.1, 0.03, 0.01 };
  int repeat = 3;
  um::DecimateOptions opt;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--levels" && i + 1 < argc)
    {
      levels.clear();
      std::stringstream s(argv[++i]);
      for (std::string item; std::getline(s, item, ',');)
        levels.push_back(std::stod(item));
    }
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::stoi(argv[++i]));
    else if (a == "--threads" && i + 1 < argc)
      opt.threads = std::stoi(argv[++i]);
    else
      path = a;
  }
  const um::TriangleMesh mesh = umtest::readPly(path);
  const double smallest = *std::min_element(levels.begin(), levels.end());
  std::printf("input %s: %zu points, %zu faces; levels %s; threads %d (0: all)\n\n", path.c_str(),
    mesh.points.size(), mesh.triangles.size(), list(levels).c_str(), opt.threads);

  // Timing: chain, then one decimate() to the smallest level, alternately.
  std::vector<double> tChain, tOne;
  std::vector<um::DecimateResult> chain;
  um::DecimateOptions one = opt;
  one.targetReduction = 1.0 - smallest;
  for (int r = 0; r < repeat; ++r)
  {
    auto t0 = std::chrono::steady_clock::now();
    chain = um::decimateChain(mesh, levels, opt);
    tChain.push_back(seconds(t0));
    t0 = std::chrono::steady_clock::now();
    const um::DecimateResult single = um::decimate(mesh, one);
    tOne.push_back(seconds(t0));
    std::printf("run %d: chain %.3f s, decimate to %.3g %.3f s (%zu faces)\n", r + 1, tChain.back(),
      smallest, tOne.back(), single.mesh.triangles.size());
  }
  std::printf("\n| | median [s] | runs [s] |\n|---|---|---|\n");
  std::printf(
    "| chain of %zu levels | %.3f | %s |\n", levels.size(), median(tChain), list(tChain).c_str());
  std::printf(
    "| one decimate() to %.3g | %.3f | %s |\n", smallest, median(tOne), list(tOne).c_str());
  std::printf("| ratio chain / one | %.2f | |\n\n", median(tChain) / median(tOne));

  // Quality: input vertices to each level, chain and independent decimate() at the same target.
  const double diag = [&]
  {
    um::Vec3 lo = mesh.points[0], hi = mesh.points[0];
    for (const um::Vec3& p : mesh.points)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return (hi - lo).norm();
  }();
  um::DistanceOptions dopt = um::optionsFor(um::SampleMode::Vertices);
  dopt.threads = opt.threads;
  std::printf("| keep | chain faces | independent faces | chain mean %% | independent mean %% | "
              "chain/indep. mean | chain max %% | independent max %% |\n"
              "|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < levels.size(); ++i)
  {
    um::DecimateOptions o = opt;
    o.targetReduction = 1.0 - levels[i];
    const um::DecimateResult indep = um::decimate(mesh, o);
    const um::DistanceStats a = um::oneSidedDistance(mesh, chain[i].mesh, dopt).stats;
    const um::DistanceStats b = um::oneSidedDistance(mesh, indep.mesh, dopt).stats;
    std::printf("| %.3g | %zu | %zu | %.6f | %.6f | %.4f | %.4f | %.4f |\n", levels[i],
      chain[i].mesh.triangles.size(), indep.mesh.triangles.size(), 100 * a.mean / diag,
      100 * b.mean / diag, a.mean / b.mean, 100 * a.max / diag, 100 * b.max / diag);
  }
  std::printf("\nmean/max: input vertices to the level's triangles (exact), %% of the input's "
              "bounding-box diagonal (%.4f)\n",
    diag);
  return 0;
}
