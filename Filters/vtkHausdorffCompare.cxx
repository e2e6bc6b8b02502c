#include "vtkHausdorffCompare.h"

#include "vtkUrbanMeshConvert.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkTable.h"

#include "umFeatureMeasures.h"
#include "umHausdorff.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>
#include <string>

vtkStandardNewMacro(vtkHausdorffCompare);

struct vtkHausdorffCompare::ReferenceCache
{
  // What the analysis depends on: the reference object and its modification time, the feature
  // array and its time, the reference-side options.
  const void* Reference = nullptr;
  vtkMTimeType ReferenceTime = 0;
  const void* Marks = nullptr;
  vtkMTimeType MarksTime = 0;
  double Spacing = -1, Angle = -1, Radius = -1;
  um::ReferenceFeatures Features;
};

vtkHausdorffCompare::vtkHausdorffCompare()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
  this->SetFeatureArrayName("IsFeature");
}

vtkHausdorffCompare::~vtkHausdorffCompare()
{
  this->Cache.reset();
  this->SetFeatureArrayName(nullptr);
}

int vtkHausdorffCompare::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkHausdorffCompare::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 2 ? "vtkTable" : "vtkPolyData");
  return 1;
}

namespace
{
void AddColumn(vtkTable* table, vtkFieldData* field, const std::string& name, double value)
{
  vtkNew<vtkDoubleArray> column;
  column->SetName(name.c_str());
  column->InsertNextValue(value);
  table->AddColumn(column);
  field->AddArray(column);
}

double Diagonal(const um::TriangleMesh& mesh)
{
  um::Vec3 lo = mesh.points.front(), hi = lo;
  for (const um::Vec3& p : mesh.points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

// True when the bounding boxes lie closer to each other than the larger of their diagonals.
bool Near(const um::TriangleMesh& a, const um::TriangleMesh& b)
{
  um::Vec3 alo = a.points.front(), ahi = alo, blo = b.points.front(), bhi = blo;
  for (const um::Vec3& p : a.points)
  {
    alo = alo.cwiseMin(p);
    ahi = ahi.cwiseMax(p);
  }
  for (const um::Vec3& p : b.points)
  {
    blo = blo.cwiseMin(p);
    bhi = bhi.cwiseMax(p);
  }
  const double reach = std::max((ahi - alo).norm(), (bhi - blo).norm());
  const um::Vec3 gap = (alo - bhi).cwiseMax(blo - ahi).cwiseMax(um::Vec3::Zero());
  return gap.norm() <= reach;
}
}

int vtkHausdorffCompare::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* reference = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* compared = vtkPolyData::GetData(inputVector[1], 0);
  vtkPolyData* outReference = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* outCompared = vtkPolyData::GetData(outputVector, 1);
  vtkTable* table = vtkTable::GetData(outputVector, 2);
  this->CreaseRecall = this->FeatureRecall = this->FeatureErrorMean = this->NormalDeviationMean =
    -1;
  this->Hausdorff = this->ReferenceToComparedMean = this->ReferenceToComparedRMS =
    this->ReferenceToComparedMax = this->ComparedToReferenceMean = this->ComparedToReferenceRMS =
      this->ComparedToReferenceMax = this->ReferenceDiagonal = this->CompressionRatio = -1;
  if (!reference || !compared)
  {
    vtkErrorMacro("Both a reference (port 0) and a compared (port 1) surface are needed.");
    return 0;
  }

  um::TriangleMesh refMesh, cmpMesh;
  std::string error;
  if (!vtkUrbanMeshConvert::ToTriangleMesh(reference, refMesh, error, this->NumberOfThreads))
  {
    vtkErrorMacro("Reference surface (port 0): " << error << ".");
    return 0;
  }
  if (!vtkUrbanMeshConvert::ToTriangleMesh(compared, cmpMesh, error, this->NumberOfThreads))
  {
    vtkErrorMacro("Compared surface (port 1): " << error << ".");
    return 0;
  }
  if (!Near(refMesh, cmpMesh))
  {
    vtkWarningMacro("The reference and compared surfaces lie farther apart than their own size: "
                    "the distances are large.");
  }

  um::DistanceOptions options;
  options.faceSamples = static_cast<std::size_t>(this->NumberOfFaceSamples);
  options.faceSampleDensity = this->FaceSampleDensity;
  options.seed = static_cast<std::uint64_t>(this->Seed);
  options.threads = this->NumberOfThreads;

  std::vector<std::uint8_t> marked;
  vtkDataArray* markArray = this->FeatureArrayName && this->ComputeFeatureMeasures
    ? reference->GetPointData()->GetArray(this->FeatureArrayName)
    : nullptr;
  if (markArray)
  {
    if (markArray->GetNumberOfTuples() != reference->GetNumberOfPoints())
    {
      vtkErrorMacro("Feature array '" << this->FeatureArrayName << "' has "
                                      << markArray->GetNumberOfTuples() << " values for "
                                      << reference->GetNumberOfPoints() << " points.");
      return 0;
    }
    marked.resize(static_cast<std::size_t>(reference->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < reference->GetNumberOfPoints(); ++i)
    {
      marked[static_cast<std::size_t>(i)] = markArray->GetComponent(i, 0) != 0 ? 1 : 0;
    }
  }

  const bool doRef = this->Direction != COMPARED_TO_REFERENCE;
  const bool doCmp = this->Direction != REFERENCE_TO_COMPARED;
  const bool doFeatures = this->ComputeFeatureMeasures != 0;
  // Progress shares: each distance direction one part, the feature measures two.
  const double parts = (doRef ? 1 : 0) + (doCmp ? 1 : 0) + (doFeatures ? 2 : 0);
  double done = 0;
  auto stage = [&](double share)
  {
    const um::ProgressCallback cb =
      vtkUrbanMeshConvert::Progress(this, done / parts, (done + share) / parts);
    done += share;
    return cb;
  };
  um::OneSidedDistance r2c, c2r;
  um::FeatureMeasures fm;
  try
  {
    if (doRef)
    {
      options.progress = stage(1);
      r2c = um::oneSidedDistance(refMesh, cmpMesh, options);
    }
    if (doCmp)
    {
      options.progress = stage(1);
      c2r = um::oneSidedDistance(cmpMesh, refMesh, options);
    }
    if (doFeatures)
    {
      um::FeatureMeasureOptions fo;
      fo.spacing = this->Spacing;
      fo.referenceCreaseAngle = this->ReferenceCreaseAngle;
      fo.comparedCreaseAngle = this->ComparedCreaseAngle;
      fo.angleRadius = this->CreaseAngleRadius;
      fo.recallTolerance = this->RecallTolerance;
      fo.wideRecallTolerance = 2 * this->RecallTolerance;
      fo.retentionTolerances = { 0.1, 0.25, 0.5 };
      fo.threads = this->NumberOfThreads;
      const bool reuse = this->Cache && this->Cache->Reference == reference &&
        this->Cache->ReferenceTime == reference->GetMTime() && this->Cache->Marks == markArray &&
        this->Cache->MarksTime == (markArray ? markArray->GetMTime() : 0) &&
        this->Cache->Spacing == this->Spacing && this->Cache->Angle == this->ReferenceCreaseAngle &&
        this->Cache->Radius == this->CreaseAngleRadius;
      if (!reuse)
      {
        this->Cache.reset();
        auto cache = std::unique_ptr<ReferenceCache>(new ReferenceCache);
        fo.progress = stage(1.5);
        cache->Features = um::analyzeReference(refMesh, marked, fo);
        cache->Reference = reference;
        cache->ReferenceTime = reference->GetMTime();
        cache->Marks = markArray;
        cache->MarksTime = markArray ? markArray->GetMTime() : 0;
        cache->Spacing = this->Spacing;
        cache->Angle = this->ReferenceCreaseAngle;
        cache->Radius = this->CreaseAngleRadius;
        this->Cache = std::move(cache);
      }
      else
      {
        done += 1.5;
      }
      fo.progress = stage(0.5);
      fm = um::featureMeasures(this->Cache->Features, cmpMesh, fo);
    }
  }
  catch (const um::Aborted&)
  {
    return 1; // aborted: empty outputs, as VTK filters do
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Distance computation failed: " << e.what());
    return 0;
  }

  outReference->ShallowCopy(reference);
  outCompared->ShallowCopy(compared);
  auto attach = [](vtkPolyData* out, const um::OneSidedDistance& d)
  {
    vtkNew<vtkDoubleArray> distance;
    distance->SetName("Distance");
    const vtkIdType n = out->GetNumberOfPoints();
    distance->SetNumberOfValues(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      distance->SetValue(i, d.distances[static_cast<std::size_t>(i)]);
    }
    out->GetPointData()->AddArray(distance);
    out->GetPointData()->SetActiveScalars("Distance");
  };

  const double diagonal = Diagonal(refMesh);
  const double relative = diagonal > 0 ? 1.0 / diagonal : 0.0;
  vtkNew<vtkFieldData> field;
  auto addStats = [&](const std::string& prefix, const um::DistanceStats& s)
  {
    AddColumn(table, field, prefix + "_Samples", static_cast<double>(s.samples));
    AddColumn(table, field, prefix + "_Min", s.min);
    AddColumn(table, field, prefix + "_Max", s.max);
    AddColumn(table, field, prefix + "_Mean", s.mean);
    AddColumn(table, field, prefix + "_RMS", s.rms);
    AddColumn(table, field, prefix + "_MaxRelative", s.max * relative);
    AddColumn(table, field, prefix + "_MeanRelative", s.mean * relative);
    AddColumn(table, field, prefix + "_RMSRelative", s.rms * relative);
  };
  this->Hausdorff = 0;
  if (doRef)
  {
    attach(outReference, r2c);
    addStats("ReferenceToCompared", r2c.stats);
    this->ReferenceToComparedMean = r2c.stats.mean;
    this->ReferenceToComparedRMS = r2c.stats.rms;
    this->ReferenceToComparedMax = r2c.stats.max;
    this->Hausdorff = std::max(this->Hausdorff, r2c.stats.max);
  }
  if (doCmp)
  {
    attach(outCompared, c2r);
    addStats("ComparedToReference", c2r.stats);
    this->ComparedToReferenceMean = c2r.stats.mean;
    this->ComparedToReferenceRMS = c2r.stats.rms;
    this->ComparedToReferenceMax = c2r.stats.max;
    this->Hausdorff = std::max(this->Hausdorff, c2r.stats.max);
  }
  this->ReferenceDiagonal = diagonal;
  this->CompressionRatio =
    static_cast<double>(cmpMesh.triangles.size()) / static_cast<double>(refMesh.triangles.size());
  AddColumn(table, field, "Hausdorff", this->Hausdorff);
  AddColumn(table, field, "ReferenceDiagonal", diagonal);
  AddColumn(table, field, "ReferenceFaces", static_cast<double>(refMesh.triangles.size()));
  AddColumn(table, field, "ComparedFaces", static_cast<double>(cmpMesh.triangles.size()));
  AddColumn(table, field, "CompressionRatio", this->CompressionRatio);
  if (doFeatures)
  {
    AddColumn(table, field, "FeatureSpacing", fm.spacing);
    auto addRecall = [&](const std::string& name, const um::Recall& r, const char* count)
    {
      AddColumn(table, field, name + "Recall", r.recall);
      AddColumn(table, field, name + "RecallWide", r.wideRecall);
      AddColumn(table, field, count, static_cast<double>(r.samples));
    };
    addRecall("Crease", fm.crease, "CreaseSamples");
    addRecall("Boundary", fm.boundary, "BoundarySamples");
    addRecall("Feature", fm.marked, "FeatureVertices");
    auto addError =
      [&](const std::string& name, const um::ValueSummary& v, const std::vector<double>& retention)
    {
      AddColumn(table, field, name + "ErrorMean", v.mean);
      AddColumn(table, field, name + "ErrorP95", v.p95);
      AddColumn(table, field, name + "ErrorMax", v.max);
      static const char* suffix[] = { "010", "025", "050" };
      for (std::size_t k = 0; k < 3; ++k)
      {
        AddColumn(table, field, name + "Retention" + suffix[k],
          k < retention.size() ? retention[k] : std::nan(""));
      }
    };
    addError("Feature", fm.markedError, fm.markedRetention);
    addError("CreaseVertex", fm.creaseVertexError, fm.creaseVertexRetention);
    AddColumn(table, field, "CreaseVertices", static_cast<double>(fm.referenceCreaseVertices));
    AddColumn(table, field, "NormalDeviationMean", fm.normalDeviationMean);
    AddColumn(table, field, "NormalDeviationP95", fm.normalDeviationP95);
    AddColumn(table, field, "ReferenceCreaseEdges", static_cast<double>(fm.referenceCreaseEdges));
    AddColumn(
      table, field, "ReferenceBoundaryEdges", static_cast<double>(fm.referenceBoundaryEdges));
    AddColumn(table, field, "ComparedCreaseEdges", static_cast<double>(fm.comparedCreaseEdges));
    AddColumn(table, field, "ComparedBoundaryEdges", static_cast<double>(fm.comparedBoundaryEdges));
    this->CreaseRecall = fm.crease.recall;
    this->FeatureRecall = fm.marked.recall;
    this->FeatureErrorMean = fm.markedError.mean;
    this->NormalDeviationMean = fm.normalDeviationMean;
  }
  for (int i = 0; i < field->GetNumberOfArrays(); ++i)
  {
    outReference->GetFieldData()->AddArray(field->GetAbstractArray(i));
  }
  return 1;
}

void vtkHausdorffCompare::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  static const char* names[] = { "ReferenceToCompared", "ComparedToReference", "Symmetric" };
  os << indent << "Direction: " << names[this->Direction] << "\n";
  os << indent << "NumberOfFaceSamples: " << this->NumberOfFaceSamples << "\n";
  os << indent << "FaceSampleDensity: " << this->FaceSampleDensity << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ComputeFeatureMeasures: " << this->ComputeFeatureMeasures << "\n";
  os << indent << "Spacing: " << this->Spacing << "\n";
  os << indent << "ReferenceCreaseAngle: " << this->ReferenceCreaseAngle << "\n";
  os << indent << "ComparedCreaseAngle: " << this->ComparedCreaseAngle << "\n";
  os << indent << "CreaseAngleRadius: " << this->CreaseAngleRadius << "\n";
  os << indent << "RecallTolerance: " << this->RecallTolerance << "\n";
  os << indent
     << "FeatureArrayName: " << (this->FeatureArrayName ? this->FeatureArrayName : "(none)")
     << "\n";
  os << indent << "CreaseRecall: " << this->CreaseRecall << "\n";
  os << indent << "NormalDeviationMean: " << this->NormalDeviationMean << "\n";
  os << indent << "Hausdorff: " << this->Hausdorff << "\n";
  os << indent << "CompressionRatio: " << this->CompressionRatio << "\n";
}
