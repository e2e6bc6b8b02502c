// Peer comparison for vtkStructureTensorFeatures (issue 4, stock flavour): PCL's
// HarrisKeypoint3D on the same points against the core's structure-tensor features.
//   um_pcl_harris_compare mesh_or_cloud.ply [--radius-factor F] [--out keypoints.xyz]
// Prints the counts, how many Harris keypoints lie within one mean spacing of a marked vertex,
// and how many marked vertices lie within the Harris radius of a keypoint. Not a test.
#include "umKdTree.h"
#include "umStructureTensorFeatures.h"

#include <pcl/io/ply_io.h>
#include <pcl/keypoints/harris_3d.h>
#include <pcl/point_types.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  std::string file, out;
  double factor = 2.0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--radius-factor" && i + 1 < argc)
      factor = std::atof(argv[++i]);
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (file.empty() && a[0] != '-')
      file = a;
    else
    {
      std::cerr << "um_pcl_harris_compare: error: unexpected argument " << a << std::endl;
      return 2;
    }
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  if (file.empty() || pcl::io::loadPLYFile(file, *cloud) < 0 || cloud->size() < 10)
  {
    std::cerr << "usage: um_pcl_harris_compare points.ply [--radius-factor F] [--out k.xyz]"
              << std::endl;
    return 2;
  }
  std::vector<um::Vec3> points;
  for (const auto& p : cloud->points)
  {
    points.emplace_back(p.x, p.y, p.z);
  }

  auto t0 = std::chrono::steady_clock::now();
  const um::FeatureResult ours = um::computeStructureTensorFeatures(points, um::FeatureOptions());
  const double tOurs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double h = ours.meanSpacing;

  t0 = std::chrono::steady_clock::now();
  pcl::HarrisKeypoint3D<pcl::PointXYZ, pcl::PointXYZI> harris;
  harris.setInputCloud(cloud);
  harris.setRadius(static_cast<float>(factor * h));
  harris.setNonMaxSupression(true);
  harris.setRefine(false);
  harris.setNumberOfThreads(2);
  pcl::PointCloud<pcl::PointXYZI> keypoints;
  harris.compute(keypoints);
  const double tHarris =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::vector<um::Vec3> marked, keys;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    if (ours.isFeature[i])
    {
      marked.push_back(points[i]);
    }
  }
  for (const auto& k : keypoints.points)
  {
    keys.emplace_back(k.x, k.y, k.z);
  }
  std::printf("%zu points, mean spacing %.4f\n", points.size(), h);
  std::printf("structure tensor: %zu features (%.1f%%), %.2f s\n", marked.size(),
    100.0 * marked.size() / points.size(), tOurs);
  std::printf("PCL HarrisKeypoint3D (radius %.2f x spacing, non-max suppression): %zu keypoints, "
              "%.2f s\n",
    factor, keys.size(), tHarris);
  if (marked.empty() || keys.empty())
  {
    return 0;
  }
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  const um::KdTree markedTree(marked), keyTree(keys);
  std::size_t keyNearMarked = 0, markedNearKey = 0;
  for (const um::Vec3& k : keys)
  {
    markedTree.knn(k, 1, idx, d2);
    keyNearMarked += !d2.empty() && d2[0] <= h * h;
  }
  const double r = factor * h;
  for (const um::Vec3& m : marked)
  {
    keyTree.knn(m, 1, idx, d2);
    markedNearKey += !d2.empty() && d2[0] <= r * r;
  }
  std::printf("Harris keypoints within one spacing of a marked vertex: %.1f%%\n",
    100.0 * keyNearMarked / keys.size());
  std::printf("marked vertices within the Harris radius of a keypoint: %.1f%%\n",
    100.0 * markedNearKey / marked.size());
  if (!out.empty())
  {
    std::ofstream o(out);
    for (const um::Vec3& k : keys)
    {
      o << k.x() << " " << k.y() << " " << k.z() << "\n";
    }
  }
  return 0;
}
