#include "umKdTree.h"

#include <gtest/gtest.h>

TEST(KdTree, KnnAndRadiusOnAGrid)
{
  std::vector<um::Vec3> pts;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      for (int k = 0; k < 10; ++k)
        pts.emplace_back(i, j, k);
  um::KdTree tree(pts);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  tree.knn(um::Vec3(5, 5, 5), 7, idx, d2);
  ASSERT_EQ(idx.size(), 7u);
  EXPECT_EQ(d2[0], 0.0);
  EXPECT_EQ(pts[idx[0]], um::Vec3(5, 5, 5));
  for (int i = 1; i < 7; ++i)
  {
    EXPECT_DOUBLE_EQ(d2[i], 1.0); // the six face neighbours
  }
  std::vector<std::pair<std::uint32_t, double>> hits;
  tree.radius(um::Vec3(0, 0, 0), 1.0, hits);
  EXPECT_EQ(hits.size(), 1u); // only itself: the axis neighbours at exactly 1 are excluded
  tree.radius(um::Vec3(0, 0, 0), 1.01, hits);
  EXPECT_EQ(hits.size(), 4u);
  tree.knn(um::Vec3(0, 0, 0), 5000, idx, d2);
  EXPECT_EQ(idx.size(), 1000u);
}
