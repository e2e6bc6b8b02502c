// The core's screened Poisson against PCL's pcl::Poisson on a real scan, same settings, same
// oriented points (the scan's normals as given: no repair, as PCL takes them).
//
//   um_pcl_poisson_compare --check scan.ply [--depth N] [--samples-per-node X]
//       reconstructs with both, prints both surfaces' size and time, and the distances between
//       them where samples support them; exits 1 when they disagree beyond the bounds below.
//   um_pcl_poisson_compare --backend pcl|urbanmesh scan.ply [--depth N] [--samples-per-node X]
//       one reconstruction only (for benchmarks: peak memory is the process's own).
//
// Agreement bound (--check): over the vertices of each surface that lie within 2 mean sample
// spacings of a sample (the region both methods see; untrimmed Poisson invents different walls
// and blobs elsewhere), the mean distance to the other surface must be below 0.25% and the 90th
// percentile below 1% of the bounding-box diagonal. A finest octree cell at depth 8 of a
// 1.1 x diagonal-sized cube is about 0.25% of the diagonal: the bound asks for agreement to
// about one cell on average.
#include "umHausdorff.h"
#include "umKdTree.h"
#include "umProcessStats.h"
#include "umScreenedPoisson.h"
#include "umTriangleBVH.h"

#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <pcl/surface/poisson.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

namespace
{
um::TriangleMesh FromPcl(const pcl::PolygonMesh& mesh)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(mesh.cloud, cloud);
  um::TriangleMesh out;
  for (const auto& p : cloud.points)
  {
    out.points.emplace_back(p.x, p.y, p.z);
  }
  for (const auto& poly : mesh.polygons)
  {
    for (std::size_t k = 1; k + 1 < poly.vertices.size(); ++k)
    {
      out.triangles.push_back(
        { static_cast<std::int32_t>(poly.vertices[0]), static_cast<std::int32_t>(poly.vertices[k]),
          static_cast<std::int32_t>(poly.vertices[k + 1]) });
    }
  }
  return out;
}

double Percentile(std::vector<double> v, double q)
{
  if (v.empty())
  {
    return 0;
  }
  const std::size_t k = static_cast<std::size_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}
}

int main(int argc, char* argv[])
{
  std::string file, backend;
  bool check = false;
  int depth = 8;
  double spn = 1.5;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--check")
      check = true;
    else if (a == "--backend" && i + 1 < argc)
      backend = argv[++i];
    else if (a == "--depth" && i + 1 < argc)
      depth = std::atoi(argv[++i]);
    else if (a == "--samples-per-node" && i + 1 < argc)
      spn = std::atof(argv[++i]);
    else if (file.empty() && a[0] != '-')
      file = a;
    else
    {
      std::cerr << "um_pcl_poisson_compare: error: unexpected argument " << a << std::endl;
      return 2;
    }
  }
  if (file.empty() || (!check && backend != "pcl" && backend != "urbanmesh"))
  {
    std::cerr << "usage: um_pcl_poisson_compare (--check | --backend pcl|urbanmesh) scan.ply "
                 "[--depth N] [--samples-per-node X]"
              << std::endl;
    return 2;
  }
  pcl::PointCloud<pcl::PointNormal>::Ptr cloud(new pcl::PointCloud<pcl::PointNormal>);
  if (pcl::io::loadPLYFile(file, *cloud) < 0 || cloud->empty())
  {
    std::cerr << "um_pcl_poisson_compare: error: cannot read " << file << std::endl;
    return 2;
  }
  std::vector<um::Vec3> points, normals;
  for (const auto& p : cloud->points)
  {
    points.emplace_back(p.x, p.y, p.z);
    normals.emplace_back(p.normal_x, p.normal_y, p.normal_z);
  }

  um::TriangleMesh ours, theirs;
  double tOurs = 0, tTheirs = 0;
  if (check || backend == "urbanmesh")
  {
    const auto t0 = std::chrono::steady_clock::now();
    um::PoissonOptions options;
    options.depth = depth;
    options.samplesPerNode = spn;
    ours = um::reconstructScreenedPoisson(points, normals, options).mesh;
    tOurs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("urbanmesh: depth %d spn %.2f: %zu vertices, %zu faces, %.2f s, peak %.0f MB\n",
      depth, spn, ours.points.size(), ours.triangles.size(), tOurs, um::peakResidentKiB() / 1024.0);
  }
  if (check || backend == "pcl")
  {
    const auto t0 = std::chrono::steady_clock::now();
    pcl::Poisson<pcl::PointNormal> poisson;
    poisson.setDepth(depth);
    poisson.setSamplesPerNode(static_cast<float>(spn));
    poisson.setInputCloud(cloud);
    pcl::PolygonMesh mesh;
    std::fflush(stdout);
    // pcl::Poisson prints "Vertex pair not in list" lines on stdout: keep them out of ours.
    const int saved = dup(1);
    if (FILE* devnull = std::freopen("/dev/null", "w", stdout))
    {
      (void)devnull;
    }
    poisson.reconstruct(mesh);
    std::fflush(stdout);
    dup2(saved, 1);
    close(saved);
    theirs = FromPcl(mesh);
    tTheirs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("pcl:       depth %d spn %.2f: %zu vertices, %zu faces, %.2f s, peak %.0f MB\n",
      depth, spn, theirs.points.size(), theirs.triangles.size(), tTheirs,
      um::peakResidentKiB() / 1024.0);
  }
  if (!check)
  {
    return 0;
  }

  // Where samples support both surfaces: vertices within 2 mean spacings of a sample.
  um::KdTree tree(points);
  double spacing = 0;
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  for (const um::Vec3& p : points)
  {
    tree.knn(p, 2, idx, d2);
    spacing += d2.size() > 1 ? std::sqrt(d2[1]) : 0.0;
  }
  spacing /= static_cast<double>(points.size());
  um::Vec3 lo = points[0], hi = points[0];
  for (const um::Vec3& p : points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diagonal = (hi - lo).norm();
  bool ok = !ours.triangles.empty() && !theirs.triangles.empty();
  auto compare = [&](const char* name, const um::TriangleMesh& from, const um::TriangleMesh& to)
  {
    std::vector<um::Vec3> near;
    for (const um::Vec3& v : from.points)
    {
      tree.knn(v, 1, idx, d2);
      if (!d2.empty() && std::sqrt(d2[0]) <= 2 * spacing)
      {
        near.push_back(v);
      }
    }
    const um::TriangleBVH bvh(to);
    const std::vector<double> d = um::pointDistances(near, bvh);
    double mean = 0;
    for (double x : d)
    {
      mean += x;
    }
    mean /= std::max<std::size_t>(1, d.size());
    const double p90 = Percentile(d, 0.9);
    std::printf("%s: %zu supported vertices, mean %.4f%%, p90 %.4f%%, max %.4f%% of the diagonal "
                "(%.2f m)\n",
      name, near.size(), 100 * mean / diagonal, 100 * p90 / diagonal,
      100 * (d.empty() ? 0 : *std::max_element(d.begin(), d.end())) / diagonal, diagonal);
    ok = ok && near.size() > from.points.size() / 10 && mean < 0.0025 * diagonal &&
      p90 < 0.01 * diagonal;
  };
  compare("urbanmesh -> pcl", ours, theirs);
  compare("pcl -> urbanmesh", theirs, ours);
  std::printf("time ratio pcl / urbanmesh: %.2f\n", tTheirs / std::max(1e-9, tOurs));
  std::printf("%s\n", ok ? "AGREE" : "DISAGREE");
  return ok ? 0 : 1;
}
