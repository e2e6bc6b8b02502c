#include "umCliStages.h"

#include "umCliIO.h"

#include "vtkAbstractArray.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkFeaturePreservingDecimate.h"
#include "vtkHausdorffCompare.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoissonSurface.h"
#include "vtkPolyData.h"
#include "vtkStructureTensorFeatures.h"
#include "vtkTable.h"
#include "vtkVariant.h"

#include <cstdio>
#include <sstream>

namespace umCli
{
std::string fmt(double value, int digits)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
  return buffer;
}

namespace
{
const std::vector<std::string> orientations = { "up", "viewpoint", "propagate", "auto" };
const std::vector<std::string> modes = { "relative", "absolute" };
const std::vector<std::string> penalties = { "none", "additive", "multiplicative", "lock" };
const std::vector<std::string> directions = { "ref", "cmp", "symmetric" };

int threads(const Options& options)
{
  return options.integer("threads", 0, 1024);
}

/// Runs `filter` (inputs already set) as stage `name`; throws RunError with the filter's first
/// error. Returns output `port` as a copy independent of the filter.
vtkSmartPointer<vtkPolyData> runStage(vtkAlgorithm* filter, const std::string& name, int port = 0)
{
  watch(filter);
  Progress::instance().attach(filter, name);
  Progress::instance().start(name);
  clearErrors();
  const int ok = filter->GetExecutive()->Update();
  Progress::instance().finish();
  std::string error = lastError();
  if (error.empty() && !ok)
  {
    error = lastOutputWindowError();
    if (error.empty())
    {
      error = "the filter failed";
    }
  }
  if (!error.empty())
  {
    throw RunError(name + ": " + error);
  }
  vtkPolyData* out = vtkPolyData::SafeDownCast(filter->GetOutputDataObject(port));
  if (!out)
  {
    throw RunError(name + ": no output");
  }
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(out);
  return copy;
}

std::string vec3(const double v[3])
{
  return fmt(v[0]) + "," + fmt(v[1]) + "," + fmt(v[2]);
}
} // namespace

void addReconstructOptions(Options& o)
{
  vtkNew<vtkPoissonSurface> d;
  o.add("depth", "N", std::to_string(d->GetDepth()), "maximum octree depth (1-12)")
    .add("samples-per-node", "X", fmt(d->GetSamplesPerNode()),
      "minimum samples per octree node (larger smooths noise)")
    .add("point-weight", "X", fmt(d->GetPointWeight()), "screening weight")
    .add("scale", "X", fmt(d->GetScale()), "reconstruction cube / bounding cube (1-10)")
    .add("trim", "D", fmt(d->GetTrimDistance()),
      "remove faces farther than D from every sample (input units); 0 keeps all")
    .add("orientation", "auto|up|viewpoint|propagate", orientations[d->GetNormalOrientation()],
      "orientation rule of estimated or repaired normals")
    .add("viewpoint", "X,Y,Z", vec3(d->GetViewpoint()), "viewpoint for --orientation viewpoint")
    .add("neighbours", "N", std::to_string(d->GetNormalNeighbours()),
      "neighbours for PCA normals (3-256)")
    .flag("ignore-normals", "estimate normals even when the input has them")
    .flag("no-repair-normals", "keep the input normals' orientation as given");
}

void addFeaturesOptions(Options& o)
{
  vtkNew<vtkStructureTensorFeatures> d;
  std::string scales;
  for (int i = 0; i < d->GetNumberOfScales(); ++i)
  {
    scales += (i ? "," : "") + fmt(d->GetScale(i));
  }
  o.add("scales", "A,B,C", scales, "neighbourhood radii in units of the mean spacing")
    .add("mode", "relative|absolute", modes[d->GetThresholdMode()],
      "threshold mode (relative is unit-free)")
    .add("spacing", "X", fmt(d->GetMeanSpacing()), "mean point spacing; 0 measures it")
    .add("k", "X", fmt(d->GetK()), "K of the response e0 e1 e2 - K (e0+e1+e2)^3")
    .add("gradient-threshold", "X", fmt(d->GetGradientThreshold()),
      "absolute mode: threshold on the confidence gradient")
    .add("response-threshold", "X", fmt(d->GetResponseThreshold()),
      "absolute mode: threshold on the response")
    .add("relative-gradient-threshold", "X", fmt(d->GetRelativeGradientThreshold()),
      "relative mode: gradient threshold")
    .add("relative-response-threshold", "X", fmt(d->GetRelativeResponseThreshold()),
      "relative mode: response threshold");
}

