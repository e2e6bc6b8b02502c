// LAZ: the range coder and the integer coder round-trip every kind of value; LAZ files of
// formats 0-3 and 6-8 written by us read back to exactly the points of the same cloud written as
// LAS (several chunks, the last one partial, every class, multiple returns, GPS time sequences,
// colours); bad LAZ gives one LasError (a lying chunk table, a truncated chunk, an unknown
// compressor or item version, no LASzip VLR, a compressor that does not fit the format), and a
// mutation fuzz of LAZ files never crashes or hangs. The check against laz-perf is um_laz_perf.
#include "umLas.h"
#include "umLasTestFiles.h"
#include "umLazCoder.h"
#include "umLazItems.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace um::las;

namespace
{
using umLasTest::mentions;

std::string errorOf(const std::vector<unsigned char>& bytes)
{
  return umLasTest::errorOf(bytes, "bad.laz");
}

void expectSame(const PointCloud& a, const PointCloud& b, const std::string& what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_TRUE(a.xyz == b.xyz) << what;
  EXPECT_TRUE(a.classification == b.classification) << what;
  EXPECT_TRUE(a.intensity == b.intensity) << what;
  EXPECT_TRUE(a.returnNumber == b.returnNumber) << what;
  EXPECT_TRUE(a.numberOfReturns == b.numberOfReturns) << what;
  EXPECT_TRUE(a.gpsTime == b.gpsTime) << what;
  EXPECT_TRUE(a.rgb == b.rgb) << what;
}

// A LAZ file of format `f`, its bytes, and the same cloud read from LAS.
struct LazPair
{
  std::vector<unsigned char> laz;
  LasFile las;
};

LazPair writePair(int f, std::size_t n, std::uint32_t chunk)
{
  PointCloud pc = umLasTest::lazCloudOfFormat(n, f);
  if (f >= 6)
  {
    umLasTest::useExtendedFields(pc, 7, 3);
  }
  const std::string las = umLasTest::tempPath("pair.las");
  const std::string laz = umLasTest::tempPath("pair.laz");
  umLasTest::writeLasAndLaz(las, laz, pc, f, chunk);
  LazPair p;
  p.las = readLas(las);
  p.laz = umLasTest::readBytes(laz);
  std::remove(las.c_str());
  std::remove(laz.c_str());
  return p;
}
} // namespace

