// The decimate stage: vtkFeaturePreservingDecimate's options, configuration and run.
#include "umCliStages.h"

#include "umCliIO.h"
#include "umCliStageRun.h"

#include "vtkDataArray.h"
#include "vtkFeaturePreservingDecimate.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

namespace umCli
{
namespace
{
const std::vector<std::string> penalties = { "none", "additive", "multiplicative", "lock" };
} // namespace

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
} // namespace umCli
