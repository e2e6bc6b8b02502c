// The compare stage: vtkHausdorffCompare's options, configuration, run and report.
#include "umCliStages.h"

#include "umCliIO.h"
#include "umCliStageRun.h"

#include "vtkAbstractArray.h"
#include "vtkHausdorffCompare.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkTable.h"
#include "vtkVariant.h"

#include <cstdio>
#include <sstream>

namespace umCli
{
namespace
{
const std::vector<std::string> directions = { "ref", "cmp", "symmetric" };

// The columns of vtkHausdorffCompare's statistics table (output 2), each with its field and,
// for the first column of an optional group, the flag that says the group is there.
struct Column
{
  const char* name;
  double CompareStats::*value;
  bool CompareStats::*present;
};
const Column kColumns[] = {
  { "ReferenceToCompared_Samples", &CompareStats::refToCmpSamples, &CompareStats::refToCmp },
  { "ReferenceToCompared_Mean", &CompareStats::refToCmpMean, nullptr },
  { "ReferenceToCompared_RMS", &CompareStats::refToCmpRms, nullptr },
  { "ReferenceToCompared_Max", &CompareStats::refToCmpMax, nullptr },
  { "ComparedToReference_Samples", &CompareStats::cmpToRefSamples, &CompareStats::cmpToRef },
  { "ComparedToReference_Mean", &CompareStats::cmpToRefMean, nullptr },
  { "ComparedToReference_RMS", &CompareStats::cmpToRefRms, nullptr },
  { "ComparedToReference_Max", &CompareStats::cmpToRefMax, nullptr },
  { "Hausdorff", &CompareStats::hausdorff, nullptr },
  { "ReferenceDiagonal", &CompareStats::diagonal, nullptr },
  { "ReferenceFaces", &CompareStats::referenceFaces, nullptr },
  { "ComparedFaces", &CompareStats::comparedFaces, nullptr },
  { "CompressionRatio", &CompareStats::compression, nullptr },
  { "FeatureSpacing", &CompareStats::featureSpacing, &CompareStats::features },
  { "CreaseRecall", &CompareStats::creaseRecall, nullptr },
  { "CreaseRecallWide", &CompareStats::creaseRecallWide, nullptr },
  { "CreaseSamples", &CompareStats::creaseSamples, nullptr },
  { "BoundaryRecall", &CompareStats::boundaryRecall, nullptr },
  { "BoundarySamples", &CompareStats::boundarySamples, nullptr },
  { "FeatureRecall", &CompareStats::featureRecall, nullptr },
  { "FeatureVertices", &CompareStats::featureVertices, nullptr },
  { "FeatureErrorMean", &CompareStats::featureErrorMean, nullptr },
  { "FeatureErrorP95", &CompareStats::featureErrorP95, nullptr },
  { "FeatureErrorMax", &CompareStats::featureErrorMax, nullptr },
  { "CreaseVertexErrorMean", &CompareStats::creaseVertexErrorMean, nullptr },
  { "CreaseVertexErrorP95", &CompareStats::creaseVertexErrorP95, nullptr },
  { "CreaseVertexErrorMax", &CompareStats::creaseVertexErrorMax, nullptr },
  { "CreaseVertices", &CompareStats::creaseVertices, nullptr },
  { "NormalDeviationMean", &CompareStats::normalDeviationMean, nullptr },
  { "NormalDeviationP95", &CompareStats::normalDeviationP95, nullptr },
};
} // namespace

void addCompareOptions(Options& o)
{
  o.add("direction", "symmetric|ref|cmp", "symmetric",
     "sample the reference (ref), the compared mesh (cmp) or both")
    .add("face-samples", "N", "0", "extra area-uniform samples per sampled mesh (0: vertices only)")
    .add("face-density", "X", "0", "when --face-samples is 0: samples per square input unit")
    .add("seed", "N", "1", "seed of the face samples")
    .flag("no-features",
      "skip the feature measures (crease recall, feature-vertex error, normal deviation)");
}

void configureCompare(vtkHausdorffCompare* f, const Options& o)
{
  const int direction = o.choice("direction", directions);
  f->SetDirection(direction == 0 ? vtkHausdorffCompare::REFERENCE_TO_COMPARED
      : direction == 1           ? vtkHausdorffCompare::COMPARED_TO_REFERENCE
                                 : vtkHausdorffCompare::SYMMETRIC);
  f->SetNumberOfFaceSamples(o.integer64("face-samples", 0, VTK_ID_MAX));
  f->SetFaceSampleDensity(o.number("face-density", 0.0, 1e300));
  f->SetSeed(o.integer("seed", 0, VTK_INT_MAX));
  f->SetComputeFeatureMeasures(!o.isSet("no-features"));
  f->SetNumberOfThreads(threads(o));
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
  CompareStats s;
  for (const Column& c : kColumns)
  {
    vtkAbstractArray* a = table ? table->GetColumnByName(c.name) : nullptr;
    const bool found = a && a->GetNumberOfTuples() > 0;
    if (found)
    {
      s.*c.value = a->GetVariantValue(0).ToDouble();
    }
    if (c.present)
    {
      s.*c.present = found;
    }
  }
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
  std::snprintf(
    line, sizeof(line), "%-22s %10s %12s %12s %12s\n", "distance", "samples", "mean", "RMS", "max");
  os << line;
  auto row = [&](const char* name, double n, double mean, double rms, double max)
  {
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
  if (s.features)
  {
    // NaN (nothing to measure, e.g. no IsFeature array) prints as "nan": said, not hidden.
    auto count = [](double n) { return thousands(static_cast<long long>(n)); };
    os << "features (s = " << fmt(s.featureSpacing) << ", the reference's mean edge length unless"
       << " given):\n";
    os << "  crease recall      " << fmt(s.creaseRecall, 3) << " of " << count(s.creaseSamples)
       << " crest samples within 0.25 s (" << fmt(s.creaseRecallWide, 3) << " within 0.5 s)\n";
    auto recall = [&](const char* name, double value, double n, const char* what, const char* none)
    {
      os << name;
      if (n > 0)
      {
        os << fmt(value, 3) << " of " << count(n) << " " << what << "\n";
      }
      else
      {
        os << none << "\n";
      }
    };
    recall("  boundary recall    ", s.boundaryRecall, s.boundarySamples, "samples",
      "(the reference has no boundary)");
    recall("  IsFeature recall   ", s.featureRecall, s.featureVertices, "vertices",
      "(no IsFeature vertices in the reference)");
    if (s.featureVertices > 0)
    {
      os << "  IsFeature error    mean " << fmt(s.featureErrorMean) << "  p95 "
         << fmt(s.featureErrorP95) << "  max " << fmt(s.featureErrorMax) << "\n";
    }
    os << "  crest-vertex error mean " << fmt(s.creaseVertexErrorMean) << "  p95 "
       << fmt(s.creaseVertexErrorP95) << "  max " << fmt(s.creaseVertexErrorMax) << " ("
       << count(s.creaseVertices) << " vertices)\n";
    os << "  normal deviation   mean " << fmt(s.normalDeviationMean, 3) << " deg  p95 "
       << fmt(s.normalDeviationP95, 3) << " deg\n";
  }
  return os.str();
}
} // namespace umCli
