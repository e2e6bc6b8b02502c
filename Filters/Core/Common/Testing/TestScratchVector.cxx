// ScratchVec and reserveHuge: large blocks are whole aligned huge pages, contents survive
// growth, small blocks take the ordinary path.
#include "umScratchVector.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

TEST(ScratchVector, LargeBlocksAreAlignedAndKeepTheirContents)
{
  um::ScratchVec<std::uint32_t> v;
  for (std::uint32_t i = 0; i < 3000000; ++i) // grows through small and huge blocks
  {
    v.push_back(i * 7u);
  }
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % um::detail::kHugePage, 0u);
  for (std::uint32_t i = 0; i < v.size(); i += 9973)
  {
    ASSERT_EQ(v[i], i * 7u);
  }
  v.resize(10); // shrinking keeps the block, the values stay
  EXPECT_EQ(v[9], 63u);
  um::ScratchVec<std::uint32_t>().swap(v);
  EXPECT_EQ(v.capacity(), 0u);
}

TEST(ScratchVector, SmallBlocksAndOverAlignedTypes)
{
  struct alignas(64) Rec
  {
    double x[3];
  };
  um::ScratchVec<Rec> small(5);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small.data()) % 64, 0u);
  um::ScratchVec<Rec> large(40000); // 2.5 MB
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % um::detail::kHugePage, 0u);
  large[39999].x[2] = 1.5;
  EXPECT_EQ(large[39999].x[2], 1.5);
}

TEST(ScratchVector, ReserveHugeOnStdVector)
{
  std::vector<double> v;
  um::reserveHuge(v, 1000000);
  EXPECT_GE(v.capacity(), 1000000u);
  v.assign(1000000, 2.0);
  EXPECT_EQ(v[999999], 2.0);
}
