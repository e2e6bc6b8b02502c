// Makes the files of the laz-perf comparison (test tool, not installed):
//   um_laz_interop_files <out dir> <scan.ply>...
// For every scan (its points in file order, synthetic attributes as um_las_interop_files gives
// them) and for a synthetic cloud made to exercise the LAZ predictors (all 32 classes, every
// return pair, GPS time sequences, grey and coloured RGB; 120000 points, so chunks of 50000 and
// a partial last one; once more with chunks of 1000), writes NAME_fN.las and NAME_fN.laz for
// point formats 0-3 and 6-8 from the same cloud (6-8 with classes above 31 and up to 15
// returns); fields_fN.las/.laz vary also the fields PointCloud does not carry (flags, scan
// angle, user data, source id, scanner channel, NIR), compressed from the records by our chunk
// encoder; and checks that our reader reads each .laz to exactly
// the points it reads from the .las, and writes our decoded records as NAME_fN.ours. node
// (compare_laz_perf.mjs) then checks that laz-perf decodes every .laz byte for byte to the .las
// records and to ours. Prints one line per pair.
//   um_laz_interop_files --records <in.laz> <out>   writes our decoded records of any LAZ file
//                                                   (for LAZ files made elsewhere)
#include "umLas.h"
#include "umLasTestFiles.h"
#include "umLaz.h"
#include "umPlyXyz.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <random>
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

// Our decoded records of `laz`, as one file.
void writeRecords(const std::string& laz, const std::string& out)
{
  std::ofstream f(out, std::ios::binary | std::ios::trunc);
  streamRecords(laz, 1 << 16,
    [&f](const unsigned char* r, std::size_t n, std::size_t len)
    { f.write(reinterpret_cast<const char*>(r), std::streamsize(n * len)); });
  if (!f)
  {
    throw std::runtime_error("cannot write " + out);
  }
}