TEST(LazRangeCoder, EveryOperationRoundTrips)
{
  using namespace um::las::laz;
  std::mt19937 rng(1);
  struct Op
  {
    int kind;
    std::uint32_t a, b;
  };
  std::vector<Op> ops;
  const std::uint32_t sizes[] = { 2, 7, 16, 17, 64, 256, 516, 2048 };
  for (int i = 0; i < 200000; ++i)
  {
    const unsigned r = rng();
    const int kind = int(r % 5);
    if (kind == 0) // skewed bits
    {
      ops.push_back({ 0, 0, (rng() % 100) < 93 ? 0u : 1u });
    }
    else if (kind == 1) // symbols, skewed towards small values
    {
      const std::uint32_t m = (r >> 3) % 8;
      const std::uint32_t s = sizes[m];
      const std::uint32_t v =
        (rng() % 4 == 0) ? rng() % s : std::min<std::uint32_t>(s - 1, rng() % 3);
      ops.push_back({ 1, m, v });
    }
    else if (kind == 2)
    {
      const std::uint32_t bits = 1 + rng() % 32;
      ops.push_back(
        { 2, bits, bits == 32 ? std::uint32_t(rng()) : std::uint32_t(rng()) & ((1u << bits) - 1) });
    }
    else if (kind == 3)
    {
      ops.push_back({ 3, 0, std::uint32_t(rng()) & 0xFFFF });
    }
    else
    {
      ops.push_back({ 4, 0, std::uint32_t(rng()) });
    }
  }
  std::vector<std::uint8_t> bytes;
  {
    Encoder enc(bytes);
    BitModel bit;
    std::vector<SymbolModel> models;
    for (std::uint32_t s : sizes)
    {
      models.emplace_back(s, false);
    }
    for (const Op& o : ops)
    {
      switch (o.kind)
      {
        case 0:
          enc.encodeBit(bit, o.b);
          break;
        case 1:
          enc.encodeSymbol(models[o.a], o.b);
          break;
        case 2:
          enc.writeBits(o.a, o.b);
          break;
        case 3:
          enc.writeShort(o.b);
          break;
        default:
          enc.writeInt(o.b);
          break;
      }
    }
    enc.done();
  }
  Decoder dec(bytes.data(), bytes.data() + bytes.size());
  BitModel bit;
  std::vector<SymbolModel> models;
  for (std::uint32_t s : sizes)
  {
    models.emplace_back(s, true); // with the decoder's lookup tables
  }
  std::size_t wrong = 0;
  for (const Op& o : ops)
  {
    std::uint32_t v = 0;
    switch (o.kind)
    {
      case 0:
        v = dec.decodeBit(bit);
        break;
      case 1:
        v = dec.decodeSymbol(models[o.a]);
        break;
      case 2:
        v = dec.readBits(o.a);
        break;
      case 3:
        v = dec.readShort();
        break;
      default:
        v = dec.readInt();
        break;
    }
    wrong += v != o.b;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_EQ(dec.overrun(), 0u); // the stream's end padding covers the decoder's look-ahead
  // the skewed bits and symbols compress: the stream is smaller than their raw bits
  double rawBits = 0;
  for (const Op& o : ops)
  {
    rawBits += o.kind == 0 ? 1
      : o.kind == 1        ? std::log2(double(sizes[o.a]))
      : o.kind == 2        ? o.a
      : o.kind == 3        ? 16
                           : 32;
  }
  EXPECT_LT(8.0 * double(bytes.size()), rawBits);
}

TEST(LazIntegerCoder, ValuesAndExtremesRoundTrip)
{
  using namespace um::las::laz;
  std::mt19937 rng(2);
  const std::uint32_t widths[] = { 8, 16, 32 };
  for (std::uint32_t bits : widths)
  {
    std::vector<std::int32_t> preds, reals;
    const std::int64_t hi = bits == 32 ? 2147483647LL : (1LL << bits) - 1;
    const std::int64_t lo = bits == 32 ? -2147483648LL : 0;
    for (int i = 0; i < 50000; ++i)
    {
      std::int64_t p = lo + std::int64_t(rng() % std::uint64_t(hi - lo + 1));
      std::int64_t v = i % 3 == 0 ? p + int(rng() % 21) - 10
                                  : lo + std::int64_t(rng() % std::uint64_t(hi - lo + 1));
      if (i % 101 == 0)
      {
        v = i % 2 ? hi : lo; // the ends of the range, INT32_MIN / MAX included
      }
      v = std::min(hi, std::max(lo, v));
      preds.push_back(std::int32_t(p));
      reals.push_back(std::int32_t(v));
    }
    std::vector<std::uint8_t> bytes;
    {
      Encoder enc(bytes);
      IntegerCoder ic(bits, 3, false);
      for (std::size_t i = 0; i < preds.size(); ++i)
      {
        ic.compress(enc, preds[i], reals[i], std::uint32_t(i % 3));
      }
      enc.done();
    }
    Decoder dec(bytes.data(), bytes.data() + bytes.size());
    IntegerCoder ic(bits, 3, true);
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < preds.size(); ++i)
    {
      wrong += ic.decompress(dec, preds[i], std::uint32_t(i % 3)) != reals[i];
    }
    EXPECT_EQ(wrong, 0u) << bits << " bits";
  }
}

