// The features stage: vtkStructureTensorFeatures' options, configuration and run.
#include "umCliStages.h"

#include "umCliIO.h"
#include "umCliStageRun.h"

#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkStructureTensorFeatures.h"

#include <algorithm>

namespace umCli
{
namespace
{
const std::vector<std::string> modes = { "relative", "absolute" };
} // namespace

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
    .add(
      "spacing", "X", fmt(d->GetMeanSpacing()), "mean point spacing in input units; 0 measures it")
    .add("k", "X", fmt(d->GetK()), "K of the response e0 e1 e2 - K (e0+e1+e2)^3")
    .add("gradient-threshold", "X", fmt(d->GetGradientThreshold()),
      "absolute mode: threshold on the confidence gradient (per input unit)")
    .add("response-threshold", "X", fmt(d->GetResponseThreshold()),
      "absolute mode: threshold on the response (depends on units and density)")
    .add("relative-gradient-threshold", "X", fmt(d->GetRelativeGradientThreshold()),
      "relative mode: confidence drop across one gradient radius (unit-free)")
    .add("relative-response-threshold", "X", fmt(d->GetRelativeResponseThreshold()),
      "relative mode: response threshold (unit-free)");
}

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
} // namespace umCli
