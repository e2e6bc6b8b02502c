// The decimate stage: vtkFeaturePreservingDecimate's options, configuration and run.
#include "umCliStages.h"

#include "umCliDiagnostics.h"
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
// Indexed by vtkFeaturePreservingDecimate::PenaltyType (NONE ... LINES).
const std::vector<std::string> penalties = { "none", "additive", "multiplicative", "lock",
  "lines" };
// Indexed by vtkFeaturePreservingDecimate::CostFunctionType (GARLAND_HECKBERT, LINDSTROM_TURK,
// _LAZY).
const std::vector<std::string> costs = { "gh", "lt", "lt-lazy" };

/// The face budget. --target is VTK's TargetReduction, the fraction removed, while the word
/// reads as what is kept (--target 0.05 kept 95%): it still works, for old scripts, with a
/// warning that names the unambiguous flags.
void setBudget(vtkFeaturePreservingDecimate* f, const Options& o)
{
  std::string given;
  int count = 0;
  for (const char* name : { "keep", "reduction", "faces", "target" })
  {
    if (o.given(name))
    {
      given += (count++ ? " and --" : "--") + std::string(name);
    }
  }
  if (count > 1)
  {
    throw UsageError("give only one of --keep, --reduction, --faces (got " + given + ")");
  }
  if (o.given("faces"))
  {
    f->SetTargetNumberOfFaces(o.integer64("faces", 0, VTK_ID_MAX));
  }
  else if (o.given("reduction") || o.given("target"))
  {
    const std::string name = o.given("reduction") ? "reduction" : "target";
    const double reduction = o.fraction(name, 0.0, 0.999999);
    f->SetTargetReduction(reduction);
    if (name == "target")
    {
      addWarning("--target " + o.str("target") + " removes " + fmt(100.0 * reduction, 3) +
        "% of the faces and keeps " + fmt(100.0 * (1.0 - reduction), 3) +
        "% (it is VTK's TargetReduction); --target is deprecated: say --keep " +
        fmt(1.0 - reduction) + " (fraction kept) or --reduction " + o.str("target") +
        " (fraction removed)");
    }
  }
  else
  {
    f->SetTargetReduction(1.0 - o.fraction("keep", 1e-6, 1.0));
  }
}
} // namespace

std::string keptLine(long long before, long long after)
{
  const double percent =
    before > 0 ? 100.0 * static_cast<double>(after) / static_cast<double>(before) : 0.0;
  return "kept " + fmt(percent, 3) + "% of the faces (" + thousands(before) + " -> " +
    thousands(after) + ")";
}

void addDecimateOptions(Options& o, bool budget)
{
  vtkNew<vtkFeaturePreservingDecimate> d;
  if (budget)
  {
    // The budget: one of --keep, --reduction, --faces (--target: the old name of --reduction).
    o.add("keep", "F", fmt(1.0 - d->GetTargetReduction()),
       "fraction of the faces to KEEP, in (0,1]: 0.05 keeps 5% (used when no other budget is "
       "given)")
      .add("reduction", "F", "",
        "fraction of the faces to REMOVE, in [0,1) (VTK's TargetReduction): 0.95 keeps 5%")
      .add("faces", "N", "", "number of faces (triangles) to keep")
      .add("target", "F", "",
        "deprecated name of --reduction (it reads backwards: --target 0.05 keeps 95%); warns");
  }
  o.add("max-error", "E", "",
     "also stop when the cheapest collapse costs more than E (a quadric error: squared input "
     "units)")
    .add("penalty", "none|additive|multiplicative|lock|lines", penalties[d->GetFeaturePenalty()],
      "protection of features; lines: crease edges between feature vertices (none when the "
      "input has no feature array) become constraints, their vertices "
      "slide along the crease, junctions stay; additive: the thesis' penalty (eq. 4.5; with "
      "--cost gh the thesis' mode); the others need the feature array (none when it is missing "
      "and --penalty is not given)")
    .flag(
      "lock-line-ends", "lines: line ends never move (default: they may slide along their line)")
    .add("cost", "gh|lt|lt-lazy", costs[d->GetCostFunction()],
      "cost and placement: Garland-Heckbert quadrics (fastest; the thesis), Lindstrom-Turk "
      "(memoryless, volume-preserving; lower error, serial) or its lazy variant (nearly the same "
      "error, parallel)")
    .add("penalty-scale", "X", fmt(d->GetPenaltyScale()),
      "additive: added cost of moving a feature vertex, in mean vertex costs")
    .add("feature-weight", "X", fmt(d->GetFeatureWeight()),
      "multiplicative: factor (>= 1) on a feature vertex's cost")
    .add("feature-array", "NAME", "IsFeature", "point array marking features (non-zero)")
    .add("locked-array", "NAME", "", "point array whose non-zero vertices never move")
    .add("virtual-pairs", "D", fmt(d->GetVirtualPairDistance()),
      "also merge unconnected vertices closer than D (input units), joining nearby parts "
      "(needs --allow-non-manifold --no-preserve-topology; the default penalty then becomes "
      "none, as lines refuses them; 0: edges only)")
    .add("max-normal-deviation", "DEG", fmt(d->GetMaximumNormalDeviation()),
      "refuse collapses rotating a face normal by more degrees (0: off)")
    .add("min-quality", "Q", fmt(d->GetMinimumTriangleQuality()),
      "refuse collapses making a triangle of lower quality, a fraction: 4 sqrt(3) area / sum of "
      "squared "
      "edges, 1 equilateral, 0 degenerate (0: off)")
    .add("max-valence", "N", std::to_string(d->GetMaximumValence()),
      "refuse collapses leaving a vertex with more faces (0: no limit)")
    .add("area-weighting", "A", fmt(d->GetAreaWeighting()),
      "fraction of a face's quadric weight given by its area, the rest by the mean area, in [0,1]")
    .add("boundary-weight", "W", fmt(d->GetBoundaryWeight()),
      "weight of boundary constraint planes, times the squared edge length")
    .flag("no-boundary-constraints", "no boundary constraint planes")
    .flag("lock-boundary", "never move nor remove boundary vertices")
    .flag("no-preserve-topology", "allow holes to open or close")
    .flag("allow-non-manifold", "skip the link condition")
    .add("fit-iterations", "N", std::to_string(d->GetFitIterations()),
      "rounds of a final fit that moves the output vertices (not the faces) closer to the "
      "input's points; locked vertices and line vertices stay (0: off)")
    .add("fit-feature-weight", "X", fmt(d->GetFitFeatureWeight()),
      "weight in the final fit of an input point the feature array marks, against 1 for the "
      "others: the output follows the feature vertices more closely (1: all the same)")
    .add("fit-normal-weight", "X", fmt(d->GetFitNormalWeight()),
      "> 0: the final fit also turns each output face toward the mean normal of the input "
      "points nearest it (sharper creases, higher mean distance; 0: off)")
    .flag("cut-handles",
      "where the link condition refuses a collapse around a handle or a neck (a loop of three "
      "edges that is not a face), cut the surface along the loop and close both sides: the "
      "output stays manifold, its handles open (default: kept)");
}