// The fields PointCloud does not carry (scan direction, edge, flags, scan angle, user data,
// point source id; 6-8 also the scanner channel and NIR) varied in the records of our LAS file
// `las` (in runs, as in real scans), then the same records compressed into `laz` by our chunk
// encoder: LAS and LAZ of every field, for the byte-exact comparison.
bool fieldsPair(const std::string& base, int f)
{
  PointCloud pc = umLasTest::lazCloudOfFormat(60000, f);
  WriteOptions wo;
  wo.pointFormat = f;
  wo.compression = WriteOptions::Compression::None;
  writeLas(base + ".las", pc, wo);
  std::vector<unsigned char> b = umLasTest::readBytes(base + ".las");
  const std::uint32_t otp = umLasTest::get<std::uint32_t>(b, 96);
  const std::uint16_t len = umLasTest::get<std::uint16_t>(b, 105);
  const std::size_t n = pc.size();
  std::mt19937 rng(std::uint32_t(f) + 5);
  unsigned run = 0, flags = 0, user = 0, channel = 0, nir = 0;
  int angle = 0, source = 1;
  for (std::size_t i = 0; i < n; ++i)
  {
    unsigned char* r = b.data() + otp + i * len;
    if (run == 0)
    {
      run = 1 + rng() % 400;
      flags = rng();
      user = rng() % 7 == 0 ? rng() : user;
      source = rng() % 3 == 0 ? int(rng() % 65536) : source;
      channel = rng() % 4 == 0 ? rng() % 4 : channel;
    }
    --run;
    angle = rng() % 5 == 0 ? angle + int(rng() % 5) - 2 : angle;
    nir = rng() % 3 == 0 ? (nir + rng() % 300) % 65536 : nir;
    if (f <= 3)
    {
      r[14] = std::uint8_t((r[14] & 0x3F) | ((flags & 3) << 6));
      r[15] = std::uint8_t((r[15] & 0x1F) | ((flags >> 2) & 0xE0));
      r[16] = std::uint8_t(std::int8_t(std::max(-90, std::min(90, angle))));
      r[17] = std::uint8_t(user);
      umLasTest::put<std::uint16_t>(b, otp + i * len + 18, std::uint16_t(source));
    }
    else
    {
      r[15] = std::uint8_t((flags & 0x0F) | (channel << 4) | (flags & 0xC0));
      r[17] = std::uint8_t(user);
      umLasTest::put<std::int16_t>(b, otp + i * len + 18, std::int16_t(angle * 100));
      umLasTest::put<std::uint16_t>(b, otp + i * len + 20, std::uint16_t(source));
      if (f == 8)
      {
        umLasTest::put<std::uint16_t>(b, otp + i * len + 36, std::uint16_t(nir));
      }
    }
  }
  // Three extra bytes after the standard fields (the BYTE items): a counter, a run-wise value,
  // a constant.
  {
    const std::uint16_t wide = std::uint16_t(len + 3);
    std::vector<unsigned char> w(b.begin(), b.begin() + otp);
    umLasTest::put<std::uint16_t>(w, 105, wide);
    for (std::size_t i = 0; i < n; ++i)
    {
      const unsigned char* r = b.data() + otp + i * len;
      w.insert(w.end(), r, r + len);
      w.push_back(std::uint8_t(i));
      w.push_back(std::uint8_t((i / 300) * 37));
      w.push_back(0x5A);
    }
    b.swap(w);
  }
  const std::uint16_t rec = std::uint16_t(len + 3);
  umLasTest::writeBytes(base + ".las", b);
  // The LAZ: header and VLRs of the LAS, LASzip's VLR, the chunks, the chunk table.
  laz::Vlr v;
  v.items = laz::itemsOfFormat(f, 3);
  if (f >= 6)
  {
    v.compressor = 3;
    v.versionMajor = 3;
    v.versionMinor = 4;
    v.revision = 3;
  }
  const std::vector<unsigned char> vlr = laz::vlrRecord(v);
  std::vector<std::uint8_t> out(b.begin(), b.begin() + otp);
  out.insert(out.end(), vlr.begin(), vlr.end());
  out[104] = std::uint8_t(out[104] | 0x80);
  umLasTest::put<std::uint32_t>(out, 100, umLasTest::get<std::uint32_t>(b, 100) + 1);
  umLasTest::put<std::uint32_t>(out, 96, otp + std::uint32_t(vlr.size()));
  const std::size_t tableOffsetAt = out.size();
  out.resize(out.size() + 8, 0);
  laz::ChunkEncoder enc(v.items);
  std::vector<std::uint64_t> sizes;
  std::size_t chunkStart = out.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    enc.add(b.data() + otp + i * rec);
    if ((i + 1) % v.chunkSize == 0 || i + 1 == n)
    {
      enc.finish(out);
      sizes.push_back(out.size() - chunkStart);
      chunkStart = out.size();
    }
  }
  umLasTest::put<std::int64_t>(out, tableOffsetAt, std::int64_t(out.size()));
  const std::vector<std::uint8_t> table = laz::chunkTable(sizes);
  out.insert(out.end(), table.begin(), table.end());
  umLasTest::writeBytes(base + ".laz", out);
  writeRecords(base + ".laz", base + ".ours");
  const std::vector<unsigned char> ours = umLasTest::readBytes(base + ".ours");
  const bool ok = ours.size() == n * rec && std::equal(ours.begin(), ours.end(), b.begin() + otp);
  std::printf("%s.laz: %zu points, format %d, every field varied (flags, scan angle, user data, "
              "source id%s, 3 extra bytes): our decoder %s\n",
    base.c_str(), n, f,
    f == 8     ? ", scanner channel, NIR"
      : f >= 6 ? ", scanner channel"
               : "",
    ok ? "gives the LAS records byte for byte" : "DIFFERS from the LAS records");
  return ok;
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
  if (f >= 6)
  {
    umLasTest::useExtendedFields(pc, 11, 5);
  }
  umLasTest::writeLasAndLaz(base + ".las", base + ".laz", pc, f, chunk);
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
    ok ? "gives the LAS points" : "DIFFERS from the LAS",
    s > 0 ? double(pc.size()) / s / 1e6 : 0.0);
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
      const PointCloud pc = umLasTest::scanCloud(argv[a]);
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
    for (int f : { 0, 1, 2, 3, 6, 7, 8 })
    {
      ok = fieldsPair(dir + "/fields_f" + std::to_string(f), f) && ok;
    }
    return ok ? 0 : 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "um_laz_interop_files: %s\n", e.what());
    return 1;
  }
}