void addDecimateOptions(Options& o)
{
  vtkNew<vtkFeaturePreservingDecimate> d;
  o.add("target", "F", fmt(d->GetTargetReduction()),
     "fraction of the faces to remove, in [0,1) (0.9 keeps 10%)")
    .add("faces", "N", "", "number of faces to reach (instead of --target)")
    .add("max-error", "E", "", "also stop when the cheapest collapse costs more than E (squared units)")
    .add("penalty", "none|additive|multiplicative|lock", penalties[d->GetFeaturePenalty()],
      "protection of feature vertices (none when the input has no feature array and this is not given)")
    .add("penalty-scale", "X", fmt(d->GetPenaltyScale()), "additive: factor on the mean vertex cost")
    .add("feature-weight", "X", fmt(d->GetFeatureWeight()), "multiplicative: factor on a feature's cost")
    .add("feature-array", "NAME", "IsFeature", "point array marking features (non-zero)")
    .add("locked-array", "NAME", "", "point array whose non-zero vertices never move")
    .add("virtual-pairs", "D", fmt(d->GetVirtualPairDistance()),
      "also merge unconnected vertices closer than D, joining nearby parts "
      "(needs --allow-non-manifold --no-preserve-topology; 0: edges only)")
    .add("max-normal-deviation", "DEG", fmt(d->GetMaximumNormalDeviation()),
      "refuse collapses rotating a face normal more (0: off)")
    .add("min-quality", "Q", fmt(d->GetMinimumTriangleQuality()),
      "refuse collapses making a triangle of lower quality (0: off)")
    .add("max-valence", "N", std::to_string(d->GetMaximumValence()),
      "refuse collapses leaving a vertex with more faces (0: no limit)")
    .add("area-weighting", "A", fmt(d->GetAreaWeighting()),
      "share of a face's quadric weight given by its area, the rest by the mean area, in [0,1]")
    .add("boundary-weight", "W", fmt(d->GetBoundaryWeight()), "weight of boundary constraint planes")
    .flag("no-boundary-constraints", "no boundary constraint planes")
    .flag("lock-boundary", "never move nor remove boundary vertices")
    .flag("no-preserve-topology", "allow holes to open or close")
    .flag("allow-non-manifold", "skip the link condition");
}

void addCompareOptions(Options& o)
{
  o.add("direction", "symmetric|ref|cmp", "symmetric",
     "sample the reference (ref), the compared mesh (cmp) or both")
    .add("face-samples", "N", "0", "extra area-uniform samples per sampled mesh (0: vertices only)")
    .add("face-density", "X", "0", "when --face-samples is 0: samples per unit area")
    .add("seed", "N", "1", "seed of the face samples");
}

namespace
{
void configureReconstruct(vtkPoissonSurface* f, const Options& o)
{
  f->SetDepth(o.integer("depth", 1, 12));
  f->SetSamplesPerNode(o.number("samples-per-node", 0.0, 1000.0));
  f->SetPointWeight(o.number("point-weight", 0.0, 1000.0));
  f->SetScale(o.number("scale", 1.0, 10.0));
  f->SetTrimDistance(o.number("trim", 0.0, 1e300));
  f->SetNormalOrientation(o.choice("orientation", orientations));
  const std::vector<double> vp = o.numbers("viewpoint", -1e300, 1e300);
  if (vp.size() != 3)
  {
    throw UsageError("option --viewpoint needs three numbers X,Y,Z");
  }
  f->SetViewpoint(vp[0], vp[1], vp[2]);
  f->SetNormalNeighbours(o.integer("neighbours", 3, 256));
  f->SetUseInputNormals(!o.isSet("ignore-normals"));
  f->SetRepairNormals(!o.isSet("no-repair-normals"));
  f->SetNumberOfThreads(threads(o));
}
}

