// um_poisson_bench: times screened Poisson on a PLY point cloud (x y z, optional nx ny nz; other
// properties and elements are skipped).
// usage: um_poisson_bench file.ply [depth=10] [samplesPerNode=1.5] [threads=0] [out.ply]
//        [--estimate-normals] [--pointWeight w] [--check] [--trim maxDistance]
// Input normals are repaired with um::orientNormals (Up) unless --estimate-normals.
#include "umNormalEstimation.h"
#include "umProcessStats.h"
#include "umScreenedPoisson.h"
#include "umTestPly.h"
#include "../Testing/umPoissonTestUtil.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
void writePly(const std::string& path, const um::TriangleMesh& m)
{
  std::ofstream o(path, std::ios::binary);
  o << "ply\nformat binary_little_endian 1.0\nelement vertex " << m.points.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.triangles.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const um::Vec3& p : m.points)
  {
    const float f[3] = { float(p.x()), float(p.y()), float(p.z()) };
    o.write(reinterpret_cast<const char*>(f), 12);
  }
  for (const um::Tri& t : m.triangles)
  {
    const unsigned char n = 3;
    o.write(reinterpret_cast<const char*>(&n), 1);
    o.write(reinterpret_cast<const char*>(t.data()), 12);
  }
}
} // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::cerr << "usage: um_poisson_bench file.ply [depth] [samplesPerNode] [threads] [out.ply] "
                 "[--estimate-normals]\n";
    return 2;
  }
  std::vector<std::string> pos;
  bool estimate = false, check = false;
  double trim = -1;
  double pointWeight = 4.0;
  for (int i = 1; i < argc; ++i)
  {
    if (std::string(argv[i]) == "--check")
    {
      check = true;
    }
    else if (std::string(argv[i]) == "--trim" && i + 1 < argc)
    {
      trim = std::atof(argv[++i]);
    }
    else if (std::string(argv[i]) == "--estimate-normals")
    {
      estimate = true;
    }
    else if (std::string(argv[i]) == "--pointWeight" && i + 1 < argc)
    {
      pointWeight = std::atof(argv[++i]);
    }
    else
    {
      pos.push_back(argv[i]);
    }
  }
  std::vector<um::Vec3> pts, nrm;
  try
  {
    um::TestPly ply = um::readTestPly(pos[0]);
    pts = std::move(ply.mesh.points);
    nrm = std::move(ply.normals);
    nrm.resize(pts.size(), um::Vec3::Zero()); // no normals in the file: repaired/estimated below
  }
  catch (const std::exception& e)
  {
    std::cerr << "cannot read " << pos[0] << ": " << e.what() << "\n";
    return 1;
  }
  um::PoissonOptions opt;
  opt.depth = pos.size() > 1 ? std::atoi(pos[1].c_str()) : 10;
  opt.samplesPerNode = pos.size() > 2 ? std::atof(pos[2].c_str()) : 1.5;
  opt.threads = pos.size() > 3 ? std::atoi(pos[3].c_str()) : 0;
  opt.pointWeight = pointWeight;
  const auto t0 = std::chrono::steady_clock::now();
  try
  {
    um::NormalOptions no;
    no.threads = opt.threads;
    if (estimate)
    {
      nrm = um::estimateNormals(pts, no);
    }
    else
    {
      um::orientNormals(pts, nrm, no);
    }
    const auto t1 = std::chrono::steady_clock::now();
    um::PoissonResult r = um::reconstructScreenedPoisson(pts, nrm, opt);
    const auto t2 = std::chrono::steady_clock::now();
    const double tn = std::chrono::duration<double>(t1 - t0).count();
    const double tp = std::chrono::duration<double>(t2 - t1).count();
    std::printf("file %s points %zu depth %d samplesPerNode %.2f threads %d\n", pos[0].c_str(),
      pts.size(), opt.depth, opt.samplesPerNode, opt.threads);
    std::printf("normals %.2f s  poisson %.2f s  total %.2f s  peak RSS %.1f MB\n", tn, tp, tn + tp,
      um::peakResidentKiB() / 1024.0);
    std::printf("vertices %zu faces %zu maxDepthUsed %d iso %.6f\n", r.mesh.points.size(),
      r.mesh.triangles.size(), r.maxDepthUsed, r.isoValue);
    if (check)
    {
      const umtest::Topology t = umtest::topology(r.mesh);
      std::printf("topology: closed %d oriented %d vertexManifold %d boundaryEdges %zu "
                  "nonManifoldEdges %zu degenerate %zu volume %.6g\n",
        t.closed, t.oriented, t.vertexManifold, t.boundaryEdges, t.nonManifoldEdges, t.degenerate,
        t.signedVolume);
    }
    if (trim >= 0)
    {
      um::trimBySampleDistance(r, trim);
      std::printf("trimmed at %.3f: vertices %zu faces %zu\n", trim, r.mesh.points.size(),
        r.mesh.triangles.size());
    }
    if (pos.size() > 4)
    {
      writePly(pos[4], r.mesh);
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
