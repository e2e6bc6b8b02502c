#include "vtkPoissonSurface.h"

#include "vtkUrbanMeshConvert.h"

#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"

#include "umNormalEstimation.h"
#include "umScreenedPoisson.h"

#include <cmath>

vtkStandardNewMacro(vtkPoissonSurface);

vtkPoissonSurface::vtkPoissonSurface()
{
  this->SetNormalsArrayName("Normals");
}

vtkPoissonSurface::~vtkPoissonSurface()
{
  this->SetNormalsArrayName(nullptr);
}

int vtkPoissonSurface::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

int vtkPoissonSurface::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);

  std::vector<um::Vec3> points;
  std::string error;
  if (!vtkUrbanMeshConvert::ToPoints(input, points, error, this->NumberOfThreads))
  {
    vtkErrorMacro("Cannot reconstruct: " << error << ".");
    return 0;
  }

  um::NormalOptions normalOptions;
  normalOptions.neighbours = this->NormalNeighbours;
  switch (this->NormalOrientation)
  {
    case UP:
      normalOptions.orientation = um::NormalOrientation::Up;
      break;
    case VIEWPOINT:
      normalOptions.orientation = um::NormalOrientation::Viewpoint;
      break;
    case PROPAGATE:
      normalOptions.orientation = um::NormalOrientation::Propagate;
      break;
    default:
      normalOptions.orientation = um::NormalOrientation::Auto;
      break;
  }
  normalOptions.viewpoint = um::Vec3(this->Viewpoint[0], this->Viewpoint[1], this->Viewpoint[2]);
  normalOptions.viewpointKnown = this->UseViewpoint;
  if (this->UseViewpoint &&
    !(std::isfinite(this->Viewpoint[0]) && std::isfinite(this->Viewpoint[1]) &&
      std::isfinite(this->Viewpoint[2])))
  {
    vtkErrorMacro("The Viewpoint must be finite.");
    return 0;
  }
  normalOptions.threads = this->NumberOfThreads;
  normalOptions.progress = vtkUrbanMeshConvert::Progress(this, 0.0, 0.1);

  vtkDataArray* inNormals = nullptr;
  if (this->UseInputNormals)
  {
    inNormals = input->GetPointData()->GetNormals();
    if (!inNormals && this->NormalsArrayName)
    {
      inNormals = input->GetPointData()->GetArray(this->NormalsArrayName);
    }
    if (inNormals && inNormals->GetNumberOfComponents() != 3)
    {
      vtkErrorMacro("The normals array '" << (inNormals->GetName() ? inNormals->GetName() : "")
                                          << "' has " << inNormals->GetNumberOfComponents()
                                          << " components, 3 are needed.");
      return 0;
    }
  }

  std::vector<um::Vec3> normals;
  um::PoissonResult result;
  um::NormalReport normalReport;
  try
  {
    if (inNormals)
    {
      normals.resize(points.size());
      for (std::size_t i = 0; i < points.size(); ++i)
      {
        double n[3];
        inNormals->GetTuple(static_cast<vtkIdType>(i), n);
        normals[i] = um::Vec3(n[0], n[1], n[2]);
      }
      if (this->RepairNormals)
      {
        um::orientNormals(points, normals, normalOptions, &normalReport);
      }
    }
    else
    {
      normals = um::estimateNormals(points, normalOptions, &normalReport);
    }
    vtkDebugMacro("Normals: " << normalReport.replaced << " replaced, " << normalReport.inconsistent
                              << " inconsistent, " << normalReport.kept << " kept as given, "
                              << normalReport.flipped << " flipped, " << normalReport.seeds
                              << " rule seeds, of " << normalReport.points << ".");

    um::PoissonOptions options;
    options.depth = this->Depth;
    options.samplesPerNode = this->SamplesPerNode;
    options.pointWeight = this->PointWeight;
    options.scale = this->Scale;
    options.outputNormals = this->OutputNormals;
    options.threads = this->NumberOfThreads;
    options.progress = vtkUrbanMeshConvert::Progress(this, 0.1, 1.0);
    result = um::reconstructScreenedPoisson(points, normals, options);
    if (this->TrimDistance > 0)
    {
      um::trimBySampleDistance(result, this->TrimDistance);
    }
  }
  catch (const um::Aborted&)
  {
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Reconstruction failed: " << e.what());
    return 0;
  }

  vtkSmartPointer<vtkPolyData> mesh =
    vtkUrbanMeshConvert::NewPolyData(result.mesh, vtkUrbanMeshConvert::PointDataType(input));
  output->ShallowCopy(mesh);
  const vtkIdType n = output->GetNumberOfPoints();
  auto floatArray = [&](const char* name, const std::vector<float>& values)
  {
    if (values.size() != static_cast<std::size_t>(n))
    {
      return;
    }
    vtkNew<vtkFloatArray> a;
    a->SetName(name);
    a->SetNumberOfValues(n);
    std::copy(values.begin(), values.end(), a->GetPointer(0));
    output->GetPointData()->AddArray(a);
  };
  floatArray("SampleDistance", result.sampleDistance);
  floatArray("SampleDensity", result.sampleDensity);
  if (this->OutputNormals && result.normals.size() == static_cast<std::size_t>(n))
  {
    vtkNew<vtkFloatArray> nrm;
    nrm->SetName("Normals");
    nrm->SetNumberOfComponents(3);
    nrm->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        nrm->SetTypedComponent(i, c, static_cast<float>(result.normals[i][c]));
      }
    }
    output->GetPointData()->SetNormals(nrm);
  }
  return 1;
}

void vtkPoissonSurface::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  static const char* orientations[] = { "Up", "Viewpoint", "Propagate", "Auto" };
  os << indent << "Depth: " << this->Depth << "\n";
  os << indent << "SamplesPerNode: " << this->SamplesPerNode << "\n";
  os << indent << "PointWeight: " << this->PointWeight << "\n";
  os << indent << "Scale: " << this->Scale << "\n";
  os << indent << "OutputNormals: " << this->OutputNormals << "\n";
  os << indent << "UseInputNormals: " << this->UseInputNormals << "\n";
  os << indent
     << "NormalsArrayName: " << (this->NormalsArrayName ? this->NormalsArrayName : "(none)")
     << "\n";
  os << indent << "RepairNormals: " << this->RepairNormals << "\n";
  os << indent << "NormalOrientation: " << orientations[this->NormalOrientation] << "\n";
  os << indent << "Viewpoint: " << this->Viewpoint[0] << " " << this->Viewpoint[1] << " "
     << this->Viewpoint[2] << "\n";
  os << indent << "UseViewpoint: " << this->UseViewpoint << "\n";
  os << indent << "NormalNeighbours: " << this->NormalNeighbours << "\n";
  os << indent << "TrimDistance: " << this->TrimDistance << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
