#include "umStructureTensorFeatures.h"
#include "umFeaturesSyntheticBuilding.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace
{
using umtest::Sampled;

struct Scores
{
  double precision = 0, recall = 0, coverage = 0;
  std::size_t detected = 0, truth = 0;
};

bool isEdgeOrCorner(const um::FeatureResult& r, std::size_t i)
{
  return r.isFeature[i] && (r.featureClass[i] == um::Edge || r.featureClass[i] == um::Corner);
}

/// precision: detected corner/edge points within 1.5 mean spacings (~1.13 h on these grids:
///   the two nearest grid rows of each face) of a known edge / detected;
/// recall: points within 1.0h of a known edge (the nearest grid row of each face) detected;
/// coverage: samples every h along the known edges with a detected point within 1.5 mean
///   spacings.
Scores score(const Sampled& s, const um::FeatureResult& r, double tol = 1.5)
{
  const double h = s.spacing;
  Scores sc;
  std::size_t tp = 0, nearTrue = 0, nearHit = 0;
  std::vector<um::Vec3> det;
  for (std::size_t i = 0; i < s.points.size(); ++i)
  {
    const double d = umtest::distanceToEdges(s.points[i], s.edges);
    const bool hit = isEdgeOrCorner(r, i);
    if (hit)
    {
      det.push_back(s.points[i]);
      tp += d <= tol * r.meanSpacing ? 1 : 0;
    }
    if (d <= 1.0 * h)
    {
      ++nearTrue;
      nearHit += hit ? 1 : 0;
    }
  }
  std::size_t samples = 0, covered = 0;
  for (const umtest::Segment& e : s.edges)
  {
    const int m = std::max(1, static_cast<int>(std::round((e.b - e.a).norm() / h)));
    for (int t = 0; t <= m; ++t)
    {
      const um::Vec3 q = e.a + (e.b - e.a) * (double(t) / m);
      ++samples;
      for (const um::Vec3& p : det)
      {
        if ((p - q).squaredNorm() <= tol * tol * r.meanSpacing * r.meanSpacing)
        {
          ++covered;
          break;
        }
      }
    }
  }
  sc.detected = det.size();
  sc.truth = nearTrue;
  sc.precision = det.empty() ? 0 : double(tp) / det.size();
  sc.recall = nearTrue ? double(nearHit) / nearTrue : 0;
  sc.coverage = samples ? double(covered) / samples : 0;
  return sc;
}

void printClasses(const char* what, const um::FeatureResult& r)
{
  std::size_t c[4] = { 0, 0, 0, 0 };
  for (auto v : r.featureClass)
    ++c[v];
  std::printf("[%s] none %zu boundary %zu edge %zu corner %zu (h=%g)\n", what, c[0], c[1], c[2],
    c[3], r.meanSpacing);
}

Scores runBuilding(const char* name, const umtest::SampleNoise& noise)
{
  const Sampled s = umtest::makeBuilding(0.05, noise);
  const um::FeatureResult r = um::computeStructureTensorFeatures(s.points, um::FeatureOptions());
  const Scores sc = score(s, r);
  std::printf("[%s] n=%zu detected corner+edge %zu: precision %.3f recall %.3f coverage %.3f "
              "(T_R used %.3g)\n",
    name, s.points.size(), sc.detected, sc.precision, sc.recall, sc.coverage,
    r.usedResponseThreshold);
  printClasses(name, r);
  return sc;
}

umtest::SampleNoise noisy()
{
  umtest::SampleNoise n;
  n.jitter = 0.1;  // in-plane sampling irregularity, +-0.1 h
  n.normal = 0.05; // Gaussian noise along the normal, sigma 0.05 h
  return n;
}

bool sameOutputs(const um::FeatureResult& a, const um::FeatureResult& b)
{
  return a.confidence == b.confidence && a.gradient == b.gradient &&
    a.eigenvalues == b.eigenvalues && a.response == b.response &&
    a.featureClass == b.featureClass && a.isFeature == b.isFeature &&
    a.meanSpacing == b.meanSpacing && a.usedResponseThreshold == b.usedResponseThreshold;
}
} // namespace

// Measured (h = 0.05, 78k points, default options): clean precision 1.000 recall 0.979
// coverage 1.000; the bounds leave margin for platform rounding.
TEST(StructureTensorFeatures, SyntheticBuildingClean)
{
  const Scores sc = runBuilding("clean", umtest::SampleNoise());
  EXPECT_GE(sc.precision, 0.97);
  EXPECT_GE(sc.recall, 0.95);
  EXPECT_GE(sc.coverage, 0.97);
}

