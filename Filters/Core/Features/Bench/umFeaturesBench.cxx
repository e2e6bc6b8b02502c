// um_features_bench [file.ply ...] [--threads N] [--scales a,b,c] [--dump prefix]: time, peak RSS
// (VmHWM) and class counts of um::computeStructureTensorFeatures on the vertices of PLY files
// (faces are ignored). Default files: the shared seed-scale mesh ahn3_02533_poisson_d11.ply and
// the point cloud city3d/ahn3_02533.ply. Not a test.
// VmHWM is the process' peak, so its bytes/point figure only means something for the first file.
#include "umProcessStats.h"
#include "umStructureTensorFeatures.h"
#include "umTestPly.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
  std::vector<std::string> files;
  int threads = 0;
  std::string dumpPrefix;
  std::vector<double> scales = um::FeatureOptions().scales;
  for (int a = 1; a < argc; ++a)
  {
    if (std::strcmp(argv[a], "--threads") == 0 && a + 1 < argc)
      threads = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--dump") == 0 && a + 1 < argc)
      dumpPrefix = argv[++a];
    else if (std::strcmp(argv[a], "--scales") == 0 && a + 1 < argc)
    {
      scales.clear();
      std::stringstream ss(argv[++a]);
      std::string item;
      while (std::getline(ss, item, ','))
        scales.push_back(std::atof(item.c_str()));
    }
    else
      files.push_back(argv[a]);
  }
  if (files.empty())
  {
    files = { std::string(UM_SHARED_DIR) + "/data/meshes/ahn3_02533_poisson_d11.ply",
      std::string(UM_SHARED_DIR) + "/data/city3d/ahn3_02533.ply" };
  }
  int rc = 0;
  for (const std::string& f : files)
  {
    std::vector<um::Vec3> pts;
    try
    {
      pts = um::readTestPly(f, {}, false).mesh.points;
    }
    catch (const std::exception& e)
    {
      std::fprintf(stderr, "cannot read %s: %s\n", f.c_str(), e.what());
      rc = 1;
      continue;
    }
    const long rssBefore = um::peakResidentKiB();
    um::FeatureOptions o;
    o.threads = threads;
    o.scales = scales;
    std::vector<std::pair<double, double>> phases; // (progress, seconds since start)
    const auto tp0 = std::chrono::steady_clock::now();
    o.progress = [&](double f)
    {
      phases.emplace_back(
        f, std::chrono::duration<double>(std::chrono::steady_clock::now() - tp0).count());
      return true;
    };
    const double cpu0 = um::cpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    um::FeatureResult r = um::computeStructureTensorFeatures(pts, o);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = um::cpuSeconds() - cpu0;
    std::size_t c[4] = { 0, 0, 0, 0 };
    for (auto v : r.featureClass)
      ++c[v];
    std::printf(
      "%s\n  points %zu  meanSpacing %.4g  time %.3f s (cpu %.3f s)  VmHWM %ld kB (%ld kB after "
      "reading; %.0f bytes/point)\n  none %zu  boundary %zu  edge %zu  corner %zu  "
      "(features %.2f%%)\n",
      f.c_str(), pts.size(), r.meanSpacing, sec, cpu, um::peakResidentKiB(), rssBefore,
      1024.0 * double(um::peakResidentKiB()) / double(pts.size()), c[0], c[1], c[2], c[3],
      100.0 * double(c[1] + c[2] + c[3]) / double(pts.size()));
    if (!dumpPrefix.empty())
    {
      // float x y z, uint8 class, float confidence per point, for inspection.
      const std::string out = dumpPrefix + std::to_string(&f - files.data()) + ".bin";
      std::ofstream d(out, std::ios::binary);
      for (std::size_t i = 0; i < pts.size(); ++i)
      {
        const float xyz[3] = { float(pts[i].x()), float(pts[i].y()), float(pts[i].z()) };
        d.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
        d.put(static_cast<char>(r.featureClass[i]));
        d.write(reinterpret_cast<const char*>(&r.confidence[i]), sizeof(float));
      }
    }
    std::printf("  phases (progress@s):");
    for (const auto& [f, t] : phases)
      std::printf(" %.1f@%.3f", f, t);
    std::printf("\n");
  }
  return rc;
}
