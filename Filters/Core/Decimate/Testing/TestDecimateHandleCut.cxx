// DecimateOptions::cutHandles on surfaces of revolution made in code: a thin ring (genus 1)
// opens (genus 0) and goes lower than with its handle kept; the neck of an hourglass (a loop
// that separates) is not cut. The outputs stay manifold and consistently oriented.
#include "umDecimate.h"
#include "umDecimateTestUtil.h"
#include "umDecimateTopology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace
{
const double kPi = std::acos(-1.0);

// The curve (rho(t), z(t)), t in [0,1], turned around the z axis in m steps; n rings along
// t. closedProfile: the curve is a loop (t = 1 is t = 0), giving a torus; else its ends lie
// on the axis and are closed by a pole each.
um::TriangleMesh revolve(
  int n, int m, bool closedProfile, const std::function<void(double, double&, double&)>& curve)
{
  um::TriangleMesh s;
  const int rings = closedProfile ? n : n - 1; // open profile: rings 1..n-1, poles apart
  for (int i = 0; i < rings; ++i)
  {
    double rho, z;
    curve(closedProfile ? double(i) / n : double(i + 1) / n, rho, z);
    for (int j = 0; j < m; ++j)
    {
      const double a = 2 * kPi * j / m;
      s.points.emplace_back(rho * std::cos(a), rho * std::sin(a), z);
    }
  }
  const auto id = [&](int i, int j) { return static_cast<std::int32_t>((i % rings) * m + j % m); };
  const int bands = closedProfile ? rings : rings - 1;
  for (int i = 0; i < bands; ++i)
  {
    for (int j = 0; j < m; ++j)
    {
      s.triangles.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      s.triangles.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  if (!closedProfile)
  {
    double rho, z;
    curve(0, rho, z);
    const auto south = static_cast<std::int32_t>(s.points.size());
    s.points.emplace_back(0, 0, z);
    curve(1, rho, z);
    const auto north = static_cast<std::int32_t>(s.points.size());
    s.points.emplace_back(0, 0, z);
    for (int j = 0; j < m; ++j)
    {
      s.triangles.push_back({ south, id(0, j), id(0, j + 1) });
      s.triangles.push_back({ north, id(rings - 1, j + 1), id(rings - 1, j) });
    }
  }
  return s;
}

// A thin ring: tube radius 0.08 around a circle of radius 2.
um::TriangleMesh thinRing()
{
  return revolve(8, 48, true,
    [](double t, double& rho, double& z)
    {
      rho = 2 + 0.08 * std::cos(2 * kPi * t);
      z = 0.08 * std::sin(2 * kPi * t);
    });
}

// Two unit balls (z in [-2.2,-0.2] and [0.2,2.2]) joined by a neck of radius 0.05.
um::TriangleMesh hourglass()
{
  return revolve(60, 12, false,
    [](double t, double& rho, double& z)
    {
      z = -2.2 + 4.4 * t;
      const double d = std::abs(z) - 1.2; // distance from a ball's centre along the axis
      // The neck (|z| < 0.2) and the necks of the balls near it keep radius 0.05.
      rho = std::abs(z) < 0.2 ? 0.05 : std::sqrt(std::max(0.0, 1 - d * d));
      rho = std::max(rho, t == 0 || t == 1 ? 0.0 : 0.05);
    });
}

struct Outcome
{
  um::DecimateResult r;
  um::SurfaceTopology topo;
};

Outcome run(const um::TriangleMesh& in, std::int64_t faces, bool cut, um::DecimateCost cost)
{
  um::DecimateOptions o;
  o.cost = cost;
  o.targetFaces = faces;
  o.cutHandles = cut;
  o.threads = 1;
  Outcome x;
  x.r = um::decimate(in, o);
  x.topo = um::surfaceTopology(x.r.mesh);
  return x;
}

// A closed, edge-manifold, consistently oriented surface of one piece with this genus (the
// input and every output here).
void expectClosedPiece(const um::TriangleMesh& m, std::size_t genus)
{
  const um::SurfaceTopology t = um::surfaceTopology(m);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.genus, genus);
  const umtest::EdgeStats e = umtest::edgeStats(m);
  EXPECT_EQ(e.nonManifold, 0u);
  EXPECT_EQ(e.boundary, 0u);
  EXPECT_EQ(umtest::orientationConflicts(m), 0u);
}

class DecimateHandleCut : public ::testing::TestWithParam<um::DecimateCost>
{
};
} // namespace

TEST_P(DecimateHandleCut, ThinRingOpensAndGoesLower)
{
  const um::TriangleMesh ring = thinRing();
  expectClosedPiece(ring, 1);
  // 10 faces: below the 14 a torus needs at least (7 vertices). Neither run reaches it (the
  // opened ring is a thin curved sausage whose collapses the normal check and its necks
  // refuse), but only the cut one loses the handle and goes lower.
  const Outcome kept = run(ring, 10, false, GetParam());
  EXPECT_TRUE(kept.r.targetNotReached);
  EXPECT_EQ(kept.topo.genus, 1u);
  EXPECT_GE(kept.r.mesh.triangles.size(), 14u);
  EXPECT_EQ(kept.r.handleCuts, 0u);

  const Outcome cut = run(ring, 10, true, GetParam());
  EXPECT_EQ(cut.r.handleCuts, 1u);
  EXPECT_LT(cut.r.mesh.triangles.size(), kept.r.mesh.triangles.size());
  expectClosedPiece(cut.r.mesh, 0);
  // Every output point is used and has a source (the copies share their loop vertex's).
  ASSERT_EQ(cut.r.sourceA.size(), cut.r.mesh.points.size());
  for (std::size_t i = 0; i < cut.r.mesh.points.size(); ++i)
  {
    ASSERT_GE(cut.r.sourceA[i], 0);
    ASSERT_LT(cut.r.sourceA[i], static_cast<std::int32_t>(ring.points.size()));
  }
}

TEST_P(DecimateHandleCut, HourglassNeckIsNotCut)
{
  const um::TriangleMesh glass = hourglass();
  expectClosedPiece(glass, 0);
  // A loop around the neck separates the two balls: cutting it would leave closed pieces that
  // keep 4 faces each, so it is kept, and the output is one manifold piece at the target.
  const Outcome cut = run(glass, 200, true, GetParam());
  EXPECT_FALSE(cut.r.targetNotReached);
  EXPECT_EQ(cut.r.handleCuts, 0u);
  expectClosedPiece(cut.r.mesh, 0);
}

TEST(DecimateHandleCutOff, OutputIdenticalWhenNothingIsCut)
{
  // A sphere has no loop to cut: the option changes nothing.
  const um::TriangleMesh s = umtest::icosphere(3);
  um::DecimateOptions o;
  o.targetReduction = 0.9;
  o.threads = 1;
  const um::DecimateResult a = um::decimate(s, o);
  o.cutHandles = true;
  const um::DecimateResult b = um::decimate(s, o);
  EXPECT_EQ(b.handleCuts, 0u);
  ASSERT_EQ(a.mesh.triangles.size(), b.mesh.triangles.size());
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.points, b.mesh.points);
}

INSTANTIATE_TEST_SUITE_P(Costs, DecimateHandleCut,
  ::testing::Values(um::DecimateCost::GarlandHeckbert, um::DecimateCost::LindstromTurk));
