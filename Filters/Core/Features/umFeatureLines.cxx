// extractFeatureLines(): input checks, the spacing and the order of the steps. The steps live
// in umFeatureLinesCrease.cxx (1), umFeatureLinesThinning.cxx (2, 3), umFeatureLinesGraph.cxx
// (4, 4b), umFeatureLinesCleanup.cxx (5) and umFeatureLinesChains.cxx (6, 7); the method is
// described in umFeatureLines.h.
#include "umFeatureLines.h"
#include "umFeatureLinesInternal.h"

#include "umParallel.h"

#include <cmath>
#include <string>

namespace um
{
namespace
{
void checkOption(bool ok, const char* what)
{
  if (!ok)
  {
    throw Error(std::string("extractFeatureLines: ") + what);
  }
}
} // namespace

FeatureLineResult extractFeatureLines(const std::vector<Vec3>& points,
  const std::vector<Tri>& triangles, const std::vector<std::uint8_t>& featureMask,
  const FeatureLineOptions& options)
{
  using namespace detail::featurelines;
  const std::size_t nv = points.size();
  checkOption(featureMask.empty() || featureMask.size() == nv,
    "the feature mask must have one value per point (or be empty)");
  checkOption(nv < std::size_t(INT32_MAX), "too many points");
  checkOption(allFinite(points), "a point coordinate is NaN or infinite");
  for (const Tri& t : triangles)
  {
    for (std::int32_t v : t)
    {
      checkOption(
        v >= 0 && std::size_t(v) < nv, "a triangle refers to a point that does not exist");
    }
  }
  auto finiteNonNeg = [](double x) { return std::isfinite(x) && x >= 0; };
  checkOption(finiteNonNeg(options.spacing), "spacing must be finite and >= 0");
  checkOption(std::isfinite(options.creaseScale) && options.creaseScale > 0,
    "creaseScale must be finite and > 0");
  checkOption(finiteNonNeg(options.creaseAngle) && options.creaseAngle <= 180,
    "creaseAngle must be in [0, 180]");
  checkOption(finiteNonNeg(options.maxDirectionDeviation) && options.maxDirectionDeviation <= 90,
    "maxDirectionDeviation must be in [0, 90]");
  checkOption(finiteNonNeg(options.spurLength), "spurLength must be finite and >= 0");
  checkOption(finiteNonNeg(options.gapLength), "gapLength must be finite and >= 0");
  checkOption(std::isfinite(options.weakCreaseFactor) && options.weakCreaseFactor > 0 &&
      options.weakCreaseFactor <= 1,
    "weakCreaseFactor must be in (0, 1]");
  checkOption(
    options.maskDilation >= 0 && options.maskDilation <= 64, "maskDilation must be in [0, 64]");
  checkOption(finiteNonNeg(options.minLineLength), "minLineLength must be finite and >= 0");
  checkOption(options.minLineEdges >= 0, "minLineEdges must be >= 0");
  checkOption(finiteNonNeg(options.cornerAngle) && options.cornerAngle <= 180,
    "cornerAngle must be in [0, 180]");
  checkOption(finiteNonNeg(options.cornerScale), "cornerScale must be finite and >= 0");

  FeatureLineResult result;
  result.isCorner.assign(nv, 0);
  result.creaseAngle.assign(nv, 0.f);
  const int threads = options.threads;
  const std::size_t nf = triangles.size();
  reportProgress(options.progress, 0.0);

  // Face normals scaled by area; spacing = mean edge length (chunk sums in chunk order).
  std::vector<Vec3> normalArea(nf);
  constexpr std::size_t kGrain = 4096;
  const double lengthSum = parallelReduce(
    nf, kGrain, 0.0,
    [&](std::size_t b, std::size_t e)
    {
      double sum = 0;
      for (std::size_t f = b; f < e; ++f)
      {
        const Vec3& p0 = points[triangles[f][0]];
        const Vec3& p1 = points[triangles[f][1]];
        const Vec3& p2 = points[triangles[f][2]];
        normalArea[f] =
          degenerate(triangles[f]) ? Vec3::Zero() : Vec3(0.5 * (p1 - p0).cross(p2 - p0));
        sum += (p1 - p0).norm() + (p2 - p1).norm() + (p0 - p2).norm();
      }
      return sum;
    },
    [](double acc, double length) { return acc + length; }, threads);
  double h = options.spacing;
  if (!(h > 0))
  {
    h = nf ? lengthSum / (3.0 * nf) : 0.0;
  }
  result.spacing = h;
  if (!(h > 0) || nf == 0)
  {
    return result;
  }
  const VertexFaces vf = buildVertexFaces(nv, triangles);
  reportProgress(options.progress, 0.1);

  const CreaseField field =
    computeCreaseField(points, triangles, vf, normalArea, featureMask, options, h, result);
  std::vector<std::uint8_t> inS = selectCandidates(field, vf, triangles, options, result);
  reportProgress(options.progress, 0.82);
  thinCandidates(inS, field, vf, triangles, result);
  reportProgress(options.progress, 0.9);
  LineGraph g = buildLineGraph(points, triangles, vf, inS, field, options, result);
  bridgeGaps(g, points, triangles, vf, field, options, h);
  cutSpurs(g, points, options, h);
  dropShortPieces(g, points, options, h);
  reportProgress(options.progress, 0.95);
  chainLines(g, points, featureMask, field, options, h, result);
  reportProgress(options.progress, 1.0);
  return result;
}
} // namespace um
