// Fixtures of the tiled-pipeline tests: a scratch folder removed on exit, the synthetic
// building scan at UTM-size coordinates as x y z nx ny nz text, and the small run's options.
#pragma once

#include "umSyntheticBuilding.h"
#include "umTiledPipeline.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace umtest
{
/// A fresh folder under the temp directory (per process, so parallel ctest runs do not collide).
struct ScratchDir
{
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
    : path(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid())))
  {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() { std::filesystem::remove_all(path); }
};

/// The building (12 x 8 m) shifted to UTM-size coordinates, written as dir/scan.xyz.
inline std::string writeBuildingScan(const std::filesystem::path& dir)
{
  const um::PointCloud scan = um::sampleSurface(um::makeSyntheticBuilding(), 0.12, 0.005, 7);
  const std::string path = (dir / "scan.xyz").string();
  std::ofstream f(path);
  f.precision(12);
  for (std::size_t i = 0; i < scan.points.size(); ++i)
  {
    const um::Vec3& p = scan.points[i];
    const um::Vec3& n = scan.normals[i];
    f << p.x() + 85000.3 << " " << p.y() + 445000.2 << " " << p.z() << " " << n.x() << " " << n.y()
      << " " << n.z() << "\n";
  }
  return path;
}

/// The options of a fast run on that scan: 2 x 2 tiles of 7 m, depth 7, 20% of the faces kept.
inline um::tiles::TiledPipelineOptions smallTiledRun(
  const std::filesystem::path& scratch, const std::filesystem::path& merged)
{
  um::tiles::TiledPipelineOptions o;
  o.tiling.tileSize = 7;
  o.tiling.margin = 1.5;
  o.scratchDir = scratch.string();
  o.merged = merged.string();
  o.poisson.depth = 7;
  o.keep = 0.2;
  o.poisson.threads = o.decimate.threads = o.featureOptions.threads = 2;
  return o;
}
} // namespace umtest