vtkSmartPointer<vtkPolyData> runReconstruct(
  vtkPolyData* cloud, const Options& o, StageRecord& record)
{
  vtkNew<vtkPoissonSurface> f;
  configureReconstruct(f, o);
  f->SetInputData(cloud);
  StageMeter meter("reconstruct");
  auto out = runStage(f, "reconstruct");
  const long long faces = countTriangles(out);
  if (faces == 0)
  {
    throw RunError("reconstruct: the reconstruction has no faces (too few points, or --trim too small?)");
  }
  record = meter.stop(thousands(faces) + " faces");
  return out;
}

namespace
{
void configureFeatures(vtkStructureTensorFeatures* f, const Options& o)
{
  const std::vector<double> scales = o.numbers("scales", 1e-6, 1e6);
  f->SetNumberOfScales(static_cast<int>(scales.size()));
  for (std::size_t i = 0; i < scales.size(); ++i)
  {
    f->SetScale(static_cast<int>(i), scales[i]);
  }
  f->SetThresholdMode(o.choice("mode", modes));
  f->SetMeanSpacing(o.number("spacing", 0.0, 1e300));
  f->SetK(o.number("k", 0.0, 1.0));
  f->SetGradientThreshold(o.number("gradient-threshold", -1e300, 1e300));
  f->SetResponseThreshold(o.number("response-threshold", -1e300, 1e300));
  f->SetRelativeGradientThreshold(o.number("relative-gradient-threshold", -1e300, 1e300));
  f->SetRelativeResponseThreshold(o.number("relative-response-threshold", -1e300, 1e300));
  f->SetNumberOfThreads(threads(o));
}
}

vtkSmartPointer<vtkPolyData> runFeatures(vtkPolyData* data, const Options& o, StageRecord& record)
{
  vtkNew<vtkStructureTensorFeatures> f;
  configureFeatures(f, o);
  f->SetInputData(data);
  StageMeter meter("features");
  auto out = runStage(f, "features");
  const double n = static_cast<double>(std::max<vtkIdType>(1, out->GetNumberOfPoints()));
  record = meter.stop(thousands(f->GetNumberOfFeatures()) + " feature points (" +
    fmt(100.0 * static_cast<double>(f->GetNumberOfFeatures()) / n, 3) + "%), spacing " +
    fmt(f->GetUsedMeanSpacing(), 3));
  return out;
}

namespace
{
void configureDecimate(vtkFeaturePreservingDecimate* f, const Options& o)
{
  if (o.given("faces"))
  {
    if (o.given("target"))
    {
      throw UsageError("give either --target or --faces, not both");
    }
    f->SetTargetNumberOfFaces(o.integer64("faces", 0, VTK_ID_MAX));
  }
  else
  {
    f->SetTargetReduction(o.number("target", 0.0, 0.999999));
  }
  if (o.given("max-error"))
  {
    f->SetMaximumError(o.number("max-error", 0.0, 1e300));
  }
  o.choice("penalty", penalties);
  f->SetPenaltyScale(o.number("penalty-scale", 0.0, 1e300));
  f->SetFeatureWeight(o.number("feature-weight", 1.0, 1e300));
  f->SetVirtualPairDistance(o.number("virtual-pairs", 0.0, 1e300));
  if (f->GetVirtualPairDistance() > 0 &&
    !(o.isSet("allow-non-manifold") && o.isSet("no-preserve-topology")))
  {
    throw UsageError("--virtual-pairs joins separate parts: it needs --allow-non-manifold and "
                     "--no-preserve-topology");
  }
  f->SetMaximumNormalDeviation(o.number("max-normal-deviation", 0.0, 180.0));
  f->SetMinimumTriangleQuality(o.number("min-quality", 0.0, 1.0));
  f->SetMaximumValence(o.integer("max-valence", 0, 1 << 30));
  f->SetAreaWeighting(o.number("area-weighting", 0.0, 1.0));
  f->SetBoundaryWeight(o.number("boundary-weight", 0.0, 1e300));
  f->SetBoundaryConstraints(!o.isSet("no-boundary-constraints"));
  f->SetLockBoundary(o.isSet("lock-boundary"));
  f->SetPreserveTopology(!o.isSet("no-preserve-topology"));
  f->SetPreventNonManifold(!o.isSet("allow-non-manifold"));
  f->SetNumberOfThreads(threads(o));
}
}

