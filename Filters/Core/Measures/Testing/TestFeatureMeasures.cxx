#include "umFeatureMeasures.h"

#include "umMeasuresTestMeshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{
umtest::BoxOptions cube(int n)
{
  umtest::BoxOptions o;
  o.n = n;
  return o;
}

// Mean edge length of box(n) on the unit cube: two axis edges and one diagonal per quad.
double boxSpacing(int n)
{
  return (2.0 + std::sqrt(2.0)) / 3.0 / n;
}

um::FeatureMeasures measure(const um::TriangleMesh& a, const um::TriangleMesh& b,
  const std::vector<std::uint8_t>& marked = {}, int threads = 2)
{
  um::FeatureMeasureOptions o;
  o.threads = threads;
  return um::featureMeasures(a, b, marked, o);
}
}

TEST(FeatureMeasures, ExactCubeAgainstItselfRecallsEveryCrease)
{
  const um::TriangleMesh c = umtest::box(cube(12));
  const um::FeatureMeasures r = measure(c, c, umtest::boxEdgeFlags(c, 0, 1));
  EXPECT_NEAR(r.spacing, boxSpacing(12), 1e-12);
  EXPECT_GE(r.crease.samples, 12u * 12u * 2u); // two samples per edge of length 1/12
  EXPECT_DOUBLE_EQ(r.crease.recall, 1.0);
  EXPECT_DOUBLE_EQ(r.marked.recall, 1.0);
  EXPECT_GE(r.referenceCreaseEdges, 12u * 12u);
  EXPECT_EQ(r.referenceCreaseVertices, 12u * 11u + 8u);
  EXPECT_EQ(r.referenceBoundaryEdges, 0u);
  EXPECT_TRUE(std::isnan(r.boundary.recall)); // no boundary: nothing to recall
  EXPECT_DOUBLE_EQ(r.normalDeviationMean, 0.0);
  EXPECT_DOUBLE_EQ(r.markedError.max, 0.0);
  EXPECT_DOUBLE_EQ(r.creaseVertexError.max, 0.0);
  for (double share : r.markedRetention)
  {
    EXPECT_DOUBLE_EQ(share, 1.0);
  }
}

TEST(FeatureMeasures, RetessellatedCubeRecallsTheCreases)
{
  const um::TriangleMesh a = umtest::box(cube(12));
  umtest::BoxOptions o = cube(7);
  o.flipDiagonals = true;
  const um::TriangleMesh b = umtest::box(o);
  const um::FeatureMeasures r = measure(a, b, umtest::boxEdgeFlags(a, 0, 1));
  EXPECT_GE(r.crease.recall, 0.99);
  EXPECT_GE(r.marked.recall, 0.99);
  EXPECT_NEAR(r.normalDeviationMean, 0.0, 1e-9);
}

TEST(FeatureMeasures, RoundedCubeFailsCreaseRecall)
{
  const int n = 24;
  const um::TriangleMesh a = umtest::box(cube(n));
  for (double radiusInSpacings : { 3.0, 5.0 })
  {
    umtest::BoxOptions o = cube(n);
    o.fillet = radiusInSpacings * boxSpacing(n);
    const um::TriangleMesh b = umtest::box(o);
    const um::FeatureMeasures r = measure(a, b, umtest::boxEdgeFlags(a, 0, 1));
    EXPECT_LT(r.crease.recall, 0.2) << "fillet of " << radiusInSpacings << " spacings";
    EXPECT_LT(r.marked.recall, 0.2) << "fillet of " << radiusInSpacings << " spacings";
    // ...although every feature vertex is close to the surface: the old retention passes.
    EXPECT_LT(r.markedError.max, (std::sqrt(3.0) - 1) * o.fillet + 1e-9); // corners
  }
}

TEST(FeatureMeasures, SharpOutputRecallsAPoissonLikeRoundedInput)
{
  // The other way round: a reference whose creases are spread over about two edges (a fillet
  // of one spacing) against the exact cube. The crest lies (sqrt 2 - 1) * r = 0.41 s from the
  // cube's edge: recalled at the wide tolerance.
  const int n = 24;
  umtest::BoxOptions o = cube(n);
  o.fillet = 1.0 * boxSpacing(n);
  const um::TriangleMesh a = umtest::box(o);
  const um::FeatureMeasures r = measure(a, umtest::box(cube(n)));
  EXPECT_GT(r.crease.samples, 12u * n);
  EXPECT_GE(r.crease.wideRecall, 0.9);
}

TEST(FeatureMeasures, NormalDeviationOfATiltIsTheTilt)
{
  const um::TriangleMesh a = umtest::tiltedPlane(16, 0);
  EXPECT_DOUBLE_EQ(measure(a, a).normalDeviationMean, 0.0);
  for (double tilt : { 5.0, 12.5, 30.0 })
  {
    const um::FeatureMeasures r = measure(a, umtest::tiltedPlane(9, tilt));
    EXPECT_NEAR(r.normalDeviationMean, tilt, 1e-9);
    EXPECT_NEAR(r.normalDeviationP95, tilt, 1e-9);
  }
  // A flipped copy deviates by 180 degrees (orientation counts).
  um::TriangleMesh flipped = a;
  for (um::Tri& t : flipped.triangles)
  {
    std::swap(t[1], t[2]);
  }
  EXPECT_NEAR(measure(a, flipped).normalDeviationMean, 180.0, 1e-9);
}

