// DecimateOptions::releaseBlockedLines on a flat grid made in code whose feature edges are many
// isolated single edges with locked ends: their corners alone outnumber what a small face target
// can keep, so the line rules must be dropped to reach it.
#include "umDecimate.h"
#include "umDecimateTestUtil.h"

#include <gtest/gtest.h>

#include <vector>

namespace
{
constexpr int kCells = 40;

um::DecimateOptions linesOptions(const std::vector<std::array<std::int32_t, 2>>& edges,
  std::int64_t target, bool release, um::DecimateCost cost)
{
  um::DecimateOptions o;
  o.cost = cost;
  o.penalty = um::FeaturePenalty::Lines;
  o.featureEdges = edges;
  o.lockLineEnds = true;
  o.releaseBlockedLines = release;
  o.targetFaces = target;
  o.threads = 1;
  return o;
}

// Every fourth vertex in both directions starts a feature edge along x: 100 single edges, 200
// locked line ends.
std::vector<std::array<std::int32_t, 2>> isolatedEdges()
{
  std::vector<std::array<std::int32_t, 2>> edges;
  const auto id = [](int i, int j) { return static_cast<std::int32_t>(j * (kCells + 1) + i); };
  for (int j = 2; j < kCells; j += 4)
    for (int i = 2; i < kCells; i += 4)
      edges.push_back({ id(i, j), id(i + 1, j) });
  return edges;
}
} // namespace

class DecimateLinesRelease : public ::testing::TestWithParam<um::DecimateCost>
{
};

TEST_P(DecimateLinesRelease, DropsTheRulesOnlyWhenTheyHoldTheTargetOff)
{
  const um::TriangleMesh m =
    umtest::grid(kCells, kCells, 1.0, 1.0, [](double x, double y) { return 0.01 * x * y; });
  const auto edges = isolatedEdges();
  ASSERT_EQ(edges.size(), 100u);

  // 100 faces cannot hold 200 locked vertices: blocked without the release...
  const um::DecimateResult held = um::decimate(m, linesOptions(edges, 100, false, GetParam()));
  EXPECT_EQ(held.lineCorners, 200u);
  EXPECT_TRUE(held.targetNotReached);
  EXPECT_FALSE(held.linesReleased);
  EXPECT_GT(held.mesh.triangles.size(), 100u);
  // ...and the locked corners kept their input positions.
  std::size_t kept = 0;
  for (const auto& p : held.mesh.points)
    for (const auto& e : edges)
      kept += (p - m.points[e[0]]).norm() == 0 || (p - m.points[e[1]]).norm() == 0;
  EXPECT_EQ(kept, 200u);

  // With it the target is reached.
  const um::DecimateResult freed = um::decimate(m, linesOptions(edges, 100, true, GetParam()));
  EXPECT_TRUE(freed.linesReleased);
  EXPECT_FALSE(freed.targetNotReached);
  EXPECT_LE(freed.mesh.triangles.size(), 100u);

  // A target the lines allow: nothing is released and the output is the same either way.
  const um::DecimateResult a = um::decimate(m, linesOptions(edges, 1600, true, GetParam()));
  const um::DecimateResult b = um::decimate(m, linesOptions(edges, 1600, false, GetParam()));
  EXPECT_FALSE(a.linesReleased);
  EXPECT_FALSE(a.targetNotReached);
  ASSERT_EQ(a.mesh.triangles.size(), b.mesh.triangles.size());
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  for (std::size_t i = 0; i < a.mesh.points.size(); ++i)
    EXPECT_EQ(a.mesh.points[i], b.mesh.points[i]);
}

INSTANTIATE_TEST_SUITE_P(Costs, DecimateLinesRelease,
  ::testing::Values(um::DecimateCost::GarlandHeckbert, um::DecimateCost::LindstromTurk));