// Corner class on the clean building: every segment end is a true corner (3 faces meet).
// Measured: 484 Corner points, 0.913 of them within 2.5 mean spacings of a true corner, all
// 58 distinct true corners have at least one.
TEST(StructureTensorFeatures, SyntheticBuildingCornerClass)
{
  const Sampled s = umtest::makeBuilding(0.05);
  const um::FeatureResult r = um::computeStructureTensorFeatures(s.points);
  std::vector<um::Vec3> corners;
  for (const umtest::Segment& e : s.edges)
  {
    corners.push_back(e.a);
    corners.push_back(e.b);
  }
  std::size_t nCorner = 0, nearCorner = 0, cornersFound = 0;
  const double tol = 2.5 * r.meanSpacing;
  for (std::size_t i = 0; i < s.points.size(); ++i)
  {
    if (r.featureClass[i] != um::Corner)
      continue;
    ++nCorner;
    for (const um::Vec3& c : corners)
    {
      if ((s.points[i] - c).norm() <= tol)
      {
        ++nearCorner;
        break;
      }
    }
  }
  std::size_t distinct = 0;
  for (std::size_t a = 0; a < corners.size(); ++a)
  {
    bool dup = false;
    for (std::size_t b = 0; b < a && !dup; ++b)
      dup = (corners[a] - corners[b]).norm() < 1e-9;
    if (dup)
      continue;
    ++distinct;
    for (std::size_t i = 0; i < s.points.size(); ++i)
    {
      if (r.featureClass[i] == um::Corner && (s.points[i] - corners[a]).norm() <= tol)
      {
        ++cornersFound;
        break;
      }
    }
  }
  const double prec = nCorner ? double(nearCorner) / nCorner : 0;
  std::printf("[corners] %zu Corner points, %.3f within 2.5 spacings of a true corner; %zu / %zu "
              "true corners have one\n",
    nCorner, prec, cornersFound, distinct);
  EXPECT_GE(prec, 0.85);
  EXPECT_EQ(cornersFound, distinct);
}

// Normal noise sigma 0.02 h: measured precision 1.000 recall 0.979 coverage 1.000.
TEST(StructureTensorFeatures, SyntheticBuildingSmallNoise)
{
  umtest::SampleNoise n;
  n.normal = 0.02;
  const Scores sc = runBuilding("noise 0.02h", n);
  EXPECT_GE(sc.precision, 0.97);
  EXPECT_GE(sc.recall, 0.95);
  EXPECT_GE(sc.coverage, 0.97);
}

// Jitter +-0.1 h and normal noise 0.05 h: measured precision 0.988 recall 0.837 coverage 0.912.
TEST(StructureTensorFeatures, SyntheticBuildingNoisy)
{
  const Scores sc = runBuilding("jitter 0.1h noise 0.05h", noisy());
  EXPECT_GE(sc.precision, 0.95);
  EXPECT_GE(sc.recall, 0.75);
  EXPECT_GE(sc.coverage, 0.85);
}

// Irregular sampling (jitter +-0.5 h, noise 0.1 h), like airborne scans: the default scales
// (1, 1.5, 2) fail (measured recall 0.004: the confidence of flat areas is as noisy as at the
// creases); scales (2, 3, 4) recover the creases with a band about twice as wide: measured
// precision 0.966 within 3 mean spacings, recall 0.739.
TEST(StructureTensorFeatures, IrregularSamplingWithWiderScales)
{
  umtest::SampleNoise n;
  n.jitter = 0.5;
  n.normal = 0.1;
  const Sampled s = umtest::makeBuilding(0.05, n);
  const Scores narrow = score(s, um::computeStructureTensorFeatures(s.points));
  um::FeatureOptions o;
  o.scales = { 2.0, 3.0, 4.0 };
  const um::FeatureResult r = um::computeStructureTensorFeatures(s.points, o);
  const Scores wide = score(s, r, 3.0);
  std::printf("[irregular] default scales: precision %.3f recall %.3f; scales 2,3,4: precision "
              "(3 spacings) %.3f recall %.3f coverage %.3f\n",
    narrow.precision, narrow.recall, wide.precision, wide.recall, wide.coverage);
  printClasses("irregular, scales 2,3,4", r);
  EXPECT_GE(wide.precision, 0.9);
  EXPECT_GE(wide.recall, 0.65);
}