void configureDecimate(vtkFeaturePreservingDecimate* f, const Options& o)
{
  if (o.declared("keep"))
  {
    setBudget(f, o); // `urbanmesh lod` has levels instead
  }
  if (o.given("max-error"))
  {
    f->SetMaximumError(o.number("max-error", 0.0, 1e300));
  }
  o.choice("penalty", penalties);
  f->SetCostFunction(o.choice("cost", costs));
  f->SetLockLineEnds(o.isSet("lock-line-ends"));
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
  f->SetMinimumTriangleQuality(o.fraction("min-quality", 0.0, 1.0));
  f->SetMaximumValence(o.integer("max-valence", 0, 1 << 30));
  f->SetAreaWeighting(o.fraction("area-weighting", 0.0, 1.0));
  f->SetBoundaryWeight(o.number("boundary-weight", 0.0, 1e300));
  f->SetBoundaryConstraints(!o.isSet("no-boundary-constraints"));
  f->SetLockBoundary(o.isSet("lock-boundary"));
  f->SetPreserveTopology(!o.isSet("no-preserve-topology"));
  f->SetPreventNonManifold(!o.isSet("allow-non-manifold"));
  f->SetCutHandles(o.isSet("cut-handles"));
  f->SetFitIterations(o.integer("fit-iterations", 0, 100));
  f->SetFitFeatureWeight(o.number("fit-feature-weight", 0.0, 100.0));
  f->SetFitNormalWeight(o.number("fit-normal-weight", 0.0, 100.0));
  f->SetNumberOfThreads(threads(o));
}

int prepareDecimate(
  vtkFeaturePreservingDecimate* f, vtkPolyData* mesh, const Options& o, std::string& note)
{
  if (!hasSurface(mesh))
  {
    throw RunError("decimate: the input has no faces (a point cloud? run reconstruct first)");
  }
  configureDecimate(f, o);
  const std::string featureArray = o.str("feature-array");
  int penalty = o.choice("penalty", penalties);
  vtkDataArray* mask = mesh->GetPointData()->GetArray(featureArray.c_str());
  if (f->GetVirtualPairDistance() > 0)
  {
    // Virtual pairs are Garland-Heckbert's (1997); the default LINES refuses them.
    if (penalty == vtkFeaturePreservingDecimate::LINES && o.given("penalty"))
    {
      throw UsageError("--virtual-pairs does not combine with --penalty lines");
    }
    if (penalty == vtkFeaturePreservingDecimate::LINES)
    {
      penalty = vtkFeaturePreservingDecimate::NONE;
      note = "decimate: virtual pairs: feature penalty none (give --penalty to choose)";
    }
  }
  if (penalty == vtkFeaturePreservingDecimate::LINES && !mask && featureArray == "IsFeature")
  {
    // The filter then decimates without lines (the plain cost).
    note = "decimate: the input has no 'IsFeature' point array: no feature lines (run urbanmesh "
           "features first for lines between feature points)";
  }
  else if (penalty != vtkFeaturePreservingDecimate::NONE && !mask)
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
  f->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, featureArray.c_str());
  if (!o.str("locked-array").empty())
  {
    if (!mesh->GetPointData()->GetArray(o.str("locked-array").c_str()))
    {
      throw RunError("decimate: the input has no point array '" + o.str("locked-array") + "'");
    }
    f->SetLockedArrayName(o.str("locked-array").c_str());
  }
  f->SetInputData(mesh);
  return penalty;
}

vtkSmartPointer<vtkPolyData> runDecimate(
  vtkPolyData* mesh, const Options& o, StageRecord& record, std::string& note)
{
  vtkNew<vtkFeaturePreservingDecimate> f;
  const int penalty = prepareDecimate(f, mesh, o, note);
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
