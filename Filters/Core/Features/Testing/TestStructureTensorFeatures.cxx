#include "umStructureTensorFeatures.h"
#include "umSyntheticBuilding.h"

#include <gtest/gtest.h>

#include <cstdio>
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

/// precision: detected corner/edge points within 1.5h of a known edge / detected;
/// recall: points within 1.0h of a known edge (the nearest grid row of each face) detected;
/// coverage: samples every h along the known edges with a detected point within 1.5h.
Scores score(const Sampled& s, const um::FeatureResult& r)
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
      tp += d <= 1.5 * h + 1e-9 ? 1 : 0;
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
        if ((p - q).squaredNorm() <= 2.25 * h * h)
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
} // namespace

TEST(StructureTensorFeatures, Explore)
{
  for (int variant = 0; variant < 3; ++variant)
  {
    umtest::SampleNoise noise;
    if (variant == 1)
    {
      noise.jitter = 0.2;
      noise.normal = 0.05;
    }
    if (variant == 2)
    {
      noise.jitter = 0.3;
      noise.normal = 0.1;
    }
    Sampled s = umtest::makeBuilding(0.05, noise);
    um::FeatureOptions o;
    if (const char* e = std::getenv("TG"))
      o.relativeGradientThreshold = std::atof(e);
    if (const char* e = std::getenv("TR"))
      o.relativeResponseThreshold = std::atof(e);
    if (const char* e = std::getenv("ER"))
      o.eigenRatio = std::atof(e);
    if (const char* e = std::getenv("MD"))
      o.gradientVector = um::GradientVector::MaxDifference;
    um::FeatureResult r = um::computeStructureTensorFeatures(s.points, o);
    Scores sc = score(s, r);
    std::printf("variant %d: n=%zu detected %zu precision %.3f recall %.3f coverage %.3f\n",
      variant, s.points.size(), sc.detected, sc.precision, sc.recall, sc.coverage);
    printClasses("building", r);
    // distributions: G and |R| for points near vs far from edges
    std::vector<float> gn, gf, rn, rf, cn, cf;
    for (std::size_t i = 0; i < s.points.size(); ++i)
    {
      const double d = umtest::distanceToEdges(s.points[i], s.edges);
      if (d <= 1.0 * s.spacing)
      {
        gn.push_back(r.gradient[i]);
        cn.push_back(r.confidence[i]);
        rn.push_back(std::abs(r.response[i]));
      }
      else if (d > 4 * s.spacing)
      {
        gf.push_back(r.gradient[i]);
        cf.push_back(r.confidence[i]);
        rf.push_back(std::abs(r.response[i]));
      }
    }
    auto q = [](std::vector<float> v, double f) {
      std::sort(v.begin(), v.end());
      return v.empty() ? 0.f : v[std::min(v.size() - 1, size_t(f * v.size()))];
    };
    std::printf(" near: G q10 %.3g q50 %.3g q90 %.3g |R| q10 %.3g q50 %.3g q90 %.3g\n", q(gn, .1),
      q(gn, .5), q(gn, .9), q(rn, .1), q(rn, .5), q(rn, .9));
    std::printf(" far : G q50 %.3g q90 %.3g q99 %.3g |R| q50 %.3g q90 %.3g q99 %.3g q999 %.3g\n",
      q(gf, .5), q(gf, .9), q(gf, .99), q(rf, .5), q(rf, .9), q(rf, .99), q(rf, .999));
    std::printf(" conf near q10 %.3g q50 %.3g q90 %.3g far q50 %.3g q90 %.3g q99 %.3g\n", q(cn, .1),
      q(cn, .5), q(cn, .9), q(cf, .5), q(cf, .9), q(cf, .99));
  }
}