// Relative mode is unit-free: x1000 and +1e6 leave the classes unchanged. Bit-identity is not
// possible (1000 is not a power of two; +1e6 rounds the coordinates to 1.2e-10), so the
// assertion is >= 99.9% identical classes; the figures are printed.
TEST(StructureTensorFeatures, ScaleAndTranslationInvariance)
{
  const Sampled s = umtest::makeBuilding(0.05, noisy());
  const um::FeatureResult ref = um::computeStructureTensorFeatures(s.points);
  for (int variant = 0; variant < 3; ++variant)
  {
    std::vector<um::Vec3> p = s.points;
    for (um::Vec3& q : p)
    {
      if (variant == 0)
        q *= 1000.0;
      else if (variant == 1)
        q += um::Vec3(1e6, 1e6, 1e6);
      else
        q = q * 1000.0 + um::Vec3(1e6, -2e6, 3e5);
    }
    const um::FeatureResult r = um::computeStructureTensorFeatures(p);
    std::size_t same = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      same += r.featureClass[i] == ref.featureClass[i] ? 1 : 0;
    const double frac = double(same) / p.size();
    std::printf("[invariance %s] identical classes %zu / %zu (%.5f), meanSpacing ratio %.9f\n",
      variant == 0     ? "x1000"
        : variant == 1 ? "+1e6"
                       : "x1000+offset",
      same, p.size(), frac, r.meanSpacing / ref.meanSpacing);
    EXPECT_GE(frac, 0.999);
  }
}

// A flat dense square: (almost) no features inside, its border marked Boundary.
TEST(StructureTensorFeatures, FlatPlane)
{
  for (int noiseCase = 0; noiseCase < 2; ++noiseCase)
  {
    umtest::SampleNoise n;
    if (noiseCase)
      n = noisy();
    const double h = 0.01, S = 2.0;
    const Sampled s = umtest::makePlane(h, S, n);
    const um::FeatureResult r = um::computeStructureTensorFeatures(s.points);
    std::size_t interior = 0, interiorFeat = 0, border = 0, borderBoundary = 0, borderFeat = 0;
    for (std::size_t i = 0; i < s.points.size(); ++i)
    {
      const um::Vec3& p = s.points[i];
      const double dx = std::min(p.x(), S - p.x()), dy = std::min(p.y(), S - p.y());
      const double dBorder = std::min(dx, dy);
      if (dBorder > 4 * r.meanSpacing)
      {
        ++interior;
        interiorFeat += r.isFeature[i];
      }
      else if (dBorder < h && std::max(dx, dy) > 4 * r.meanSpacing) // border row, not corners
      {
        ++border;
        borderFeat += r.isFeature[i];
        borderBoundary += r.featureClass[i] == um::Boundary ? 1 : 0;
      }
    }
    std::printf("[plane %s] interior features %zu / %zu, border row: features %zu boundary %zu "
                "/ %zu\n",
      noiseCase ? "noisy" : "clean", interiorFeat, interior, borderFeat, borderBoundary, border);
    // Measured: clean 0 / 36100 inside, 760 / 760 border points Boundary; noisy 0 / 36463
    // inside, 762 / 762 border points detected of which 728 Boundary (the rest Edge: noise
    // lifts e1 above 0.2 e2).
    EXPECT_LE(double(interiorFeat), 0.001 * interior);
    EXPECT_GE(double(borderFeat), 0.95 * border);
    EXPECT_GE(double(borderBoundary), (noiseCase ? 0.85 : 0.9) * border);
  }
}

TEST(StructureTensorFeatures, BadInput)
{
  std::vector<um::Vec3> few(um::kMinFeaturePoints - 1);
  for (std::size_t i = 0; i < few.size(); ++i)
    few[i] = um::Vec3(double(i), 0, 0);
  EXPECT_THROW(um::computeStructureTensorFeatures(few), um::Error);
  EXPECT_THROW(um::computeStructureTensorFeatures({}), um::Error);

  const Sampled s = umtest::makePlane(0.1, 1.0);
  std::vector<um::Vec3> p = s.points;
  p[17].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(um::computeStructureTensorFeatures(p), um::Error);
  p = s.points;
  p[3].z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(um::computeStructureTensorFeatures(p), um::Error);

  const std::vector<um::Vec3> same(100, um::Vec3(1, 2, 3)); // all coincident: no spacing
  EXPECT_THROW(um::computeStructureTensorFeatures(same), um::Error);

  um::FeatureOptions o;
  o.scales = {};
  EXPECT_THROW(um::computeStructureTensorFeatures(s.points, o), um::Error);
  o.scales = { 1.0, -1.0 };
  EXPECT_THROW(um::computeStructureTensorFeatures(s.points, o), um::Error);
}

