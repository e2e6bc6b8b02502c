// The four stages of the urbanmesh tool (reconstruct, features, decimate, compare): the options
// each one declares, how they configure its VTK filter, and running the filter with progress,
// error capture and measurements. Shared by the single-stage subcommands and `pipeline`.
#pragma once

#include "umCliOptions.h"
#include "umCliProgress.h"

#include "vtkSmartPointer.h"

#include <string>

class vtkPolyData;

namespace umCli
{
void addReconstructOptions(Options& options);
void addFeaturesOptions(Options& options);
/// budget false: without --keep/--reduction/--faces/--target (`urbanmesh lod` has --levels).
void addDecimateOptions(Options& options, bool budget = true);
void addCompareOptions(Options& options);

/// Checks the values of the given stages' options (throws UsageError) before any work.
void checkOptions(
  const Options& options, bool reconstruct, bool features, bool decimate, bool compare);

/// Screened Poisson reconstruction of a point cloud.
vtkSmartPointer<vtkPolyData> runReconstruct(
  vtkPolyData* cloud, const Options& options, StageRecord& record);

/// Structure-tensor features (adds IsFeature and the other feature arrays).
vtkSmartPointer<vtkPolyData> runFeatures(
  vtkPolyData* data, const Options& options, StageRecord& record);

/// Feature-preserving decimation. When --penalty was not given and the input has no feature
/// array, the penalty is NONE and `note` says so.
vtkSmartPointer<vtkPolyData> runDecimate(
  vtkPolyData* mesh, const Options& options, StageRecord& record, std::string& note);

/// Distances between a reference and a compared surface.
struct CompareStats
{
  bool refToCmp = false, cmpToRef = false;
  double refToCmpSamples = 0, refToCmpMean = 0, refToCmpRms = 0, refToCmpMax = 0;
  double cmpToRefSamples = 0, cmpToRefMean = 0, cmpToRefRms = 0, cmpToRefMax = 0;
  double hausdorff = 0, diagonal = 0, referenceFaces = 0, comparedFaces = 0, compression = 0;
  // Feature measures (absent with --no-features).
  bool features = false;
  double featureSpacing = 0, creaseRecall = 0, creaseRecallWide = 0, creaseSamples = 0;
  double boundaryRecall = 0, boundarySamples = 0, featureRecall = 0, featureVertices = 0;
  double featureErrorMean = 0, featureErrorP95 = 0, featureErrorMax = 0;
  double creaseVertexErrorMean = 0, creaseVertexErrorP95 = 0, creaseVertexErrorMax = 0;
  double creaseVertices = 0, normalDeviationMean = 0, normalDeviationP95 = 0;
};

/// Runs the comparison; `withDistances` gets the sampled surface with its `Distance` array
/// (the reference, or the compared one for --direction cmp).
CompareStats runCompare(vtkPolyData* reference, vtkPolyData* compared, const Options& options,
  StageRecord& record, vtkSmartPointer<vtkPolyData>* withDistances = nullptr);

/// The statistics as a readable block of text.
std::string formatCompare(const CompareStats& stats);

/// "kept 10% of the faces (141,440 -> 14,144)": the summary of a decimation.
std::string keptLine(long long before, long long after);

/// "%.4g"
std::string fmt(double value, int digits = 4);
} // namespace umCli
