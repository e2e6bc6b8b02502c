// Test helpers: a synthetic cloud with every attribute, LAS files built byte by byte from the
// specification's offsets (independently of umLasWriter), for every version and format, and the
// file chores of the LAS tests and interop tools (scratch paths, bytes in and out, the error of
// a bad file, a mutation fuzz).
#pragma once

#include "umLas.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <unistd.h>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace umLasTest
{
/// A scratch file name, unique per process: builds of other checkouts run these tests at the
/// same time on the same machine.
inline std::string tempPath(const std::string& name)
{
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/um_las_test_" + std::to_string(getpid()) +
    "_" + name;
}

/// A cloud of `n` points on a 1 mm grid around (85000, 446000, 0) (RD New-like), attributes
/// varied per point; classes 2 (ground) and 6 (building) alternate with others.
inline um::las::PointCloud syntheticCloud(std::size_t n, bool gps, bool rgb, bool extended)
{
  um::las::PointCloud pc;
  for (std::size_t i = 0; i < n; ++i)
  {
    pc.xyz.push_back(85000.0 + 0.001 * double((i * 7919) % 100000));
    pc.xyz.push_back(446000.0 + 0.001 * double((i * 104729) % 100000));
    pc.xyz.push_back(-5.0 + 0.001 * double((i * 31) % 40000));
    const int classes[] = { 2, 6, 1, 6, 9, 2, 6, 17 };
    int c = classes[i % 8];
    if (extended && i % 11 == 0)
    {
      c = 64 + int(i % 100); // needs the 8-bit class of formats 6-10
    }
    pc.classification.push_back(std::uint8_t(c));
    pc.intensity.push_back(std::uint16_t((i * 37) % 65536));
    const int maxRet = extended ? 15 : 7;
    const int nr = 1 + int(i % maxRet);
    pc.numberOfReturns.push_back(std::uint8_t(nr));
    pc.returnNumber.push_back(std::uint8_t(1 + int(i % nr)));
    if (gps)
    {
      pc.gpsTime.push_back(1.0e8 + 0.000001 * double(i * 12345));
    }
    if (rgb)
    {
      pc.rgb.push_back(std::uint16_t((i * 3) % 65536));
      pc.rgb.push_back(std::uint16_t((i * 5 + 1) % 65536));
      pc.rgb.push_back(std::uint16_t((i * 7 + 2) % 65536));
    }
  }
  return pc;
}

template <typename T>
inline void put(std::vector<unsigned char>& b, std::size_t at, T v)
{
  if (b.size() < at + sizeof(T))
  {
    b.resize(at + sizeof(T), 0);
  }
  std::memcpy(b.data() + at, &v, sizeof(T));
}

/// The byte image of a LAS 1.`minor` file, point format `format`, records of `recordLength`
/// (>= the format's size; the rest is extra bytes, filled with 0xAB), scale 0.01, offset
/// (1000, 2000, 300). Point i: X=i*3, Y=-i, Z=i*2, intensity 100+i, class (i*5)%32 (or %256
/// for 6-10), return 1 + i%2 of 2, GPS 1000+i/4, RGB (i, 2i, 3i). A GeoTIFF keys VLR names
/// EPSG:28992+5709.
inline std::vector<unsigned char> rawLas(int minor, int format, int recordLength, std::uint32_t n)
{
  const int headerSize = minor >= 4 ? 375 : minor == 3 ? 235 : 227;
  std::vector<unsigned char> b(headerSize, 0);
  std::memcpy(b.data(), "LASF", 4);
  b[24] = 1;
  b[25] = std::uint8_t(minor);
  put<std::uint16_t>(b, 94, std::uint16_t(headerSize));
  // VLR: GeoKeyDirectory with 3 keys
  std::vector<std::uint16_t> keys = { 1, 1, 0, 3, 1024, 0, 1, 1, 3072, 0, 1, 28992, 4096, 0, 1,
    5709 };
  std::vector<unsigned char> vlr(54, 0);
  std::memcpy(vlr.data() + 2, "LASF_Projection", 15);
  put<std::uint16_t>(vlr, 18, 34735);
  put<std::uint16_t>(vlr, 20, std::uint16_t(2 * keys.size()));
  for (std::uint16_t k : keys)
  {
    put<std::uint16_t>(vlr, vlr.size(), k);
  }
  b.insert(b.end(), vlr.begin(), vlr.end());
  const std::uint32_t offsetToPoints = std::uint32_t(b.size());
  put<std::uint32_t>(b, 96, offsetToPoints);
  put<std::uint32_t>(b, 100, 1);
  b[104] = std::uint8_t(format);
  put<std::uint16_t>(b, 105, std::uint16_t(recordLength));
  const bool extended = format >= 6;
  put<std::uint32_t>(b, 107, extended ? 0u : n);
  const double scale = 0.01, off[3] = { 1000, 2000, 300 };
  for (int a = 0; a < 3; ++a)
  {
    put<double>(b, 131 + 8 * a, scale);
    put<double>(b, 155 + 8 * a, off[a]);
  }
  put<double>(b, 179, off[0] + 0.03 * n); // max x
  put<double>(b, 187, off[0]);            // min x
  put<double>(b, 195, off[1]);
  put<double>(b, 203, off[1] - 0.01 * n);
  put<double>(b, 211, off[2] + 0.02 * n);
  put<double>(b, 219, off[2]);
  if (minor >= 4)
  {
    put<std::uint64_t>(b, 247, n);
  }
  const bool gps = format == 1 || format >= 3;
  const bool rgb =
    format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
  for (std::uint32_t i = 0; i < n; ++i)
  {
    std::vector<unsigned char> r(recordLength, 0xAB);
    put<std::int32_t>(r, 0, std::int32_t(i * 3));
    put<std::int32_t>(r, 4, -std::int32_t(i));
    put<std::int32_t>(r, 8, std::int32_t(i * 2));
    put<std::uint16_t>(r, 12, std::uint16_t(100 + i));
    const int rn = 1 + int(i % 2), nr = 2;
    if (extended)
    {
      r[14] = std::uint8_t(rn | (nr << 4));
      r[15] = 0;
      r[16] = std::uint8_t((i * 5) % 256);
      r[17] = 0;
      put<std::int16_t>(r, 18, 0);
      put<std::uint16_t>(r, 20, 0);
      put<double>(r, 22, 1000.0 + i / 4.0);
      if (rgb)
      {
        put<std::uint16_t>(r, 30, std::uint16_t(i));
        put<std::uint16_t>(r, 32, std::uint16_t(2 * i));
        put<std::uint16_t>(r, 34, std::uint16_t(3 * i));
      }
      if (format == 8 || format == 10)
      {
        put<std::uint16_t>(r, 36, 7);
      }
    }
    else
    {
      // high bits set (synthetic/keypoint/withheld flags): must not leak into the class
      r[14] = std::uint8_t(rn | (nr << 3));
      r[15] = std::uint8_t(((i * 5) % 32) | 0xE0);
      r[16] = 0;
      r[17] = 0;
      put<std::uint16_t>(r, 18, 0);
      if (gps)
      {
        put<double>(r, 20, 1000.0 + i / 4.0);
      }
      if (rgb)
      {
        const int at = gps ? 28 : 20;
        put<std::uint16_t>(r, at, std::uint16_t(i));
        put<std::uint16_t>(r, at + 2, std::uint16_t(2 * i));
        put<std::uint16_t>(r, at + 4, std::uint16_t(3 * i));
      }
    }
    b.insert(b.end(), r.begin(), r.end());
  }
  return b;
}

// A cloud that exercises the LAZ predictors: runs of equal points and jumps, all 32 classes,
// every (return, number of returns) pair, scan-line GPS times with repeats, big jumps and
// interleaved sequences, grey and coloured RGB with single-byte changes.
inline um::las::PointCloud lazCloud(std::size_t n, bool gps, bool rgb)
{
  um::las::PointCloud pc;
  std::mt19937 rng(7);
  double x = 120000.0, y = 480000.0, z = 10.0;
  double t = 3.0e5, dt = 1e-5;
  double tOther = 9.0e8;
  for (std::size_t i = 0; i < n; ++i)
  {
    const unsigned r = rng();
    if (i % 97 == 0)
    {
      x += 500.0 * (double(r % 1000) / 1000.0 - 0.5); // a jump
    }
    else if (i % 5 != 0)
    {
      x += 0.001 * double(int(r % 200) - 50);
      y += 0.001 * double(int((r >> 8) % 100) - 50);
      z += 0.001 * double(int((r >> 16) % 600) - 300);
    }
    pc.xyz.push_back(x);
    pc.xyz.push_back(y);
    pc.xyz.push_back(z);
    pc.classification.push_back(std::uint8_t(i % 37 < 32 ? i % 37 : (i % 3 == 0 ? 6 : 2)));
    pc.intensity.push_back(std::uint16_t(i % 7 == 0 ? 65535 : (r >> 4) % 3000));
    const int nr = 1 + int((i / 3) % 7);
    pc.numberOfReturns.push_back(std::uint8_t(nr));
    pc.returnNumber.push_back(std::uint8_t(1 + int(i % std::size_t(nr))));
    if (gps)
    {
      if (i % 400 == 399)
      {
        t += 1.0e4; // a new sequence far away
      }
      else if (i % 3 != 0)
      {
        t += dt * double(1 + (i % 11 == 0 ? 7 : 0)); // multiples of the step
      }
      if (i % 50 == 25)
      {
        tOther += 0.5;
        pc.gpsTime.push_back(tOther); // another, interleaved sequence
      }
      else if (i % 123 == 0)
      {
        pc.gpsTime.push_back(t - 0.25); // backwards
      }
      else
      {
        pc.gpsTime.push_back(t);
      }
    }
    if (rgb)
    {
      std::uint16_t c[3];
      if (i % 4 == 0)
      {
        c[0] = c[1] = c[2] = std::uint16_t((i * 257) % 65536); // grey
      }
      else
      {
        c[0] = std::uint16_t((i * 3) % 65536);
        c[1] = std::uint16_t(i % 9 == 0 ? 0xFF00 : (i * 5 + 1) % 65536);
        c[2] = std::uint16_t((r >> 3) % 65536);
      }
      pc.rgb.insert(pc.rgb.end(), c, c + 3);
    }
  }
  return pc;
}

/// The little-endian value at `at` (0 past the end).
template <typename T>
inline T get(const std::vector<unsigned char>& b, std::size_t at)
{
  T v{};
  if (at + sizeof(T) <= b.size())
  {
    std::memcpy(&v, b.data() + at, sizeof(T));
  }
  return v;
}

inline void writeBytes(const std::string& path, const std::vector<unsigned char>& b)
{
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

/// The bytes of a file (empty if it cannot be read).
inline std::vector<unsigned char> readBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::vector<unsigned char>(
    (std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline bool mentions(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}

/// The message of readLas() on `bytes` written to the scratch file `name`, or "" if it read.
inline std::string errorOf(const std::vector<unsigned char>& bytes, const std::string& name)
{
  const std::string path = tempPath(name);
  writeBytes(path, bytes);
  std::string what;
  try
  {
    um::las::readLas(path);
  }
  catch (const um::las::LasError& e)
  {
    what = e.what();
  }
  std::remove(path.c_str());
  return what;
}

/// The cloud of lazCloud() with the attributes point format `f` holds.
inline um::las::PointCloud lazCloudOfFormat(std::size_t n, int f)
{
  const um::las::FormatTraits t = um::las::formatTraits(f);
  return lazCloud(n, t.gpsTimeOffset >= 0, t.rgbOffset >= 0);
}

/// What only formats 6-10 hold: classes above 31 (every 7th point from the 4th on) and up to
/// 15 returns (every `every`-th point from `first` on).
inline void useExtendedFields(um::las::PointCloud& pc, std::size_t every, std::size_t first)
{
  for (std::size_t i = 0; i < pc.size(); ++i)
  {
    if (i % 7 == 3)
    {
      pc.classification[i] = std::uint8_t(32 + (i * 13) % 224);
    }
    if (i % every == first)
    {
      pc.numberOfReturns[i] = std::uint8_t(8 + i % 8);
      pc.returnNumber[i] = std::uint8_t(1 + (i / every) % pc.numberOfReturns[i]);
    }
  }
}

/// Writes `pc` twice, as LAS to `las` and as LAZ to `laz` (paths ending in .las and .laz):
/// point format `f`, LAZ chunks of `chunk` points, CRS EPSG:28992.
inline void writeLasAndLaz(const std::string& las, const std::string& laz,
  const um::las::PointCloud& pc, int f, std::uint32_t chunk)
{
  um::las::WriteOptions wo;
  wo.pointFormat = f;
  wo.lazChunkPoints = chunk;
  wo.crs = "EPSG:28992";
  um::las::writeLas(las, pc, wo);
  um::las::writeLas(laz, pc, wo);
}

/// One random edit of `b` at `at`: a random byte, a flipped bit, 0xFF, (if `withZero`) 0, or
/// `b` cut to a random length.
inline void mutateAt(
  std::vector<unsigned char>& b, std::size_t at, std::mt19937& rng, bool withZero)
{
  const unsigned kinds = withZero ? 5 : 4;
  const unsigned kind = rng() % kinds;
  if (kind == kinds - 1)
  {
    b.resize(rng() % b.size());
  }
  else if (kind == 0)
  {
    b[at] = std::uint8_t(rng());
  }
  else if (kind == 1)
  {
    b[at] ^= std::uint8_t(1u << (rng() % 8));
  }
  else
  {
    b[at] = kind == 2 ? 0xFF : 0;
  }
}

/// What a mutation fuzz counted: every case either read or was refused with a LasError.
struct FuzzCounts
{
  int cases = 0, read = 0, refused = 0;
};

/// A mutation fuzz of readLas(): `rounds` times, a copy of the next of `bases` is changed by
/// `mutate(bytes)`, written to the scratch file `name` and read; `check(bytes, file)` sees what
/// read. Any exception but LasError escapes (a test failure).
template <class Mutate, class Check>
FuzzCounts readMutations(const std::string& name, int rounds,
  const std::vector<std::vector<unsigned char>>& bases, Mutate mutate, Check check)
{
  const std::string path = tempPath(name);
  FuzzCounts n;
  for (int round = 0; round < rounds; ++round)
  {
    std::vector<unsigned char> b = bases[std::size_t(round) % bases.size()];
    mutate(b);
    writeBytes(path, b);
    ++n.cases;
    try
    {
      const um::las::LasFile f = um::las::readLas(path);
      ++n.read;
      check(b, f);
    }
    catch (const um::las::LasError&)
    {
      ++n.refused;
    }
  }
  std::remove(path.c_str());
  return n;
}
} // namespace umLasTest
