// umProcessStats.h: the resident-memory figures move with what the process touches.
#include "umProcessStats.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>

namespace
{
#ifdef __linux__
TEST(ProcessStats, PeakFollowsTouchedMemory)
{
  const long rss0 = um::residentKiB(), peak0 = um::peakResidentKiB();
  ASSERT_GT(rss0, 0);
  ASSERT_GE(peak0, rss0);
  constexpr std::size_t kBytes = 64u << 20;
  {
    std::unique_ptr<char[]> block(new char[kBytes]);
    std::memset(block.get(), 1, kBytes); // touched pages are resident
    EXPECT_GE(um::residentKiB(), rss0 + 60 * 1024);
    EXPECT_GE(um::peakResidentKiB(), rss0 + 60 * 1024);
    volatile char sink = block[kBytes / 2];
    (void)sink;
  }
  // The block is unmapped on free (glibc maps blocks this large), RSS falls, the peak stays.
  EXPECT_LT(um::residentKiB(), rss0 + 30 * 1024);
  EXPECT_GE(um::peakResidentKiB(), rss0 + 60 * 1024);
  if (um::resetPeakResident())
  {
    EXPECT_LT(um::peakResidentKiB(), rss0 + 30 * 1024);
  }
}
#endif

TEST(ProcessStats, CpuSecondsGrow)
{
  const double c0 = um::cpuSeconds();
  volatile double x = 0;
  for (int k = 0; k < 20000 && um::cpuSeconds() < c0 + 0.02; ++k) // bounded: 0 = unknown
    for (int i = 0; i < 100000; ++i)
      x = x + 1e-9 * i;
  EXPECT_GE(um::cpuSeconds(), c0 + 0.02);
  EXPECT_EQ(um::procStatusKiB("NoSuchKey"), -1);
}
} // namespace
