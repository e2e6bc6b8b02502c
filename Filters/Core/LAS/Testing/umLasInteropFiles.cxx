// Makes the files of the @loaders.gl/las comparison (test tool, not installed):
//   um_las_interop_files <scan.ply> <out dir>
// reads a binary little-endian PLY scan (x y z as float or double, other vertex properties
// skipped), gives every point synthetic LAS attributes (class 2 below the lowest metre, 1 for
// every 13th point, 6 otherwise; intensity, GPS time, RGB from the index), writes it as LAS 1.2
// in point formats 0-3 (f0.las ... f3.las), checks that our reader gives the scan back to the
// scale step, and writes what our reader read as fN.ref for the node script:
//   uint64 n, then n x (float64 x, y, z, uint8 class, uint16 intensity, uint16 r, g, b).
// Also f3.laz (the cloud of f3.las compressed, for the CLI's LAZ tests) and marked.laz: f0.las
// with laszip's compression bit set in the point format but no LASzip VLR (a bad LAZ).
#include "umLas.h"
#include "umLasTestFiles.h"
#include "umPlyXyz.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
  using namespace um::las;
  if (argc != 3)
  {
    std::fprintf(stderr, "usage: um_las_interop_files <scan.ply> <out dir>\n");
    return 2;
  }
  try
  {
    std::filesystem::create_directories(argv[2]);
    const PointCloud pc = umLasTest::scanCloud(argv[1]);
    const std::size_t n = pc.size();
    for (int f = 0; f <= 3; ++f)
    {
      const std::string las = std::string(argv[2]) + "/f" + std::to_string(f) + ".las";
      WriteOptions wo;
      wo.pointFormat = f;
      wo.crs = "EPSG:28992";
      writeLas(las, pc, wo);
      const LasFile back = readLas(las);
      if (back.points.size() != n || back.header.versionMinor != 2)
      {
        std::fprintf(
          stderr, "%s: read back %zu of %zu points\n", las.c_str(), back.points.size(), n);
        return 1;
      }
      std::ofstream ref(std::string(argv[2]) + "/f" + std::to_string(f) + ".ref", std::ios::binary);
      const std::uint64_t count = n;
      ref.write(reinterpret_cast<const char*>(&count), 8);
      for (std::size_t i = 0; i < n; ++i)
      {
        for (int a = 0; a < 3; ++a)
        {
          const double v = back.points.xyz[3 * i + a];
          if (std::abs(v - pc.xyz[3 * i + a]) > 0.0005 + 1e-9)
          {
            std::fprintf(stderr, "%s: point %zu axis %d is %.6f, the scan has %.6f\n", las.c_str(),
              i, a, v, pc.xyz[3 * i + a]);
            return 1;
          }
          ref.write(reinterpret_cast<const char*>(&v), 8);
        }
        ref.write(reinterpret_cast<const char*>(&back.points.classification[i]), 1);
        ref.write(reinterpret_cast<const char*>(&back.points.intensity[i]), 2);
        const std::uint16_t none[3] = { 0, 0, 0 };
        const std::uint16_t* rgb = back.points.rgb.empty() ? none : &back.points.rgb[3 * i];
        ref.write(reinterpret_cast<const char*>(rgb), 6);
      }
      std::printf("%s: %zu points, format %d\n", las.c_str(), n, f);
      if (f == 3)
      {
        writeLas(std::string(argv[2]) + "/f3.laz", pc, wo);
      }
    }
    std::vector<unsigned char> bytes = umLasTest::readBytes(std::string(argv[2]) + "/f0.las");
    bytes[104] = std::uint8_t(bytes[104] | 0x80);
    umLasTest::writeBytes(std::string(argv[2]) + "/marked.laz", bytes);
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "um_las_interop_files: %s\n", e.what());
    return 1;
  }
}
