// Round trips through umLasWriter/umLasReader in every written format, the streaming filters,
// and hand-built files of every LAS version and point format 0-10.
#include "umLas.h"
#include "umLasTestFiles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace um::las;

namespace
{
struct Case
{
  int format;
  bool gps, rgb, extended;
};

void expectSameAttributes(const PointCloud& a, std::size_t i, const PointCloud& b, std::size_t j)
{
  EXPECT_EQ(a.classification[i], b.classification[j]);
  EXPECT_EQ(a.intensity[i], b.intensity[j]);
  EXPECT_EQ(a.returnNumber[i], b.returnNumber[j]);
  EXPECT_EQ(a.numberOfReturns[i], b.numberOfReturns[j]);
  if (!a.gpsTime.empty())
  {
    EXPECT_EQ(a.gpsTime[i], b.gpsTime[j]); // stored as a double: exact
  }
  if (!a.rgb.empty())
  {
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(a.rgb[3 * i + k], b.rgb[3 * j + k]);
    }
  }
}
} // namespace

TEST(LasRoundTrip, EveryWrittenFormatReadsBackExactly)
{
  const Case cases[] = { { 0, false, false, false }, { 1, true, false, false },
    { 2, false, true, false }, { 3, true, true, false }, { 6, true, false, true },
    { 7, true, true, true }, { 8, true, true, true } };
  for (const Case& c : cases)
  {
    SCOPED_TRACE("format " + std::to_string(c.format));
    const PointCloud in = umLasTest::syntheticCloud(70001, c.gps, c.rgb, c.extended);
    const std::string path = umLasTest::tempPath("rt" + std::to_string(c.format) + ".las");
    WriteOptions wo;
    wo.crs = "EPSG:28992+5709";
    wo.pointFormat = c.format == 8 ? 8 : -1; // 8 (NIR) is never chosen automatically
    EXPECT_EQ(writeLas(path, in, wo), c.format);
    const LasFile out = readLas(path);
    EXPECT_EQ(out.header.pointFormat, c.format);
    EXPECT_EQ(out.header.versionMinor, c.extended ? 4 : 2);
    EXPECT_EQ(out.header.crs, "EPSG:28992+5709");
    ASSERT_EQ(out.points.size(), in.size());
    EXPECT_EQ(out.points.gpsTime.empty(), !c.gps);
    EXPECT_EQ(out.points.rgb.empty(), !c.rgb);
    for (std::size_t i = 0; i < in.size(); ++i)
    {
      for (int a = 0; a < 3; ++a)
      {
        // to the scale step: the input lies on the 1 mm grid, so the error is rounding only
        ASSERT_NEAR(out.points.xyz[3 * i + a], in.xyz[3 * i + a], 1e-6) << "point " << i;
      }
      expectSameAttributes(in, i, out.points, i);
    }
    // The header bounds are the data's.
    for (int a = 0; a < 3; ++a)
    {
      double lo = 1e300, hi = -1e300;
      for (std::size_t i = 0; i < in.size(); ++i)
      {
        lo = std::min(lo, in.xyz[3 * i + a]);
        hi = std::max(hi, in.xyz[3 * i + a]);
      }
      EXPECT_NEAR(out.header.min[a], lo, 1e-6);
      EXPECT_NEAR(out.header.max[a], hi, 1e-6);
    }
    std::remove(path.c_str());
  }
}

TEST(LasRoundTrip, ForcedFormatsAndWktCrs)
{
  const PointCloud in = umLasTest::syntheticCloud(1000, true, true, false);
  const std::string path = umLasTest::tempPath("forced.las");
  const std::string wkt = "PROJCS[\"Amersfoort / RD New\",GEOGCS[\"Amersfoort\"]]";
  for (int f : { 0, 1, 2, 3, 6, 7, 8 })
  {
    WriteOptions wo;
    wo.pointFormat = f;
    wo.crs = wkt;
    wo.scale = { 0.0005, 0.0005, 0.0005 };
    EXPECT_EQ(writeLas(path, in, wo), f);
    const LasFile out = readLas(path);
    EXPECT_EQ(out.header.pointFormat, f);
    EXPECT_EQ(out.header.crs, wkt);
    ASSERT_EQ(out.points.size(), in.size());
    const FormatTraits t = formatTraits(f);
    EXPECT_EQ(out.points.gpsTime.size(), t.gpsTimeOffset >= 0 ? in.size() : 0u);
    EXPECT_EQ(out.points.rgb.size(), t.rgbOffset >= 0 ? 3 * in.size() : 0u);
    for (std::size_t i = 0; i < in.size(); ++i)
    {
      EXPECT_EQ(out.points.classification[i], in.classification[i]);
      EXPECT_NEAR(out.points.xyz[3 * i], in.xyz[3 * i], 0.00025 + 1e-9);
    }
  }
  std::remove(path.c_str());
}

