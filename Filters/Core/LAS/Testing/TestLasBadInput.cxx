// Bad input: each case gives one LasError whose message says what is wrong; a mutation fuzz
// gives either a file or a LasError, never a crash or an allocation beyond the file's size.
#include "umLas.h"
#include "umLasTestFiles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

using namespace um::las;

namespace
{
using umLasTest::mentions;

// The message of readLas() on `bytes`, or "" if it read.
std::string errorOf(const std::vector<unsigned char>& bytes, const std::string& name = "bad.las")
{
  return umLasTest::errorOf(bytes, name);
}

std::vector<unsigned char> good()
{
  return umLasTest::rawLas(2, 3, 34, 100);
}
const std::size_t kOffsetToPoints = 227 + 54 + 32;
} // namespace

TEST(LasBadInput, GoodBaseReads)
{
  EXPECT_EQ(errorOf(good()), "");
}

TEST(LasBadInput, EachProblemHasItsMessage)
{
  auto b = good();
  b[0] = 'X';
  EXPECT_TRUE(mentions(errorOf(b), "no 'LASF' signature")) << errorOf(b);

  EXPECT_TRUE(mentions(errorOf({ 'L', 'A' }), "no 'LASF' signature"));
  b = good();
  b.resize(100);
  EXPECT_TRUE(mentions(errorOf(b), "ends inside the LAS header"));

  b = good();
  b.resize(b.size() - 10); // the last record is cut
  EXPECT_TRUE(mentions(errorOf(b), "truncated: the header says 100 points")) << errorOf(b);

  b = good();
  umLasTest::put<std::uint32_t>(b, 107, 4000000000u); // point count larger than the file
  EXPECT_TRUE(mentions(errorOf(b), "truncated: the header says 4000000000 points"));

  b = umLasTest::rawLas(4, 6, 30, 10);
  umLasTest::put<std::uint64_t>(b, 247, std::uint64_t(1) << 62); // 1.4's 64-bit count
  EXPECT_TRUE(mentions(errorOf(b), "truncated: the header says"));

  b = good();
  umLasTest::put<std::uint16_t>(b, 105, 28); // format 3 needs 34
  EXPECT_TRUE(mentions(errorOf(b), "shorter than point format 3 needs (34 bytes)"));

  b = good();
  b[104] = 11;
  EXPECT_TRUE(mentions(errorOf(b), "unknown point data format 11"));

  b = good();
  b[25] = 7;
  EXPECT_TRUE(mentions(errorOf(b), "LAS version 1.7 is not supported"));

  b = good();
  umLasTest::put<std::uint16_t>(b, 227 + 20, 5000); // VLR longer than the space before points
  EXPECT_TRUE(mentions(errorOf(b), "VLR 1 of 1 runs past the start of the point data"));

  b = good();
  umLasTest::put<std::uint32_t>(b, 100, 40); // 40 VLRs announced
  EXPECT_TRUE(mentions(errorOf(b), "VLR 2 of 40 runs past"));

  b = good();
  umLasTest::put<std::uint32_t>(b, 96, 100); // points "inside" the header
  EXPECT_TRUE(mentions(errorOf(b), "lies inside the header"));

  b = good();
  umLasTest::put<std::uint32_t>(b, 96, 1u << 30);
  EXPECT_TRUE(mentions(errorOf(b), "past the end of the file"));

  b = good();
  umLasTest::put<double>(b, 139, 0.0); // y scale
  EXPECT_TRUE(mentions(errorOf(b), "the y scale is zero or not finite"));

  b = good();
  umLasTest::put<double>(b, 147, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(mentions(errorOf(b), "the z scale is zero or not finite"));

  b = good();
  umLasTest::put<double>(b, 131, 1e300); // finite, but X * scale is not
  EXPECT_TRUE(mentions(errorOf(b), "non-finite coordinates"));

  b = good();
  umLasTest::put<double>(b, 155, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(mentions(errorOf(b), "the x offset is not finite"));

  b = umLasTest::rawLas(4, 6, 30, 10);
  umLasTest::put<std::uint32_t>(b, 243, 2); // EVLRs where there is no file
  umLasTest::put<std::uint64_t>(b, 235, b.size() - 20);
  EXPECT_TRUE(mentions(errorOf(b), "EVLR 1 of 2 lies outside the file"));

  EXPECT_TRUE(mentions(
    []
    {
      try
      {
        readLas("/nonexistent/dir/x.las");
      }
      catch (const LasError& e)
      {
        return std::string(e.what());
      }
      return std::string();
    }(),
    "cannot open"));
}

TEST(LasBadInput, LazMarksWithoutLaszipData)
{
  auto b = good();
  b[104] = 3 | 0x80; // laszip's compression bit, but no LASzip VLR
  std::string e = errorOf(b, "x.laz");
  EXPECT_TRUE(mentions(e, "no LASzip VLR")) << e;

  b = good();
  b[104] = 3 | 0xC0; // both bits: an old experimental variant
  EXPECT_TRUE(mentions(errorOf(b), "both compression bits")) << errorOf(b);

  b = good(); // no bits, but a VLR named laszip's that holds something else
  std::memcpy(b.data() + 227 + 2, "laszip encoded\0", 16);
  umLasTest::put<std::uint16_t>(b, 227 + 18, 22204);
  e = errorOf(b);
  EXPECT_TRUE(mentions(e, "LASzip VLR") || mentions(e, "LAZ")) << e;
}

// Random mutations of valid files of several formats: each must read or throw LasError.
// The header checks bound every allocation by the file size, so no case can ask for more.
TEST(LasBadInput, MutationFuzz)
{
  std::mt19937 rng(19);
  const std::vector<std::vector<unsigned char>> bases = { umLasTest::rawLas(2, 3, 34, 50),
    umLasTest::rawLas(4, 7, 36, 50), umLasTest::rawLas(0, 0, 20, 50),
    umLasTest::rawLas(3, 5, 63, 20) };
  const umLasTest::FuzzCounts n = umLasTest::readMutations(
    "fuzz.las", 1500, bases,
    [&rng](std::vector<unsigned char>& b)
    {
      const int edits = 1 + int(rng() % 4);
      for (int e = 0; e < edits && !b.empty(); ++e)
      {
        // mostly in the header and the VLR, where the sizes and offsets are
        const std::size_t span = (rng() % 4 == 0) ? b.size() : std::min<std::size_t>(b.size(), 400);
        umLasTest::mutateAt(b, rng() % span, rng, false);
      }
    },
    [](const std::vector<unsigned char>& b, const LasFile& f)
    { EXPECT_LE(f.points.size() * f.header.recordLength, b.size()); });
  EXPECT_EQ(n.read + n.refused, n.cases);
  EXPECT_GT(n.refused, 0);
  EXPECT_GT(n.read, 0);
  std::printf(
    "[ fuzz ] %d mutated files: %d read, %d refused with a LasError\n", n.cases, n.read, n.refused);
}
