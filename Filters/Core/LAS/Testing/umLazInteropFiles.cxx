// Makes the files of the laz-perf comparison (test tool, not installed):
//   um_laz_interop_files <out dir> <scan.ply>...
// For every scan (its points in file order, synthetic attributes as um_las_interop_files gives
// them) and for a synthetic cloud made to exercise the LAZ predictors (all 32 classes, every
// return pair, GPS time sequences, grey and coloured RGB; 120000 points, so chunks of 50000 and
// a partial last one; once more with chunks of 1000), writes NAME_fN.las and NAME_fN.laz for
// point formats 0-3 from the same cloud, and checks that our reader reads each .laz to exactly
// the points it reads from the .las, and writes our decoded records as NAME_fN.ours. node
// (compare_laz_perf.mjs) then checks that laz-perf decodes every .laz byte for byte to the .las
// records and to ours. Prints one line per pair.
//   um_laz_interop_files --records <in.laz> <out>   writes our decoded records of any LAZ file
//                                                   (for LAZ files made elsewhere)
#include "umLas.h"
#include "umLasTestFiles.h"
#include "umPlyXyz.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace um::las;

namespace
{
bool same(const PointCloud& a, const PointCloud& b)
{
  return a.xyz == b.xyz && a.classification == b.classification && a.intensity == b.intensity &&
    a.returnNumber == b.returnNumber && a.numberOfReturns == b.numberOfReturns &&
    a.gpsTime == b.gpsTime && a.rgb == b.rgb;
}

PointCloud scanCloud(const std::string& ply)
{
  PointCloud pc;
  const std::vector<double> xyz = umLasTest::readPlyXyz(ply);
  pc.xyz.assign(xyz.begin(), xyz.end());
  const std::size_t n = pc.size();
  double zlo = 1e300;
  for (std::size_t i = 0; i < n; ++i)
  {
    zlo = std::min(zlo, pc.xyz[3 * i + 2]);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    pc.classification.push_back(std::uint8_t(i % 13 == 0 ? 1 : pc.xyz[3 * i + 2] < zlo + 1.0 ? 2 : 6));
    pc.intensity.push_back(std::uint16_t((i * 37) % 65536));
    pc.returnNumber.push_back(std::uint8_t(1 + i % 3));
    pc.numberOfReturns.push_back(3);
    pc.gpsTime.push_back(100000.0 + 0.001 * double(i));
    for (int k = 0; k < 3; ++k)
    {
      pc.rgb.push_back(std::uint16_t((i * (k + 3) * 257) % 65536));
    }
  }
  return pc;
}

// Our decoded records of `laz`, as one file.
void writeRecords(const std::string& laz, const std::string& out)
{
  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  streamRecords(laz, 1 << 16, [&f](const unsigned char* r, std::size_t n, std::size_t len) {
    f.write(reinterpret_cast<const char*>(r), std::streamsize(n * len));
  });
  if (!f)
  {
    throw std::runtime_error("cannot write " + out);
  }
}

// Writes the pair, checks our reader; false on a difference.
bool pair(const std::string& base, PointCloud pc, int f, std::uint32_t chunk)
{
  if (f == 0 || f == 2)
  {
    pc.gpsTime.clear();
  }
  if (f < 2 || f == 6)
  {
    pc.rgb.clear();
  }
  if (f >= 6) // the extended fields: classes above 31, up to 15 returns
  {
    for (std::size_t i = 0; i < pc.size(); ++i)
    {
      if (i % 7 == 3)
      {
        pc.classification[i] = std::uint8_t(32 + (i * 13) % 224);
      }
      if (i % 11 == 5)
      {
        pc.numberOfReturns[i] = std::uint8_t(8 + i % 8);
        pc.returnNumber[i] = std::uint8_t(1 + (i / 11) % pc.numberOfReturns[i]);
      }
    }
  }
  WriteOptions wo;
  wo.pointFormat = f;
  wo.lazChunkPoints = chunk;
  wo.crs = "EPSG:28992";
  writeLas(base + ".las", pc, wo);
  writeLas(base + ".laz", pc, wo);
  const auto t0 = std::chrono::steady_clock::now();
  const LasFile z = readLas(base + ".laz");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const LasFile l = readLas(base + ".las");
  writeRecords(base + ".laz", base + ".ours");
  const bool ok = same(z.points, l.points) && z.points.size() == pc.size();
  std::printf("%s.laz: %zu points, format %d, chunks of %u, %ju bytes (LAS %ju): our decoder %s "
              "(%.1f M points/s)\n",
    base.c_str(), pc.size(), f, chunk, std::uintmax_t(std::filesystem::file_size(base + ".laz")),
    std::uintmax_t(std::filesystem::file_size(base + ".las")),
    ok ? "gives the LAS points" : "DIFFERS from the LAS", s > 0 ? double(pc.size()) / s / 1e6 : 0.0);
  return ok;
}
} // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: um_laz_interop_files <out dir> <scan.ply>...\n");
    return 2;
  }
  try
  {
    if (std::string(argv[1]) == "--records" && argc == 4)
    {
      writeRecords(argv[2], argv[3]);
      return 0;
    }
    const std::string dir = argv[1];
    std::filesystem::create_directories(dir);
    bool ok = true;
    for (int a = 2; a < argc; ++a)
    {
      const PointCloud pc = scanCloud(argv[a]);
      const std::string name = std::filesystem::path(argv[a]).stem().string();
      for (int f : { 0, 1, 2, 3, 6, 7, 8 })
      {
        ok = pair(dir + "/" + name + "_f" + std::to_string(f), pc, f, 50000) && ok;
      }
    }
    const PointCloud synth = umLasTest::lazCloud(120000, true, true);
    for (int f : { 0, 1, 2, 3, 6, 7, 8 })
    {
      ok = pair(dir + "/synthetic_f" + std::to_string(f), synth, f, 50000) && ok;
    }
    ok = pair(dir + "/synthetic_c1000_f3", synth, 3, 1000) && ok;
    ok = pair(dir + "/synthetic_c1000_f7", synth, 7, 1000) && ok;
    return ok ? 0 : 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "um_laz_interop_files: %s\n", e.what());
    return 1;
  }
}
