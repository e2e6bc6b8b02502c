#include "vtkStructureTensorFeatures.h"

#include "vtkUrbanMeshConvert.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkIntArray.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkCellData.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include "umFeatureLines.h"
#include "umStructureTensorFeatures.h"

#include <algorithm>
#include <numeric>

vtkStandardNewMacro(vtkStructureTensorFeatures);

vtkStructureTensorFeatures::vtkStructureTensorFeatures()
{
  const um::FeatureOptions defaults;
  this->Scales = defaults.scales;
  this->RelativeGradientThreshold = defaults.relativeGradientThreshold;
  this->RelativeResponseThreshold = defaults.relativeResponseThreshold;
  const um::FeatureLineOptions lineDefaults;
  this->CreaseAngle = lineDefaults.creaseAngle;
  this->CreaseScale = lineDefaults.creaseScale;
  this->MinimumLineLength = lineDefaults.minLineLength;
  this->CornerAngle = lineDefaults.cornerAngle;
  this->SetNumberOfOutputPorts(2);
}

void vtkStructureTensorFeatures::SetNumberOfScales(int n)
{
  n = std::max(0, std::min(n, 16));
  if (n != this->GetNumberOfScales())
  {
    this->Scales.resize(static_cast<std::size_t>(n), 1.0);
    this->Modified();
  }
}

void vtkStructureTensorFeatures::SetScale(int i, double scale)
{
  if (i < 0 || i >= this->GetNumberOfScales())
  {
    vtkErrorMacro("Scale index " << i << " out of range; call SetNumberOfScales first.");
    return;
  }
  if (this->Scales[i] != scale)
  {
    this->Scales[i] = scale;
    this->Modified();
  }
}

double vtkStructureTensorFeatures::GetScale(int i) const
{
  return i >= 0 && i < this->GetNumberOfScales() ? this->Scales[i] : 0.0;
}

int vtkStructureTensorFeatures::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