TEST(LazFile, EveryFormatReadsBackExactly)
{
  for (int f : { 0, 1, 2, 3, 6, 7, 8 })
  {
    for (std::uint32_t chunk : { 1u, 1000u, 50000u })
    {
      const std::size_t n = chunk == 1 ? 37 : 2600;
      const LazPair p = writePair(f, n, chunk);
      const std::string path = umLasTest::tempPath("rt.laz");
      umLasTest::writeBytes(path, p.laz);
      const LasFile z = readLas(path);
      EXPECT_TRUE(z.header.compressed);
      EXPECT_EQ(z.header.pointFormat, f);
      EXPECT_EQ(z.header.crs, "EPSG:28992");
      const std::string what = "format " + std::to_string(f) + " chunk " + std::to_string(chunk);
      expectSame(z.points, p.las.points, what);
      // streaming with a class filter gives the same points as the LAS
      ReadOptions ro;
      ro.classes = { 2, 6 };
      ro.chunkPoints = 333;
      PointCloud a, b;
      auto append = [](PointCloud& into)
      {
        return [&into](const PointCloud& c)
        {
          into.xyz.insert(into.xyz.end(), c.xyz.begin(), c.xyz.end());
          into.classification.insert(
            into.classification.end(), c.classification.begin(), c.classification.end());
          into.gpsTime.insert(into.gpsTime.end(), c.gpsTime.begin(), c.gpsTime.end());
        };
      };
      streamLas(path, ro, append(a));
      const std::string las = umLasTest::tempPath("rt.las");
      WriteOptions wo;
      wo.pointFormat = f;
      wo.compression = WriteOptions::Compression::None;
      writeLas(las, p.las.points, wo);
      streamLas(las, ro, append(b));
      EXPECT_GT(a.size(), 0u);
      EXPECT_TRUE(a.xyz == b.xyz && a.classification == b.classification && a.gpsTime == b.gpsTime)
        << what;
      std::remove(las.c_str());
      std::remove(path.c_str());
      // compression: the LAZ is well below the LAS
      if (chunk == 50000)
      {
        EXPECT_LT(p.laz.size(), n * formatTraits(f).minRecordLength / 2) << what;
      }
    }
  }
}

TEST(LazFile, EmptyCloudAndExtendedFieldsByTheirFormat)
{
  PointCloud none;
  const std::string path = umLasTest::tempPath("empty.laz");
  writeLas(path, none);
  EXPECT_EQ(readLas(path).points.size(), 0u);
  // a class above 31 makes the writer choose format 6: LAS 1.4 and the layered compressor
  PointCloud ext = umLasTest::lazCloud(100, false, false);
  ext.classification[3] = 64;
  EXPECT_EQ(writeLas(path, ext), 6);
  const LasFile back = readLas(path);
  EXPECT_EQ(back.header.versionMinor, 4);
  EXPECT_TRUE(back.header.compressed);
  EXPECT_EQ(back.points.classification, ext.classification);
  std::remove(path.c_str());
}