TEST(FeatureMeasures, FeatureVertexErrorOfAnOffsetIsTheOffset)
{
  const um::TriangleMesh a = umtest::box(cube(10));
  umtest::BoxOptions o = cube(6);
  const double d = 0.03;
  o.lo = -d;
  o.hi = 1 + d;
  const um::FeatureMeasures r = measure(a, umtest::box(o), umtest::boxEdgeFlags(a, 0, 1));
  EXPECT_EQ(r.markedError.count, 12u * 9u + 8u);
  EXPECT_NEAR(r.markedError.mean, d, 1e-12);
  EXPECT_NEAR(r.markedError.p95, d, 1e-12);
  EXPECT_NEAR(r.markedError.max, d, 1e-12);
  EXPECT_NEAR(r.creaseVertexError.mean, d, 1e-12);
  EXPECT_NEAR(r.creaseVertexError.max, d, 1e-12);
  // d = 0.26 s: outside 0.1 and 0.25 spacing, inside 0.5.
  ASSERT_EQ(r.markedRetention.size(), 3u);
  EXPECT_EQ(r.markedRetention[0], 0.0);
  EXPECT_EQ(r.markedRetention[1], 0.0);
  EXPECT_EQ(r.markedRetention[2], 1.0);
}

TEST(FeatureMeasures, BoundaryRecall)
{
  umtest::BoxOptions o = cube(8);
  o.openTop = true;
  const um::TriangleMesh open = umtest::box(o);
  const um::FeatureMeasures self = measure(open, open);
  EXPECT_EQ(self.referenceBoundaryEdges, 32u);
  EXPECT_DOUBLE_EQ(self.boundary.recall, 1.0);
  const um::FeatureMeasures closed = measure(open, umtest::box(cube(8)));
  EXPECT_EQ(closed.comparedBoundaryEdges, 0u);
  EXPECT_DOUBLE_EQ(closed.boundary.recall, 0.0); // the hole was closed: its rim is gone
}

TEST(FeatureMeasures, SameResultForAnyThreadCount)
{
  const um::TriangleMesh a = umtest::box(cube(20));
  umtest::BoxOptions o = cube(13);
  o.fillet = 0.08;
  const um::TriangleMesh b = umtest::box(o);
  const std::vector<std::uint8_t> f = umtest::boxEdgeFlags(a, 0, 1);
  const um::FeatureMeasures r1 = measure(a, b, f, 1);
  for (int threads : { 2, 3, 8 })
  {
    const um::FeatureMeasures r = measure(a, b, f, threads);
    EXPECT_EQ(r.crease.samples, r1.crease.samples);
    EXPECT_EQ(r.crease.recall, r1.crease.recall);
    EXPECT_EQ(r.crease.wideRecall, r1.crease.wideRecall);
    EXPECT_EQ(r.marked.recall, r1.marked.recall);
    EXPECT_EQ(r.markedError.mean, r1.markedError.mean);
    EXPECT_EQ(r.creaseVertexError.p95, r1.creaseVertexError.p95);
    EXPECT_EQ(r.normalDeviationMean, r1.normalDeviationMean);
    EXPECT_EQ(r.normalDeviationP95, r1.normalDeviationP95);
    EXPECT_EQ(r.comparedCreaseEdges, r1.comparedCreaseEdges);
  }
}

TEST(FeatureMeasures, AnalysedReferenceGivesTheSameMeasures)
{
  const um::TriangleMesh a = umtest::box(cube(16));
  const std::vector<std::uint8_t> f = umtest::boxEdgeFlags(a, 0, 1);
  um::FeatureMeasureOptions o;
  const um::ReferenceFeatures ref = um::analyzeReference(a, f, o);
  for (double fillet : { 0.0, 0.05, 0.2 })
  {
    umtest::BoxOptions bo = cube(9);
    bo.fillet = fillet;
    const um::TriangleMesh b = umtest::box(bo);
    const um::FeatureMeasures once = um::featureMeasures(a, b, f, o);
    const um::FeatureMeasures reused = um::featureMeasures(ref, b, o);
    EXPECT_EQ(once.crease.recall, reused.crease.recall);
    EXPECT_EQ(once.marked.recall, reused.marked.recall);
    EXPECT_EQ(once.markedError.mean, reused.markedError.mean);
    EXPECT_EQ(once.normalDeviationMean, reused.normalDeviationMean);
  }
}

TEST(FeatureMeasures, BadInputIsAClearError)
{
  const um::TriangleMesh c = umtest::box(cube(3));
  um::TriangleMesh empty;
  EXPECT_THROW(measure(empty, c), um::Error);
  EXPECT_THROW(measure(c, empty), um::Error);
  um::TriangleMesh nan = c;
  nan.points[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(measure(nan, c), um::Error);
  EXPECT_THROW(measure(c, nan), um::Error);
  um::TriangleMesh bad = c;
  bad.triangles[0][1] = static_cast<std::int32_t>(c.points.size());
  EXPECT_THROW(measure(bad, c), um::Error);
  EXPECT_THROW(measure(c, c, std::vector<std::uint8_t>(3, 1)), um::Error);
  um::TriangleMesh point = c;
  for (um::Vec3& p : point.points)
  {
    p = um::Vec3(1, 2, 3);
  }
  EXPECT_THROW(measure(point, c), um::Error);
  um::FeatureMeasureOptions o;
  o.recallTolerance = -1;
  EXPECT_THROW(um::featureMeasures(c, c, {}, o), um::Error);
  o = um::FeatureMeasureOptions();
  o.referenceCreaseAngle = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(um::featureMeasures(c, c, {}, o), um::Error);
  try
  {
    measure(c, c, std::vector<std::uint8_t>(3, 1));
  }
  catch (const um::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("marked"), std::string::npos) << e.what();
  }
}

TEST(FeatureMeasures, AbortStops)
{
  const um::TriangleMesh c = umtest::box(cube(4));
  um::FeatureMeasureOptions o;
  o.progress = [](double f) { return f < 0.5; };
  EXPECT_THROW(um::featureMeasures(c, c, {}, o), um::Aborted);
}
