#include "umFeatureMeasures.h"

#include "umCreaseAngle.h"
#include "umHausdorff.h"
#include "umMeshTopology.h"
#include "umTriangleBVH.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace um
{
namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Distances from `points` to the union of the listed edges of `mesh` (+inf without edges):
/// the edges become degenerate triangles (a, b, b), which the BVH treats as segments.
std::vector<double> edgeDistances(const std::vector<Vec3>& points, const TriangleMesh& mesh,
  const MeshTopology& topo, const std::vector<std::int32_t>& edges, int threads)
{
  if (edges.empty() || points.empty())
  {
    return std::vector<double>(points.size(), std::numeric_limits<double>::infinity());
  }
  TriangleMesh segments;
  segments.points.reserve(2 * edges.size());
  segments.triangles.reserve(edges.size());
  for (std::int32_t e : edges)
  {
    const auto& ab = topo.edges[static_cast<std::size_t>(e)];
    const std::int32_t first = static_cast<std::int32_t>(segments.points.size());
    segments.points.push_back(mesh.points[static_cast<std::size_t>(ab[0])]);
    segments.points.push_back(mesh.points[static_cast<std::size_t>(ab[1])]);
    segments.triangles.push_back(Tri{ first, first + 1, first + 1 });
  }
  const TriangleBVH bvh(segments, 4, threads);
  return pointDistances(points, bvh, threads);
}

Recall recallOf(const std::vector<double>& d, double tolerance, double wide)
{
  Recall r;
  r.samples = d.size();
  if (d.empty())
  {
    r.recall = r.wideRecall = kNaN;
    return r;
  }
  std::size_t in = 0, inWide = 0;
  for (double v : d)
  {
    in += v <= tolerance ? 1 : 0;
    inWide += v <= wide ? 1 : 0;
  }
  r.recall = static_cast<double>(in) / static_cast<double>(d.size());
  r.wideRecall = static_cast<double>(inWide) / static_cast<double>(d.size());
  return r;
}

std::vector<double> retention(
  const std::vector<double>& d, const std::vector<double>& tolerances, double spacing)
{
  std::vector<double> out;
  for (double t : tolerances)
  {
    if (d.empty())
    {
      out.push_back(kNaN);
      continue;
    }
    std::size_t in = 0;
    for (double v : d)
    {
      in += v <= t * spacing ? 1 : 0;
    }
    out.push_back(static_cast<double>(in) / static_cast<double>(d.size()));
  }
  return out;
}

void checkPositive(double v, const char* name)
{
  if (!(v > 0) || !std::isfinite(v))
  {
    throw Error(std::string("featureMeasures: ") + name + " must be finite and > 0");
  }
}

void checkAngle(double v, const char* name)
{
  if (!(v >= 0 && v <= 180))
  {
    throw Error(std::string("featureMeasures: ") + name + " must be in [0, 180] degrees");
  }
}
void checkOptions(const FeatureMeasureOptions& options)
{
  if (options.spacing < 0 || !std::isfinite(options.spacing))
  {
    throw Error("featureMeasures: spacing must be finite and >= 0 (0: the mean edge length)");
  }
  checkAngle(options.referenceCreaseAngle, "referenceCreaseAngle");
  checkAngle(options.comparedCreaseAngle, "comparedCreaseAngle");
  checkPositive(options.angleRadius, "angleRadius");
  checkPositive(options.sampleStep, "sampleStep");
  checkPositive(options.recallTolerance, "recallTolerance");
  checkPositive(options.wideRecallTolerance, "wideRecallTolerance");
  checkPositive(options.crestShift, "crestShift");
  for (double t : options.retentionTolerances)
  {
    checkPositive(t, "a retention tolerance");
  }
}

ProgressCallback part(const ProgressCallback& cb, double begin, double end)
{
  if (!cb)
  {
    return cb;
  }
  return [cb, begin, end](double f) { return cb(begin + f * (end - begin)); };
}
} // namespace

ValueSummary summarize(std::vector<double> values)
{
  ValueSummary s;
  s.count = values.size();
  if (values.empty())
  {
    s.mean = s.p95 = s.max = kNaN;
    return s;
  }
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double v : values)
  {
    sum += v;
  }
  s.mean = sum / static_cast<double>(values.size());
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * values.size()));
  s.p95 = values[std::max<std::size_t>(rank, 1) - 1];
  s.max = values.back();
  return s;
}

