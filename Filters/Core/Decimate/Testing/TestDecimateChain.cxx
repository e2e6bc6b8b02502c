// Tests of um::decimateChain (one collapse sequence, one snapshot a level) on meshes generated in
// code. They assert correctness, never time.
#include "umDecimateChain.h"
#include "umDecimateTestUtil.h"
#include "umDecimateTopology.h"
#include "umSyntheticBuilding.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>

namespace
{
using um::DecimateOptions;
using um::DecimateResult;
using um::LodLevel;
using um::TriangleMesh;
using um::Vec3;

// Same mesh, same point-data mapping, same counters: bit for bit.
void expectSame(const DecimateResult& a, const DecimateResult& b)
{
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  for (std::size_t i = 0; i < a.mesh.points.size(); ++i)
  {
    ASSERT_EQ(a.mesh.points[i].x(), b.mesh.points[i].x());
    ASSERT_EQ(a.mesh.points[i].y(), b.mesh.points[i].y());
    ASSERT_EQ(a.mesh.points[i].z(), b.mesh.points[i].z());
  }
  EXPECT_EQ(a.sourceA, b.sourceA);
  EXPECT_EQ(a.sourceB, b.sourceB);
  EXPECT_EQ(a.sourceT, b.sourceT);
  EXPECT_EQ(a.collapses, b.collapses);
  EXPECT_EQ(a.additivePenalty, b.additivePenalty);
  EXPECT_EQ(a.targetNotReached, b.targetNotReached);
}

using umtest::euler;

// The guarantees decimate() gives, checked on one level: clean, manifold, consistently oriented,
// same topology as the input, no face turned over (the sphere's faces face outwards).
void expectLevelValid(const TriangleMesh& in, const DecimateResult& r, bool sphere)
{
  std::vector<char> used(r.mesh.points.size(), 0);
  for (const auto& t : r.mesh.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<std::int32_t>(r.mesh.points.size()));
      used[t[k]] = 1;
    }
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
  }
  for (const char u : used)
    EXPECT_TRUE(u);
  ASSERT_EQ(r.sourceA.size(), r.mesh.points.size());
  ASSERT_EQ(r.sourceT.size(), r.mesh.points.size());
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    ASSERT_LT(r.sourceA[i], static_cast<std::int32_t>(in.points.size()));
    ASSERT_LT(r.sourceB[i], static_cast<std::int32_t>(in.points.size()));
    EXPECT_GE(r.sourceT[i], 0.f);
    EXPECT_LE(r.sourceT[i], 1.f);
  }
  const auto st = umtest::edgeStats(r.mesh);
  const auto st0 = umtest::edgeStats(in);
  EXPECT_EQ(st.nonManifold, 0u);
  EXPECT_EQ(st.boundary == 0, st0.boundary == 0);
  EXPECT_EQ(umtest::orientationConflicts(r.mesh), 0u);
  EXPECT_EQ(euler(r.mesh), euler(in));
  const um::SurfaceTopology t0 = um::surfaceTopology(in), t1 = um::surfaceTopology(r.mesh);
  EXPECT_EQ(t1.components, t0.components);
  EXPECT_EQ(t1.boundaryLoops, t0.boundaryLoops);
  EXPECT_EQ(t1.genus, t0.genus);
  if (sphere)
  {
    for (const auto& t : r.mesh.triangles)
    {
      const Vec3 c = (r.mesh.points[t[0]] + r.mesh.points[t[1]] + r.mesh.points[t[2]]) / 3.0;
      EXPECT_GT(umtest::faceNormal(r.mesh, t).normalized().dot(c.normalized()), 0.0);
    }
  }
}

TriangleMesh jitteredSphere()
{
  TriangleMesh s = umtest::icosphere(5); // 20480 faces
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.003, 0.003);
  for (auto& p : s.points)
    p += Vec3(noise(rng), noise(rng), noise(rng));
  return s;
}

std::size_t targetOf(const TriangleMesh& m, double keep)
{
  return static_cast<std::size_t>(
    std::ceil(static_cast<double>(m.triangles.size()) * (1.0 - (1.0 - keep))));
}
} // namespace