TEST(LasRoundTrip, WriterRefusesWhatTheFormatCannotHold)
{
  PointCloud in = umLasTest::syntheticCloud(100, false, false, true); // classes > 31
  const std::string path = umLasTest::tempPath("refuse.las");
  WriteOptions wo;
  wo.pointFormat = 0;
  EXPECT_THROW(writeLas(path, in, wo), LasError);
  EXPECT_EQ(std::fopen(path.c_str(), "rb"), nullptr); // no half output
  EXPECT_EQ(std::fopen((path + ".part").c_str(), "rb"), nullptr);
  wo.pointFormat = 5;
  EXPECT_THROW(writeLas(path, in, wo), LasError);
  wo.pointFormat = -1;
  wo.scale = { 1e-12, 1e-12, 1e-12 }; // 85000 m / 1e-12 does not fit an int32
  EXPECT_THROW(writeLas(path, in, wo), LasError);
  in.intensity.pop_back();
  wo.scale = { 0.001, 0.001, 0.001 };
  EXPECT_THROW(writeLas(path, in, wo), LasError);
}

TEST(LasFilters, ClassesAndBoundsWhileStreaming)
{
  const PointCloud in = umLasTest::syntheticCloud(50000, true, true, false);
  const std::string path = umLasTest::tempPath("filters.las");
  writeLas(path, in);
  const std::array<double, 3> lo{ { 85020.0, 446010.0, -1.0 } };
  const std::array<double, 3> hi{ { 85070.0, 446080.0, 20.0 } };
  for (std::size_t chunk : { std::size_t(1), std::size_t(999), std::size_t(1) << 16 })
  {
    for (int mode = 0; mode < 4; ++mode)
    {
      ReadOptions ro;
      ro.chunkPoints = chunk;
      if (mode & 1)
      {
        ro.classes = { 2, 6 };
      }
      if (mode & 2)
      {
        ro.useBounds = true;
        ro.boundsMin = lo;
        ro.boundsMax = hi;
      }
      const LasFile all = readLas(path);
      const LasFile got = readLas(path, ro);
      std::size_t k = 0;
      for (std::size_t i = 0; i < all.points.size(); ++i)
      {
        const double* p = &all.points.xyz[3 * i];
        const int c = all.points.classification[i];
        bool keep = !(mode & 1) || c == 2 || c == 6;
        for (int a = 0; a < 3 && (mode & 2); ++a)
        {
          keep = keep && p[a] >= lo[a] && p[a] <= hi[a];
        }
        if (!keep)
        {
          continue;
        }
        ASSERT_LT(k, got.points.size());
        for (int a = 0; a < 3; ++a)
        {
          ASSERT_EQ(got.points.xyz[3 * k + a], p[a]);
        }
        expectSameAttributes(all.points, i, got.points, k);
        ++k;
      }
      EXPECT_EQ(k, got.points.size()) << "mode " << mode << " chunk " << chunk;
      EXPECT_GT(k, 0u);
      if (mode != 0)
      {
        EXPECT_LT(k, all.points.size());
      }
      EXPECT_EQ(got.points.gpsTime.size(), k);
      EXPECT_EQ(got.points.rgb.size(), 3 * k);
    }
  }
  ReadOptions none;
  none.classes = { 255 };
  EXPECT_EQ(readLas(path, none).points.size(), 0u);
  none.classes = { 300 };
  EXPECT_THROW(readLas(path, none), LasError);
  std::remove(path.c_str());
}

TEST(LasFilters, ProgressAndAbort)
{
  const PointCloud in = umLasTest::syntheticCloud(10000, false, false, false);
  const std::string path = umLasTest::tempPath("progress.las");
  writeLas(path, in);
  ReadOptions ro;
  ro.chunkPoints = 1000;
  std::vector<double> seen;
  ro.progress = [&](double f)
  {
    seen.push_back(f);
    return true;
  };
  readLas(path, ro);
  ASSERT_EQ(seen.size(), 11u);
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  ro.progress = [](double f) { return f < 0.5; };
  EXPECT_THROW(readLas(path, ro), um::Aborted);
  std::remove(path.c_str());
}