ReferenceFeatures analyzeReference(const TriangleMesh& reference,
  const std::vector<std::uint8_t>& marked, const FeatureMeasureOptions& options)
{
  validateMesh(reference, "featureMeasures: `reference`", true);
  if (!marked.empty() && marked.size() != reference.points.size())
  {
    throw Error("featureMeasures: `marked` has " + std::to_string(marked.size()) + " flags for " +
      std::to_string(reference.points.size()) + " reference points");
  }
  checkOptions(options);
  const int threads = options.threads;
  reportProgress(options.progress, 0.0);
  const MeshTopology topo = buildTopology(reference, threads);
  ReferenceFeatures r;
  r.spacing = options.spacing > 0 ? options.spacing : topo.meanEdgeLength;
  if (!(r.spacing > 0))
  {
    throw Error("featureMeasures: every edge of the reference has zero length (no spacing)");
  }
  const double s = r.spacing;
  const double radius = options.angleRadius * s;
  reportProgress(options.progress, 0.1);
  const SharpEdgeSet edges =
    classifyEdges(reference, topo, options.referenceCreaseAngle, radius, threads);
  reportProgress(options.progress, 0.6);

  // Crest samples, and every non-manifold edge (a crease by topology).
  std::vector<std::int32_t> sampleEdge;
  r.creaseSamples = creaseSamples(reference, topo, edges, options.referenceCreaseAngle, radius,
    options.sampleStep * s, options.crestShift * s, threads, &sampleEdge);
  {
    std::vector<std::int32_t> owner;
    const std::vector<Vec3> nm =
      sampleEdges(reference, topo, edges.nonManifold, options.sampleStep * s, &owner);
    r.creaseSamples.insert(r.creaseSamples.end(), nm.begin(), nm.end());
    for (std::int32_t k : owner)
    {
      sampleEdge.push_back(edges.nonManifold[static_cast<std::size_t>(k)]);
    }
  }
  std::sort(sampleEdge.begin(), sampleEdge.end());
  r.creaseEdges = static_cast<std::size_t>(
    std::unique(sampleEdge.begin(), sampleEdge.end()) - sampleEdge.begin());
  r.boundaryEdges = edges.boundary.size();
  r.nonManifoldEdges = edges.nonManifold.size();
  r.boundarySamples = sampleEdges(reference, topo, edges.boundary, options.sampleStep * s);
  reportProgress(options.progress, 0.85);

  r.hasMarks = !marked.empty();
  for (std::size_t i = 0; i < marked.size(); ++i)
  {
    if (marked[i])
    {
      r.markedPoints.push_back(reference.points[i]);
    }
  }
  for (std::int32_t v : creaseVertices(reference, topo, edges, options.referenceCreaseAngle, radius,
         options.crestShift * s, threads))
  {
    r.creaseVertexPoints.push_back(reference.points[static_cast<std::size_t>(v)]);
  }
  for (std::size_t f = 0; f < topo.faceArea.size(); ++f)
  {
    if (topo.faceArea[f] > 0)
    {
      r.faceCentroids.push_back(topo.faceCentroid[f]);
      r.faceNormals.push_back(topo.faceNormal[f]);
      r.faceAreas.push_back(topo.faceArea[f]);
    }
  }
  reportProgress(options.progress, 1.0);
  return r;
}