TEST(LazBadInput, EachProblemHasItsMessage)
{
  const LazPair p = writePair(3, 3000, 1000);
  const std::vector<unsigned char>& good = p.laz;
  ASSERT_EQ(errorOf(good), "");
  const std::uint32_t offsetToPoints = umLasTest::get<std::uint32_t>(good, 96);
  const std::int64_t tableAt = umLasTest::get<std::int64_t>(good, offsetToPoints);
  // the LASzip VLR follows the CRS VLR (GeoTIFF keys) after the 227-byte header
  std::size_t vlr = 227;
  vlr += 54 + umLasTest::get<std::uint16_t>(good, vlr + 20);
  ASSERT_EQ(std::string(reinterpret_cast<const char*>(good.data()) + vlr + 2), "laszip encoded");
  const std::size_t payload = vlr + 54;

  auto b = good; // chunk table offset past the end
  umLasTest::put<std::int64_t>(b, offsetToPoints, std::int64_t(good.size()) + 100);
  EXPECT_TRUE(mentions(errorOf(b), "chunk table offset")) << errorOf(b);

  b = good; // the chunk table claims more chunks than the points need
  umLasTest::put<std::uint32_t>(b, std::size_t(tableAt) + 4, 7);
  EXPECT_TRUE(mentions(errorOf(b), "lists 7 chunks")) << errorOf(b);

  b = good; // the chunk table's sizes run past it
  umLasTest::put<std::int64_t>(b, offsetToPoints, tableAt - 200);
  {
    const std::string e = errorOf(b);
    EXPECT_TRUE(mentions(e, "chunk table")) << e;
  }

  b = good; // the file cut inside the last chunk: the table is gone
  b.resize(std::size_t(tableAt) - 100);
  EXPECT_TRUE(mentions(errorOf(b), "chunk table offset")) << errorOf(b);

  b = good; // a chunk shorter than its points need: the header claims more points per chunk
  {
    // chunk size 1000 -> 3000: one chunk of 3000 points, the table must list 1
    umLasTest::put<std::uint32_t>(b, payload + 12, 3000);
    umLasTest::put<std::uint32_t>(b, std::size_t(tableAt) + 4, 1);
    const std::string e = errorOf(b);
    EXPECT_TRUE(mentions(e, "truncated or corrupt")) << e;
  }

  b = good; // unknown compressor
  umLasTest::put<std::uint16_t>(b, payload, 9);
  EXPECT_TRUE(mentions(errorOf(b), "unknown compressor (9")) << errorOf(b);
  EXPECT_TRUE(mentions(errorOf(b), "laszip -i in.laz -o out.las"));

  b = good; // item version 1 (LASzip 1.x)
  umLasTest::put<std::uint16_t>(b, payload + 34 + 4, 1);
  EXPECT_TRUE(mentions(errorOf(b), "POINT10 version 1")) << errorOf(b);

  b = good; // no LASzip VLR (its user id changed), the point format still says LAZ
  b[vlr + 2] = 'X';
  EXPECT_TRUE(mentions(errorOf(b), "no LASzip VLR")) << errorOf(b);

  b = good; // the layered compressor of formats 6-8 on format 3
  umLasTest::put<std::uint16_t>(b, payload, 3);
  {
    const std::string e = errorOf(b);
    EXPECT_TRUE(mentions(e, "layered compressor for point format 3")) << e;
    EXPECT_TRUE(mentions(e, "pdal translate")) << e;
  }

  b = good; // the point count of the header above the chunk table's
  umLasTest::put<std::uint32_t>(b, 107, 3001);
  EXPECT_TRUE(mentions(errorOf(b), "chunk")) << errorOf(b);
}

// Random mutations of LAZ files (header, VLRs, chunk data, chunk table): each reads (perhaps to
// wrong values: corrupt compressed data cannot always be told) or throws LasError.
TEST(LazBadInput, MutationFuzz)
{
  std::mt19937 rng(23);
  std::vector<std::vector<unsigned char>> bases;
  for (int f : { 0, 1, 2, 3, 6, 7, 8 })
  {
    bases.push_back(writePair(f, 700, 200).laz);
  }
  const umLasTest::FuzzCounts n = umLasTest::readMutations(
    "fuzz.laz", 1400, bases,
    [&rng](std::vector<unsigned char>& b)
    {
      const int edits = 1 + int(rng() % 3);
      for (int e = 0; e < edits && !b.empty(); ++e)
      {
        umLasTest::mutateAt(b, rng() % b.size(), rng, true);
      }
    },
    [](const std::vector<unsigned char>&, const LasFile& f)
    { EXPECT_LE(f.points.size(), std::size_t(700)); });
  EXPECT_EQ(n.read + n.refused, n.cases);
  EXPECT_GT(n.refused, 0);
  EXPECT_GT(n.read, 0);
  std::printf("[ fuzz ] %d mutated LAZ files: %d read, %d refused with a LasError\n", n.cases,
    n.read, n.refused);
}