vtkSmartPointer<vtkPolyData> runDecimate(
  vtkPolyData* mesh, const Options& o, StageRecord& record, std::string& note)
{
  if (!hasSurface(mesh))
  {
    throw RunError("decimate: the input has no faces (a point cloud? run reconstruct first)");
  }
  vtkNew<vtkFeaturePreservingDecimate> f;
  configureDecimate(f, o);
  const std::string featureArray = o.str("feature-array");
  int penalty = o.choice("penalty", penalties);
  vtkDataArray* mask = mesh->GetPointData()->GetArray(featureArray.c_str());
  if (penalty != vtkFeaturePreservingDecimate::NONE && !mask)
  {
    if (o.given("penalty"))
    {
      throw RunError("decimate: --penalty " + o.str("penalty") + " needs the point array '" +
        featureArray + "', which the input has not (run urbanmesh features first)");
    }
    penalty = vtkFeaturePreservingDecimate::NONE;
    note = "decimate: the input has no '" + featureArray +
      "' point array: feature penalty none (run urbanmesh features first, or give --penalty)";
  }
  f->SetFeaturePenalty(penalty);
  f->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, featureArray.c_str());
  if (!o.str("locked-array").empty())
  {
    if (!mesh->GetPointData()->GetArray(o.str("locked-array").c_str()))
    {
      throw RunError("decimate: the input has no point array '" + o.str("locked-array") + "'");
    }
    f->SetLockedArrayName(o.str("locked-array").c_str());
  }
  f->SetInputData(mesh);
  StageMeter meter("decimate");
  auto out = runStage(f, "decimate");
  std::string detail = thousands(countTriangles(out)) + " faces (penalty " + penalties[penalty];
  if (f->GetVirtualPairDistance() > 0)
  {
    detail += ", " + thousands(f->GetNumberOfVirtualCollapses()) + " of " +
      thousands(f->GetNumberOfVirtualPairs()) + " virtual pairs merged";
  }
  record = meter.stop(detail + ")");
  return out;
}

namespace
{
void configureCompare(vtkHausdorffCompare* f, const Options& o)
{
  const int direction = o.choice("direction", directions);
  f->SetDirection(direction == 0 ? vtkHausdorffCompare::REFERENCE_TO_COMPARED
      : direction == 1           ? vtkHausdorffCompare::COMPARED_TO_REFERENCE
                                 : vtkHausdorffCompare::SYMMETRIC);
  f->SetNumberOfFaceSamples(o.integer64("face-samples", 0, VTK_ID_MAX));
  f->SetFaceSampleDensity(o.number("face-density", 0.0, 1e300));
  f->SetSeed(o.integer("seed", 0, VTK_INT_MAX));
  f->SetNumberOfThreads(threads(o));
}
}

void checkOptions(const Options& o, bool reconstruct, bool features, bool decimate, bool compare)
{
  if (reconstruct)
  {
    vtkNew<vtkPoissonSurface> f;
    configureReconstruct(f, o);
  }
  if (features)
  {
    vtkNew<vtkStructureTensorFeatures> f;
    configureFeatures(f, o);
  }
  if (decimate)
  {
    vtkNew<vtkFeaturePreservingDecimate> f;
    configureDecimate(f, o);
  }
  if (compare)
  {
    vtkNew<vtkHausdorffCompare> f;
    configureCompare(f, o);
  }
}

