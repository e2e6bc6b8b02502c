#include "vtkHausdorffCompare.h"

#include "vtkUrbanMeshConvert.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkTable.h"

#include "umHausdorff.h"

#include <algorithm>
#include <string>

vtkStandardNewMacro(vtkHausdorffCompare);

vtkHausdorffCompare::vtkHausdorffCompare()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(3);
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

  const bool doRef = this->Direction != COMPARED_TO_REFERENCE;
  const bool doCmp = this->Direction != REFERENCE_TO_COMPARED;
  um::OneSidedDistance r2c, c2r;
  try
  {
    if (doRef)
    {
      options.progress = vtkUrbanMeshConvert::Progress(this, 0.0, doCmp ? 0.5 : 1.0);
      r2c = um::oneSidedDistance(refMesh, cmpMesh, options);
    }
    if (doCmp)
    {
      options.progress = vtkUrbanMeshConvert::Progress(this, doRef ? 0.5 : 0.0, 1.0);
      c2r = um::oneSidedDistance(cmpMesh, refMesh, options);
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
  auto attach = [](vtkPolyData* out, const um::OneSidedDistance& d) {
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
  auto addStats = [&](const std::string& prefix, const um::DistanceStats& s) {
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
  os << indent << "Hausdorff: " << this->Hausdorff << "\n";
  os << indent << "CompressionRatio: " << this->CompressionRatio << "\n";
}