// The first level visited (the largest keep fraction) is decimate() at that target, bit for bit,
// with the serial run and with the parallel phase (which aims at it).
TEST(DecimateChain, FirstLevelIsDecimate)
{
  const TriangleMesh s = jitteredSphere();
  for (const int partitions : { 1, 4 })
  {
    SCOPED_TRACE("partitions " + std::to_string(partitions));
    DecimateOptions opt;
    opt.partitions = partitions;
    const auto chain = um::decimateChain(s, std::vector<double>{ 0.03, 0.3, 0.1 }, opt);
    ASSERT_EQ(chain.size(), 3u);
    opt.targetReduction = 1.0 - 0.3;
    expectSame(chain[1], um::decimate(s, opt));
  }
}

// Levels come back in the given order; each stops at its own target; a coarser level is a
// continuation of the finer one (more collapses, fewer faces).
TEST(DecimateChain, LevelsInGivenOrderAndNested)
{
  const TriangleMesh s = jitteredSphere();
  for (const int partitions : { 1, 4 })
  {
    SCOPED_TRACE("partitions " + std::to_string(partitions));
    DecimateOptions opt;
    opt.partitions = partitions;
    const std::vector<double> keep{ 0.01, 0.2, 0.05 };
    const auto chain = um::decimateChain(s, keep, opt);
    ASSERT_EQ(chain.size(), keep.size());
    for (std::size_t i = 0; i < keep.size(); ++i)
    {
      SCOPED_TRACE("level " + std::to_string(keep[i]));
      const std::size_t target = targetOf(s, keep[i]);
      EXPECT_LE(chain[i].mesh.triangles.size(), target);
      // A collapse removes 2 faces; the lanes of the parallel phase may each pass by one.
      EXPECT_GE(chain[i].mesh.triangles.size() + 2 * static_cast<std::size_t>(partitions), target);
      EXPECT_FALSE(chain[i].targetNotReached);
      expectLevelValid(s, chain[i], true);
    }
    EXPECT_GT(chain[1].mesh.triangles.size(), chain[2].mesh.triangles.size());
    EXPECT_GT(chain[2].mesh.triangles.size(), chain[0].mesh.triangles.size());
    EXPECT_LT(chain[1].collapses, chain[2].collapses);
    EXPECT_LT(chain[2].collapses, chain[0].collapses);
    EXPECT_EQ(chain[0].meanVertexCost, chain[1].meanVertexCost);
  }
}

// Taking a snapshot does not disturb the run: an extra level in between leaves the others as
// they were, and a chain of one level is decimate().
TEST(DecimateChain, SnapshotsDoNotChangeTheSequence)
{
  const TriangleMesh s = jitteredSphere();
  DecimateOptions opt;
  opt.partitions = 4;
  opt.featureMask.assign(s.points.size(), 0);
  for (std::size_t i = 0; i < s.points.size(); i += 7)
    opt.featureMask[i] = 1; // the additive penalty's running reference is part of the state
  const auto two = um::decimateChain(s, std::vector<double>{ 0.2, 0.02 }, opt);
  const auto three = um::decimateChain(s, std::vector<double>{ 0.2, 0.08, 0.02 }, opt);
  expectSame(two[0], three[0]);
  expectSame(two[1], three[2]);
  const auto one = um::decimateChain(s, std::vector<double>{ 0.2 }, opt);
  opt.targetReduction = 0.8;
  expectSame(one[0], um::decimate(s, opt));
}

// The project rule: the same levels whatever the thread count (parallel phase on, and the
// additive penalty's running reference, which the lanes track apart).
TEST(DecimateChain, IdenticalForAnyThreadCount)
{
  const TriangleMesh s = jitteredSphere();
  for (const int partitions : { 1, 4 })
  {
    DecimateOptions opt;
    opt.partitions = partitions;
    opt.featureMask.assign(s.points.size(), 0);
    for (std::size_t i = 0; i < s.points.size(); i += 5)
      opt.featureMask[i] = 1;
    opt.threads = 1;
    const auto a = um::decimateChain(s, std::vector<double>{ 0.1, 0.03, 0.01 }, opt);
    for (const int threads : { 2, 5 })
    {
      SCOPED_TRACE(
        "partitions " + std::to_string(partitions) + " threads " + std::to_string(threads));
      opt.threads = threads;
      const auto b = um::decimateChain(s, std::vector<double>{ 0.1, 0.03, 0.01 }, opt);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i)
        expectSame(a[i], b[i]);
    }
  }
}