int vtkStructureTensorFeatures::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* linesOutput = vtkPolyData::GetData(outputVector, 1);
  this->UsedMeanSpacing = 0;
  this->NumberOfFeatures = 0;
  this->NumberOfFeatureLines = 0;
  this->NumberOfFeatureLineEdges = 0;
  this->NumberOfCorners = 0;

  std::vector<um::Vec3> points;
  std::string error;
  if (!vtkUrbanMeshConvert::ToPoints(input, points, error, this->NumberOfThreads))
  {
    vtkErrorMacro("Cannot detect features: " << error << ".");
    return 0;
  }
  if (this->Scales.empty() ||
    std::any_of(this->Scales.begin(), this->Scales.end(), [](double s) { return !(s > 0); }))
  {
    vtkErrorMacro("Scales must be one or more positive numbers.");
    return 0;
  }

  um::FeatureOptions options;
  options.scales = this->Scales;
  options.meanSpacing = this->MeanSpacing;
  options.spacingNeighbours = this->SpacingNeighbours;
  options.k = this->K;
  options.mode =
    this->ThresholdMode == ABSOLUTE ? um::ThresholdMode::Absolute : um::ThresholdMode::Relative;
  options.gradientThreshold = this->GradientThreshold;
  options.responseThreshold = this->ResponseThreshold;
  options.relativeGradientThreshold = this->RelativeGradientThreshold;
  options.relativeResponseThreshold = this->RelativeResponseThreshold;
  options.threads = this->NumberOfThreads;
  vtkPolyData* inputMesh = vtkPolyData::SafeDownCast(input);
  const bool lines = this->ExtractFeatureLines && inputMesh &&
    inputMesh->GetNumberOfPolys() + inputMesh->GetNumberOfStrips() > 0;
  options.progress = vtkUrbanMeshConvert::Progress(this, 0.0, lines ? 0.8 : 1.0);

  um::FeatureResult result;
  try
  {
    result = um::computeStructureTensorFeatures(points, options);
  }
  catch (const um::Aborted&)
  {
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Feature detection failed: " << e.what());
    return 0;
  }

  if (vtkPolyData* poly = vtkPolyData::SafeDownCast(input))
  {
    output->ShallowCopy(poly);
  }
  else
  {
    output->SetPoints(input->GetPoints());
    output->GetPointData()->ShallowCopy(input->GetPointData());
    vtkNew<vtkCellArray> verts;
    verts->AllocateExact(input->GetNumberOfPoints(), input->GetNumberOfPoints());
    for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
    {
      verts->InsertNextCell(1, &i);
    }
    output->SetVerts(verts);
  }

  const vtkIdType n = input->GetNumberOfPoints();
  auto floatArray = [&](const char* name, const std::vector<float>& values)
  {
    vtkNew<vtkFloatArray> a;
    a->SetName(name);
    a->SetNumberOfValues(n);
    std::copy(values.begin(), values.end(), a->GetPointer(0));
    output->GetPointData()->AddArray(a);
  };
  auto byteArray = [&](const char* name, const std::vector<std::uint8_t>& values)
  {
    vtkNew<vtkUnsignedCharArray> a;
    a->SetName(name);
    a->SetNumberOfValues(n);
    std::copy(values.begin(), values.end(), a->GetPointer(0));
    output->GetPointData()->AddArray(a);
  };
  floatArray("Confidence", result.confidence);
  floatArray("ConfidenceGradient", result.gradient);
  floatArray("FeatureResponse", result.response);
  vtkNew<vtkFloatArray> eigen;
  eigen->SetName("TensorEigenvalues");
  eigen->SetNumberOfComponents(3);
  eigen->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      eigen->SetTypedComponent(i, c, result.eigenvalues[i][c]);
    }
  }
  output->GetPointData()->AddArray(eigen);
  byteArray("FeatureClass", result.featureClass);
  byteArray("IsFeature", result.isFeature);
  // Active scalars: the mask, so that ParaView's array selection of the decimator picks it.
  output->GetPointData()->SetActiveScalars("IsFeature");

  auto fieldValue = [&](const char* name, double v)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(v);
    output->GetFieldData()->AddArray(a);
  };
  fieldValue("MeanSpacing", result.meanSpacing);
  fieldValue("GradientThreshold", result.usedGradientThreshold);
  fieldValue("ResponseThreshold", result.usedResponseThreshold);

  linesOutput->Initialize();
  linesOutput->SetPoints(input->GetPoints());
  if (lines && !this->RequestFeatureLines(inputMesh, result.featureClass, linesOutput))
  {
    return 0;
  }

  this->UsedMeanSpacing = result.meanSpacing;
  this->NumberOfFeatures = static_cast<vtkIdType>(std::count_if(
    result.isFeature.begin(), result.isFeature.end(), [](std::uint8_t v) { return v != 0; }));
  return 1;
}