FeatureMeasures featureMeasures(
  const ReferenceFeatures& ref, const TriangleMesh& compared, const FeatureMeasureOptions& options)
{
  validateMesh(compared, "featureMeasures: `compared`", true);
  checkOptions(options);
  if (!(ref.spacing > 0))
  {
    throw Error("featureMeasures: the reference was not analysed (no spacing)");
  }
  const int threads = options.threads;
  reportProgress(options.progress, 0.0);
  const MeshTopology cmpTopo = buildTopology(compared, threads);
  FeatureMeasures r;
  r.spacing = ref.spacing;
  const double s = r.spacing;
  const SharpEdgeSet cmpEdges =
    classifyEdges(compared, cmpTopo, options.comparedCreaseAngle, options.angleRadius * s, threads);
  reportProgress(options.progress, 0.4);
  r.referenceCreaseEdges = ref.creaseEdges;
  r.referenceBoundaryEdges = ref.boundaryEdges;
  r.referenceNonManifoldEdges = ref.nonManifoldEdges;
  r.referenceCreaseVertices = ref.creaseVertexPoints.size();

  std::vector<std::int32_t> cmpCrease = cmpEdges.sharp;
  cmpCrease.insert(cmpCrease.end(), cmpEdges.nonManifold.begin(), cmpEdges.nonManifold.end());
  std::sort(cmpCrease.begin(), cmpCrease.end());
  r.comparedCreaseEdges = cmpCrease.size();
  r.comparedBoundaryEdges = cmpEdges.boundary.size();
  const double tol = options.recallTolerance * s, wide = options.wideRecallTolerance * s;
  r.crease =
    recallOf(edgeDistances(ref.creaseSamples, compared, cmpTopo, cmpCrease, threads), tol, wide);
  r.boundary = recallOf(
    edgeDistances(ref.boundarySamples, compared, cmpTopo, cmpEdges.boundary, threads), tol, wide);
  if (ref.hasMarks)
  {
    r.marked =
      recallOf(edgeDistances(ref.markedPoints, compared, cmpTopo, cmpCrease, threads), tol, wide);
  }
  else
  {
    r.marked.recall = r.marked.wideRecall = kNaN;
  }
  reportProgress(options.progress, 0.6);

  const TriangleBVH surface(compared, 4, threads);
  const std::vector<double> markedDist = ref.markedPoints.empty()
    ? std::vector<double>()
    : pointDistances(ref.markedPoints, surface, threads);
  const std::vector<double> creaseDist = ref.creaseVertexPoints.empty()
    ? std::vector<double>()
    : pointDistances(ref.creaseVertexPoints, surface, threads);
  r.markedError = summarize(markedDist);
  r.creaseVertexError = summarize(creaseDist);
  r.markedRetention = retention(markedDist, options.retentionTolerances, s);
  r.creaseVertexRetention = retention(creaseDist, options.retentionTolerances, s);
  reportProgress(options.progress, 0.75);

  // Normal deviation, area-weighted over the reference faces.
  std::vector<std::int32_t> nearest;
  pointDistances(ref.faceCentroids, surface, threads, &nearest);
  std::vector<std::pair<double, double>> angleArea;
  angleArea.reserve(ref.faceCentroids.size());
  double areaSum = 0, weighted = 0;
  for (std::size_t k = 0; k < ref.faceCentroids.size(); ++k)
  {
    const Vec3& n = ref.faceNormals[k];
    const Vec3& m = cmpTopo.faceNormal[static_cast<std::size_t>(nearest[k])];
    if (m.squaredNorm() == 0)
    {
      continue; // the closest compared face is degenerate: no normal to compare with
    }
    const double a = ref.faceAreas[k];
    const double deg = std::atan2(n.cross(m).norm(), n.dot(m)) * (180.0 / 3.14159265358979323846);
    angleArea.emplace_back(deg, a);
    areaSum += a;
    weighted += a * deg;
  }
  if (areaSum > 0)
  {
    r.normalDeviationMean = weighted / areaSum;
    std::sort(angleArea.begin(), angleArea.end());
    double acc = 0;
    r.normalDeviationP95 = angleArea.back().first;
    for (const auto& aa : angleArea)
    {
      acc += aa.second;
      if (acc >= 0.95 * areaSum)
      {
        r.normalDeviationP95 = aa.first;
        break;
      }
    }
  }
  else
  {
    r.normalDeviationMean = r.normalDeviationP95 = kNaN;
  }
  reportProgress(options.progress, 1.0);
  return r;
}

FeatureMeasures featureMeasures(const TriangleMesh& reference, const TriangleMesh& compared,
  const std::vector<std::uint8_t>& marked, const FeatureMeasureOptions& options)
{
  validateMesh(reference, "featureMeasures: `reference`", true);
  validateMesh(compared, "featureMeasures: `compared`", true);
  const ReferenceFeatures ref = analyzeReference(reference, marked,
    [&]
    {
      FeatureMeasureOptions o = options;
      o.progress = part(options.progress, 0.0, 0.7);
      return o;
    }());
  FeatureMeasureOptions o = options;
  o.progress = part(options.progress, 0.7, 1.0);
  return featureMeasures(ref, compared, o);
}
} // namespace um