// The synthetic building (sharp edges, recessed windows), features marked on the window corners:
// each level keeps the topology and stays manifold; locked vertices survive every level.
TEST(DecimateChain, BuildingLevelsKeepGuarantees)
{
  um::BuildingShape shape;
  const TriangleMesh b = um::makeSyntheticBuilding(shape);
  DecimateOptions opt;
  opt.partitions = 1;
  opt.lockedMask.assign(b.points.size(), 0);
  opt.lockedMask[0] = 1;
  const auto chain = um::decimateChain(b, std::vector<double>{ 0.5, 0.25, 0.1 }, opt);
  for (std::size_t i = 0; i < chain.size(); ++i)
  {
    SCOPED_TRACE("level " + std::to_string(i));
    expectLevelValid(b, chain[i], false);
    bool kept = false;
    for (std::size_t j = 0; j < chain[i].mesh.points.size(); ++j)
      kept = kept ||
        (chain[i].sourceA[j] == 0 && chain[i].sourceB[j] == 0 &&
          chain[i].mesh.points[j] == b.points[0]);
    EXPECT_TRUE(kept);
    if (i > 0)
      EXPECT_LE(chain[i].mesh.triangles.size(), chain[i - 1].mesh.triangles.size());
  }
}

// A level with a maxError is taken as soon as the next collapse would cost more, before its face
// target; a later level with a larger bound goes further.
TEST(DecimateChain, MaxErrorLevels)
{
  const TriangleMesh s = jitteredSphere();
  DecimateOptions opt;
  opt.partitions = 1;
  // The cost scale of this mesh: the key a 10% decimation stops at.
  opt.targetReduction = 0.9;
  const DecimateResult ref = um::decimate(s, opt);
  ASSERT_GT(ref.meanVertexCost, 0);
  const double small = ref.meanVertexCost * 4;
  std::vector<LodLevel> levels{ { 0.001, small }, { 0.0005, std::numeric_limits<double>::max() } };
  const auto chain = um::decimateChain(s, levels, opt);
  EXPECT_TRUE(chain[0].targetNotReached);
  EXPECT_GT(chain[0].mesh.triangles.size(), targetOf(s, 0.001));
  EXPECT_LT(chain[0].mesh.triangles.size(), s.triangles.size());
  EXPECT_LT(chain[1].mesh.triangles.size(), chain[0].mesh.triangles.size());
  expectLevelValid(s, chain[0], true);
  expectLevelValid(s, chain[1], true);
  // The same bound as DecimateOptions::maxError of a one-level chain: decimate() with it.
  opt.maxError = small;
  opt.targetReduction = 0.999;
  expectSame(um::decimateChain(s, std::vector<double>{ 0.001 }, opt)[0], um::decimate(s, opt));
}

TEST(DecimateChain, DuplicateLevelsAreEqual)
{
  const TriangleMesh s = jitteredSphere();
  DecimateOptions opt;
  const auto chain = um::decimateChain(s, std::vector<double>{ 0.1, 0.1, 1.0 }, opt);
  expectSame(chain[0], chain[1]);
  EXPECT_EQ(chain[2].mesh.triangles.size(), s.triangles.size());
  EXPECT_EQ(chain[2].collapses, 0u);
}

TEST(DecimateChain, BadLevelsThrow)
{
  const TriangleMesh s = umtest::icosphere(2);
  const DecimateOptions opt;
  EXPECT_THROW(um::decimateChain(s, std::vector<double>{}, opt), um::Error);
  EXPECT_THROW(um::decimateChain(s, std::vector<double>{ 0.1, 0.0 }, opt), um::Error);
  EXPECT_THROW(um::decimateChain(s, std::vector<double>{ 1.5 }, opt), um::Error);
  EXPECT_THROW(
    um::decimateChain(s, std::vector<double>{ std::numeric_limits<double>::quiet_NaN() }, opt),
    um::Error);
  EXPECT_THROW(um::decimateChain(TriangleMesh(), std::vector<double>{ 0.1 }, opt), um::Error);
}
