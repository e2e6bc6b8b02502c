// What the stages share: formatting, running a filter as a stage, checking options.
#include "umCliStages.h"

#include "umCliDiagnostics.h"
#include "umCliStageRun.h"

#include "vtkExecutive.h"
#include "vtkFeaturePreservingDecimate.h"
#include "vtkHausdorffCompare.h"
#include "vtkNew.h"
#include "vtkPoissonSurface.h"
#include "vtkPolyData.h"
#include "vtkStructureTensorFeatures.h"

#include <cstdio>

namespace umCli
{
std::string fmt(double value, int digits)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
  return buffer;
}

int threads(const Options& options)
{
  return options.integer("threads", 0, 1024);
}

void updateStage(vtkAlgorithm* filter, const std::string& name)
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
}

vtkSmartPointer<vtkPolyData> runStage(vtkAlgorithm* filter, const std::string& name, int port)
{
  updateStage(filter, name);
  vtkPolyData* out = vtkPolyData::SafeDownCast(filter->GetOutputDataObject(port));
  if (!out)
  {
    throw RunError(name + ": no output");
  }
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(out);
  return copy;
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
} // namespace umCli