CompareStats runCompare(vtkPolyData* reference, vtkPolyData* compared, const Options& o,
  StageRecord& record, vtkSmartPointer<vtkPolyData>* withDistances)
{
  if (!hasSurface(reference))
  {
    throw RunError("compare: the reference has no faces (a point cloud?)");
  }
  if (!hasSurface(compared))
  {
    throw RunError("compare: the compared surface has no faces (a point cloud?)");
  }
  vtkNew<vtkHausdorffCompare> f;
  configureCompare(f, o);
  const int direction = o.choice("direction", directions);
  f->SetReferenceData(reference);
  f->SetComparedData(compared);
  StageMeter meter("compare");
  auto sampled = runStage(f, "compare", direction == 1 ? 1 : 0);
  vtkTable* table = vtkTable::SafeDownCast(f->GetOutputDataObject(2));
  auto column = [table](const std::string& name, double& value) {
    vtkAbstractArray* a = table ? table->GetColumnByName(name.c_str()) : nullptr;
    if (a && a->GetNumberOfTuples() > 0)
    {
      value = a->GetVariantValue(0).ToDouble();
      return true;
    }
    return false;
  };
  CompareStats s;
  s.refToCmp = column("ReferenceToCompared_Samples", s.refToCmpSamples);
  column("ReferenceToCompared_Mean", s.refToCmpMean);
  column("ReferenceToCompared_RMS", s.refToCmpRms);
  column("ReferenceToCompared_Max", s.refToCmpMax);
  s.cmpToRef = column("ComparedToReference_Samples", s.cmpToRefSamples);
  column("ComparedToReference_Mean", s.cmpToRefMean);
  column("ComparedToReference_RMS", s.cmpToRefRms);
  column("ComparedToReference_Max", s.cmpToRefMax);
  column("Hausdorff", s.hausdorff);
  column("ReferenceDiagonal", s.diagonal);
  column("ReferenceFaces", s.referenceFaces);
  column("ComparedFaces", s.comparedFaces);
  column("CompressionRatio", s.compression);
  record = meter.stop("Hausdorff " + fmt(s.hausdorff));
  if (withDistances)
  {
    *withDistances = sampled;
  }
  return s;
}

std::string formatCompare(const CompareStats& s)
{
  std::ostringstream os;
  const double diag = s.diagonal > 0 ? s.diagonal : 1.0;
  auto pct = [diag](double v) { return fmt(100.0 * v / diag, 3) + "%"; };
  char line[256];
  os << "faces: reference " << thousands(static_cast<long long>(s.referenceFaces)) << ", compared "
     << thousands(static_cast<long long>(s.comparedFaces)) << ", compression ratio "
     << fmt(s.compression, 4) << " (compared/reference)\n";
  os << "reference bounding-box diagonal: " << fmt(s.diagonal, 6) << "\n";
  std::snprintf(line, sizeof(line), "%-22s %10s %12s %12s %12s\n", "distance", "samples", "mean",
    "RMS", "max");
  os << line;
  auto row = [&](const char* name, double n, double mean, double rms, double max) {
    std::snprintf(line, sizeof(line), "%-22s %10s %12s %12s %12s\n", name,
      thousands(static_cast<long long>(n)).c_str(), fmt(mean).c_str(), fmt(rms).c_str(),
      fmt(max).c_str());
    os << line;
    std::snprintf(line, sizeof(line), "%-22s %10s %12s %12s %12s\n", "  % of diagonal", "",
      pct(mean).c_str(), pct(rms).c_str(), pct(max).c_str());
    os << line;
  };
  if (s.refToCmp)
  {
    row("reference -> compared", s.refToCmpSamples, s.refToCmpMean, s.refToCmpRms, s.refToCmpMax);
  }
  if (s.cmpToRef)
  {
    row("compared -> reference", s.cmpToRefSamples, s.cmpToRefMean, s.cmpToRefRms, s.cmpToRefMax);
  }
  os << "Hausdorff distance: " << fmt(s.hausdorff) << " (" << pct(s.hausdorff) << " of diagonal)\n";
  return os.str();
}
} // namespace umCli
