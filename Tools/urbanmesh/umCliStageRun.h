// What the four stage files (umCliStage*.cxx) share: running a filter as a stage, and the
// configure functions that turn a stage's options into filter settings (also used by
// checkOptions() to check every value before any work).
#pragma once

#include "umCliOptions.h"

#include "vtkSmartPointer.h"

#include <string>

class vtkAlgorithm;
class vtkFeaturePreservingDecimate;
class vtkHausdorffCompare;
class vtkPoissonSurface;
class vtkPolyData;
class vtkStructureTensorFeatures;

namespace umCli
{
/// --threads of any stage.
int threads(const Options& options);

/// Runs `filter` (inputs already set) as stage `name` with progress; throws RunError with the
/// filter's first error. Returns output `port` as a copy independent of the filter.
vtkSmartPointer<vtkPolyData> runStage(vtkAlgorithm* filter, const std::string& name, int port = 0);

/// Runs `filter` (inputs already set) as stage `name` with progress; throws RunError with the
/// filter's first error (runStage() is this plus a copy of the output).
void updateStage(vtkAlgorithm* filter, const std::string& name);

/// Configures a decimator (configureDecimate()), checks and sets its feature and locked arrays
/// from the options and sets `mesh` as its input; returns the feature penalty used (NONE when
/// --penalty was not given and the mesh has no feature array: `note` says so).
int prepareDecimate(vtkFeaturePreservingDecimate* filter, vtkPolyData* mesh, const Options& options,
  std::string& note);

/// Set `filter` from the options; throw UsageError on a bad value.
void configureReconstruct(vtkPoissonSurface* filter, const Options& options);
void configureFeatures(vtkStructureTensorFeatures* filter, const Options& options);
void configureDecimate(vtkFeaturePreservingDecimate* filter, const Options& options);
void configureCompare(vtkHausdorffCompare* filter, const Options& options);
} // namespace umCli
