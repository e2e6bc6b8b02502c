// um_features_bench [file.ply ...] [--threads N] [--scales a,b,c] [--dump prefix]: time, peak RSS (VmHWM) and class counts of
// um::computeStructureTensorFeatures on binary little-endian PLY vertices (float x y z first;
// further vertex properties and faces are skipped). Default files: the shared seed-scale mesh
// ahn3_02533_poisson_d11.ply and the point cloud city3d/ahn3_02533.ply. Not a test.
// VmHWM is the process' peak, so its bytes/point figure only means something for the first file.
#include "umStructureTensorFeatures.h"

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
std::size_t propertySize(const std::string& t)
{
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8")
    return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16")
    return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" ||
    t == "float32")
    return 4;
  if (t == "double" || t == "float64")
    return 8;
  return 0;
}

/// Reads the vertex positions of a binary little-endian PLY whose vertex element comes first
/// and starts with float x, y, z.
bool readPlyVertices(const std::string& path, std::vector<um::Vec3>& pts)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return false;
  std::string line;
  std::size_t nv = 0, stride = 0;
  bool inVertex = false, binaryLE = false;
  std::vector<std::string> props;
  while (std::getline(in, line))
  {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    std::istringstream ls(line);
    std::string w;
    ls >> w;
    if (w == "format")
    {
      std::string f;
      ls >> f;
      binaryLE = f == "binary_little_endian";
    }
    else if (w == "element")
    {
      std::string name;
      ls >> name;
      inVertex = name == "vertex";
      if (inVertex)
        ls >> nv;
    }
    else if (w == "property" && inVertex)
    {
      std::string t, name;
      ls >> t >> name;
      if (t == "list")
        return false;
      stride += propertySize(t);
      props.push_back(t + " " + name);
    }
    else if (w == "end_header")
      break;
  }
  if (!binaryLE || props.size() < 3 || props[0] != "float x" || props[1] != "float y" ||
    props[2] != "float z")
    return false;
  std::vector<char> buf(nv * stride);
  in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (static_cast<std::size_t>(in.gcount()) != buf.size())
    return false;
  pts.resize(nv);
  for (std::size_t i = 0; i < nv; ++i)
  {
    float xyz[3];
    std::memcpy(xyz, buf.data() + i * stride, sizeof xyz);
    pts[i] = um::Vec3(xyz[0], xyz[1], xyz[2]);
  }
  return true;
}

double cpuSeconds()
{
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec + 1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

long peakRssKb()
{
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0)
      return std::atol(line.c_str() + 6);
  return -1;
}
} // namespace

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
    if (!readPlyVertices(f, pts))
    {
      std::fprintf(stderr, "cannot read %s\n", f.c_str());
      rc = 1;
      continue;
    }
    const long rssBefore = peakRssKb();
    um::FeatureOptions o;
    o.threads = threads;
    o.scales = scales;
    std::vector<std::pair<double, double>> phases; // (progress, seconds since start)
    const auto tp0 = std::chrono::steady_clock::now();
    o.progress = [&](double f) {
      phases.emplace_back(
        f, std::chrono::duration<double>(std::chrono::steady_clock::now() - tp0).count());
      return true;
    };
    const double cpu0 = cpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    um::FeatureResult r = um::computeStructureTensorFeatures(pts, o);
    const double sec =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = cpuSeconds() - cpu0;
    std::size_t c[4] = { 0, 0, 0, 0 };
    for (auto v : r.featureClass)
      ++c[v];
    std::printf("%s\n  points %zu  meanSpacing %.4g  time %.3f s (cpu %.3f s)  VmHWM %ld kB (%ld kB after "
                "reading; %.0f bytes/point)\n  none %zu  boundary %zu  edge %zu  corner %zu  "
                "(features %.2f%%)\n",
      f.c_str(), pts.size(), r.meanSpacing, sec, cpu, peakRssKb(), rssBefore,
      1024.0 * double(peakRssKb()) / double(pts.size()), c[0], c[1], c[2], c[3],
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