// Files built by hand from the specification's byte offsets, not by our writer.
TEST(LasHandBuilt, EveryVersionAndPointFormat)
{
  const std::uint32_t n = 300;
  for (int minor = 0; minor <= 4; ++minor)
  {
    for (int format = 0; format <= 10; ++format)
    {
      const bool extended = format >= 6;
      if (extended && minor < 4)
      {
        continue; // formats 6-10 are LAS 1.4's
      }
      for (int extra : { 0, 5 })
      {
        SCOPED_TRACE("LAS 1." + std::to_string(minor) + " format " + std::to_string(format) +
          " extra bytes " + std::to_string(extra));
        const FormatTraits t = formatTraits(format);
        const std::string path = umLasTest::tempPath("hand.las");
        umLasTest::writeBytes(path, umLasTest::rawLas(minor, format, t.minRecordLength + extra, n));
        const LasFile f = readLas(path);
        EXPECT_EQ(f.header.versionMinor, minor);
        EXPECT_EQ(f.header.pointFormat, format);
        EXPECT_EQ(f.header.crs, "EPSG:28992+5709");
        ASSERT_EQ(f.points.size(), n);
        const bool gps = format == 1 || format >= 3;
        const bool rgb =
          format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10;
        ASSERT_EQ(f.points.gpsTime.size(), gps ? n : 0u);
        ASSERT_EQ(f.points.rgb.size(), rgb ? 3 * n : 0u);
        for (std::uint32_t i = 0; i < n; ++i)
        {
          // 0.01 * integer + offset: compare with the same double expression
          ASSERT_EQ(f.points.xyz[3 * i], double(std::int32_t(i * 3)) * 0.01 + 1000.0);
          ASSERT_EQ(f.points.xyz[3 * i + 1], double(-std::int32_t(i)) * 0.01 + 2000.0);
          ASSERT_EQ(f.points.xyz[3 * i + 2], double(std::int32_t(i * 2)) * 0.01 + 300.0);
          ASSERT_EQ(f.points.intensity[i], 100 + i);
          ASSERT_EQ(f.points.classification[i], (i * 5) % (extended ? 256 : 32));
          ASSERT_EQ(f.points.returnNumber[i], 1 + i % 2);
          ASSERT_EQ(f.points.numberOfReturns[i], 2);
          if (gps)
          {
            ASSERT_EQ(f.points.gpsTime[i], 1000.0 + i / 4.0);
          }
          if (rgb)
          {
            ASSERT_EQ(f.points.rgb[3 * i], i);
            ASSERT_EQ(f.points.rgb[3 * i + 1], 2 * i);
            ASSERT_EQ(f.points.rgb[3 * i + 2], 3 * i);
          }
        }
        const std::array<double, 3> o = suggestedOrigin(f.header);
        EXPECT_EQ(o[0], std::round(1000.0 + 0.015 * n));
        std::remove(path.c_str());
      }
    }
  }
}

TEST(LasFilters, StreamingGivesTheSamePointsAsReading)
{
  const PointCloud in = umLasTest::syntheticCloud(20000, true, true, true);
  const std::string path = umLasTest::tempPath("stream.las");
  writeLas(path, in);
  for (std::size_t chunk : { std::size_t(1), std::size_t(777), std::size_t(1) << 16 })
  {
    for (bool byClass : { false, true })
    {
      ReadOptions ro;
      ro.chunkPoints = chunk;
      if (byClass)
      {
        ro.classes = { 6, 17 };
      }
      const LasFile whole = readLas(path, ro);
      std::vector<double> xyz, gps;
      std::vector<int> cls, rgb;
      std::size_t calls = 0;
      const Header h = streamLas(path, ro,
        [&](const PointCloud& c)
        {
          ++calls;
          EXPECT_GT(c.size(), 0u);
          EXPECT_LE(c.size(), chunk);
          xyz.insert(xyz.end(), c.xyz.begin(), c.xyz.end());
          gps.insert(gps.end(), c.gpsTime.begin(), c.gpsTime.end());
          cls.insert(cls.end(), c.classification.begin(), c.classification.end());
          rgb.insert(rgb.end(), c.rgb.begin(), c.rgb.end());
        });
      EXPECT_EQ(h.pointCount, in.size());
      ASSERT_EQ(xyz.size(), whole.points.xyz.size());
      EXPECT_TRUE(std::equal(xyz.begin(), xyz.end(), whole.points.xyz.begin()));
      EXPECT_TRUE(std::equal(gps.begin(), gps.end(), whole.points.gpsTime.begin()));
      EXPECT_TRUE(std::equal(cls.begin(), cls.end(), whole.points.classification.begin()));
      EXPECT_TRUE(std::equal(rgb.begin(), rgb.end(), whole.points.rgb.begin()));
      EXPECT_GE(calls, (whole.points.size() + chunk - 1) / chunk);
    }
  }
  std::remove(path.c_str());
}