bool vtkStructureTensorFeatures::RequestFeatureLines(
  vtkPolyData* input, const std::vector<std::uint8_t>& featureClass, vtkPolyData* linesOutput)
{
  um::TriangleMesh mesh;
  std::string error;
  if (!vtkUrbanMeshConvert::ToTriangleMesh(input, mesh, error, this->NumberOfThreads))
  {
    vtkErrorMacro("Cannot extract feature lines: " << error << ".");
    return false;
  }
  if (mesh.points.size() != featureClass.size())
  {
    vtkErrorMacro("Cannot extract feature lines: the triangulated mesh has "
      << mesh.points.size() << " points, the input " << featureClass.size() << ".");
    return false;
  }
  um::FeatureLineOptions options;
  options.creaseAngle = this->CreaseAngle;
  options.creaseScale = this->CreaseScale;
  options.minLineLength = this->MinimumLineLength;
  options.cornerAngle = this->CornerAngle;
  options.threads = this->NumberOfThreads;
  options.progress = vtkUrbanMeshConvert::Progress(this, 0.8, 1.0);
  um::FeatureLineResult r;
  try
  {
    r = um::extractFeatureLines(mesh.points, mesh.triangles, featureClass, options);
  }
  catch (const um::Aborted&)
  {
    return true;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Feature line extraction failed: " << e.what());
    return false;
  }

  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(static_cast<vtkIdType>(r.lines.size()),
    static_cast<vtkIdType>(r.edges.size() + r.lines.size()));
  vtkNew<vtkIntArray> lineId;
  lineId->SetName("FeatureLineId");
  lineId->SetNumberOfValues(static_cast<vtkIdType>(r.lines.size()));
  std::vector<vtkIdType> ids;
  for (std::size_t l = 0; l < r.lines.size(); ++l)
  {
    ids.assign(r.lines[l].begin(), r.lines[l].end());
    cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    lineId->SetValue(static_cast<vtkIdType>(l), static_cast<int>(l));
  }
  linesOutput->SetLines(cells);
  linesOutput->GetCellData()->AddArray(lineId);
  const vtkIdType n = static_cast<vtkIdType>(r.isCorner.size());
  vtkNew<vtkUnsignedCharArray> corner;
  corner->SetName("IsCorner");
  corner->SetNumberOfValues(n);
  std::copy(r.isCorner.begin(), r.isCorner.end(), corner->GetPointer(0));
  linesOutput->GetPointData()->AddArray(corner);
  linesOutput->GetPointData()->SetActiveScalars("IsCorner");
  vtkNew<vtkFloatArray> angle;
  angle->SetName("CreaseAngle");
  angle->SetNumberOfValues(n);
  std::copy(r.creaseAngle.begin(), r.creaseAngle.end(), angle->GetPointer(0));
  linesOutput->GetPointData()->AddArray(angle);
  vtkNew<vtkDoubleArray> spacing;
  spacing->SetName("FeatureLineSpacing");
  spacing->InsertNextValue(r.spacing);
  linesOutput->GetFieldData()->AddArray(spacing);

  this->NumberOfFeatureLines = static_cast<vtkIdType>(r.lines.size());
  this->NumberOfFeatureLineEdges = static_cast<vtkIdType>(r.edges.size());
  this->NumberOfCorners =
    static_cast<vtkIdType>(std::count(r.isCorner.begin(), r.isCorner.end(), std::uint8_t(1)));
  return true;
}

void vtkStructureTensorFeatures::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scales:";
  for (double s : this->Scales)
  {
    os << " " << s;
  }
  os << "\n";
  os << indent << "MeanSpacing: " << this->MeanSpacing << "\n";
  os << indent << "SpacingNeighbours: " << this->SpacingNeighbours << "\n";
  os << indent << "K: " << this->K << "\n";
  os << indent << "ThresholdMode: " << (this->ThresholdMode == ABSOLUTE ? "Absolute" : "Relative")
     << "\n";
  os << indent << "GradientThreshold: " << this->GradientThreshold << "\n";
  os << indent << "ResponseThreshold: " << this->ResponseThreshold << "\n";
  os << indent << "RelativeGradientThreshold: " << this->RelativeGradientThreshold << "\n";
  os << indent << "RelativeResponseThreshold: " << this->RelativeResponseThreshold << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "UsedMeanSpacing: " << this->UsedMeanSpacing << "\n";
  os << indent << "NumberOfFeatures: " << this->NumberOfFeatures << "\n";
  os << indent << "ExtractFeatureLines: " << (this->ExtractFeatureLines ? "On" : "Off") << "\n";
  os << indent << "CreaseAngle: " << this->CreaseAngle << "\n";
  os << indent << "CreaseScale: " << this->CreaseScale << "\n";
  os << indent << "MinimumLineLength: " << this->MinimumLineLength << "\n";
  os << indent << "CornerAngle: " << this->CornerAngle << "\n";
  os << indent << "NumberOfFeatureLines: " << this->NumberOfFeatureLines << "\n";
  os << indent << "NumberOfFeatureLineEdges: " << this->NumberOfFeatureLineEdges << "\n";
  os << indent << "NumberOfCorners: " << this->NumberOfCorners << "\n";
}