// Duplicates (every 5th point twice, one point 10 times) must not divide by zero.
TEST(StructureTensorFeatures, DuplicatePointsTolerated)
{
  const Sampled s = umtest::makeBuilding(0.05);
  std::vector<um::Vec3> p = s.points;
  for (std::size_t i = 0; i < s.points.size(); i += 5)
    p.push_back(s.points[i]);
  for (int t = 0; t < 9; ++t)
    p.push_back(s.points[1234]);
  um::FeatureResult r;
  ASSERT_NO_THROW(r = um::computeStructureTensorFeatures(p));
  ASSERT_EQ(r.confidence.size(), p.size());
  std::size_t finite = 0, detected = 0, near = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    const bool ok = std::isfinite(r.confidence[i]) && std::isfinite(r.gradient[i]) &&
      std::isfinite(r.response[i]) && std::isfinite(r.eigenvalues[i][0]) &&
      std::isfinite(r.eigenvalues[i][2]);
    finite += ok ? 1 : 0;
    if (isEdgeOrCorner(r, i))
    {
      ++detected;
      near += umtest::distanceToEdges(p[i], s.edges) <= 1.5 * r.meanSpacing ? 1 : 0;
    }
  }
  EXPECT_EQ(finite, p.size());
  ASSERT_GT(detected, 0u);
  std::printf(
    "[duplicates] precision %.3f over %zu detections\n", double(near) / detected, detected);
  EXPECT_GE(double(near) / detected, 0.9);
}

TEST(StructureTensorFeatures, DeterministicAcrossThreadCounts)
{
  const Sampled s = umtest::makeBuilding(0.05, noisy());
  for (um::GradientVector gv : { um::GradientVector::Hybrid, um::GradientVector::LeastSquares,
         um::GradientVector::MaxDifference })
  {
    um::FeatureOptions o;
    o.gradientVector = gv;
    o.threads = 1;
    const um::FeatureResult a = um::computeStructureTensorFeatures(s.points, o);
    o.threads = 2;
    const um::FeatureResult b = um::computeStructureTensorFeatures(s.points, o);
    o.threads = 3;
    const um::FeatureResult c = um::computeStructureTensorFeatures(s.points, o);
    EXPECT_TRUE(sameOutputs(a, b));
    EXPECT_TRUE(sameOutputs(a, c));
  }
}

// The neighbour cache (kept lists) and the fallback (repeated searches) give identical results;
// a wide tensor sphere makes some chunks overflow a small budget, so both paths mix.
TEST(StructureTensorFeatures, NeighbourCacheDoesNotChangeResults)
{
  const Sampled s = umtest::makeBuilding(0.05, noisy());
  um::FeatureOptions o;
  const um::FeatureResult a = um::computeStructureTensorFeatures(s.points, o);
  o.maxCachedNeighbours = 0;
  const um::FeatureResult b = um::computeStructureTensorFeatures(s.points, o);
  EXPECT_TRUE(sameOutputs(a, b));
  o.gradientScale = 3.0;
  o.maxCachedNeighbours = 38; // 37-41 per point at 3 h: most chunks cached, ~10-20 not
  const um::FeatureResult c = um::computeStructureTensorFeatures(s.points, o);
  o.maxCachedNeighbours = 0;
  const um::FeatureResult d = um::computeStructureTensorFeatures(s.points, o);
  EXPECT_TRUE(sameOutputs(c, d));
}

// The thesis' Absolute thresholds with k = 0.04 > 1/27: R <= 0 everywhere (AM-GM), so R >= 25
// never holds and nothing is detected. This documents the \bug, it is not a goal.
TEST(StructureTensorFeatures, AbsoluteModeWithThesisValues)
{
  const Sampled s = umtest::makeBuilding(0.05);
  um::FeatureOptions o;
  o.mode = um::ThresholdMode::Absolute;
  const um::FeatureResult r = um::computeStructureTensorFeatures(s.points, o);
  std::size_t feat = 0, positive = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i)
  {
    feat += r.isFeature[i];
    positive += r.response[i] > 0 ? 1 : 0;
  }
  EXPECT_EQ(positive, 0u);
  EXPECT_EQ(feat, 0u);
  EXPECT_EQ(r.usedGradientThreshold, 2.25);
  EXPECT_EQ(r.usedResponseThreshold, 25.0);
  // Gradient in 1/length: the Relative figure divided by h.
  const um::FeatureResult rel = um::computeStructureTensorFeatures(s.points);
  for (std::size_t i : { 100u, 5000u, 40000u })
    EXPECT_NEAR(r.gradient[i] * r.meanSpacing, rel.gradient[i], 1e-5);
}

TEST(StructureTensorFeatures, ProgressAndAbort)
{
  const Sampled s = umtest::makePlane(0.05, 1.0);
  std::vector<double> seen;
  um::FeatureOptions o;
  o.progress = [&](double f)
  {
    seen.push_back(f);
    return true;
  };
  um::computeStructureTensorFeatures(s.points, o);
  ASSERT_GE(seen.size(), 2u);
  EXPECT_EQ(seen.front(), 0.0);
  EXPECT_EQ(seen.back(), 1.0);
  o.progress = [](double f) { return f < 0.3; };
  EXPECT_THROW(um::computeStructureTensorFeatures(s.points, o), um::Aborted);
}
