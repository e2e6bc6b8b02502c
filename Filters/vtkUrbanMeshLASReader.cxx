#include "vtkUrbanMeshLASReader.h"

#include "umLas.h"
#include "vtkUrbanMeshConvert.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

vtkStandardNewMacro(vtkUrbanMeshLASReader);

namespace
{
// "2, 6" -> {2, 6}; false (with `bad` set) for anything but integers 0-255.
bool ParseClasses(const char* text, std::vector<int>& classes, std::string& bad)
{
  classes.clear();
  if (!text)
  {
    return true;
  }
  const char* p = text;
  while (*p)
  {
    if (*p == ',' || std::isspace(static_cast<unsigned char>(*p)))
    {
      ++p;
      continue;
    }
    char* end = nullptr;
    const long v = std::strtol(p, &end, 10);
    if (end == p || v < 0 || v > 255 ||
      (*end && *end != ',' && !std::isspace(static_cast<unsigned char>(*end))))
    {
      const char* stop = p;
      while (*stop && *stop != ',' && !std::isspace(static_cast<unsigned char>(*stop)))
      {
        ++stop;
      }
      bad.assign(p, stop);
      return false;
    }
    classes.push_back(static_cast<int>(v));
    p = end;
  }
  return true;
}

template <typename ArrayT, typename Vec>
vtkSmartPointer<ArrayT> MakeArray(const char* name, const Vec& values, int components)
{
  auto array = vtkSmartPointer<ArrayT>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / components));
  if (!values.empty())
  {
    std::memcpy(array->GetPointer(0), values.data(), values.size() * sizeof(typename Vec::value_type));
  }
  return array;
}
} // namespace

vtkUrbanMeshLASReader::vtkUrbanMeshLASReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkUrbanMeshLASReader::~vtkUrbanMeshLASReader()
{
  this->SetFileName(nullptr);
  this->SetClasses(nullptr);
}

bool vtkUrbanMeshLASReader::CanReadFile(const char* fileName)
{
  if (!fileName)
  {
    return false;
  }
  std::FILE* f = std::fopen(fileName, "rb");
  if (!f)
  {
    return false;
  }
  char sig[4] = {};
  const bool ok = std::fread(sig, 1, 4, f) == 4 && std::memcmp(sig, "LASF", 4) == 0;
  std::fclose(f);
  return ok;
}

int vtkUrbanMeshLASReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  this->Offset[0] = this->Offset[1] = this->Offset[2] = 0.0;
  this->CRS.clear();
  this->HeaderPointCount = 0;
  this->PointFormat = -1;
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return 0;
  }
  um::las::ReadOptions options;
  std::string bad;
  if (!ParseClasses(this->Classes, options.classes, bad))
  {
    vtkErrorMacro("Classes: '" << bad << "' is not a class number 0-255 (a list such as \"2,6\").");
    return 0;
  }
  if (this->UseBounds)
  {
    options.useBounds = true;
    for (int a = 0; a < 3; ++a)
    {
      options.boundsMin[a] = this->Bounds[2 * a];
      options.boundsMax[a] = this->Bounds[2 * a + 1];
    }
  }
  // The read is the whole cost; the copy into VTK arrays the last 10%.
  options.progress = vtkUrbanMeshConvert::Progress(this, 0.0, 0.9);

  um::las::LasFile file;
  try
  {
    file = um::las::readLas(this->FileName, options);
  }
  catch (const um::Aborted&)
  {
    return 1; // aborted: an empty output, as VTK filters do
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what()); // the core's message names the file and the problem
    return 0;
  }
  const um::las::PointCloud& pc = file.points;
  const vtkIdType n = static_cast<vtkIdType>(pc.size());
  this->CRS = file.header.crs;
  this->HeaderPointCount = static_cast<vtkIdType>(file.header.pointCount);
  this->PointFormat = file.header.pointFormat;

  vtkNew<vtkPoints> points;
  if (this->Recentre)
  {
    const std::array<double, 3> origin = um::las::suggestedOrigin(file.header);
    points->SetDataTypeToFloat();
    points->SetNumberOfPoints(n);
    float* dst = static_cast<vtkFloatArray*>(points->GetData())->GetPointer(0);
    for (vtkIdType i = 0; i < 3 * n; ++i)
    {
      dst[i] = static_cast<float>(pc.xyz[i] - origin[i % 3]);
    }
    for (int a = 0; a < 3; ++a)
    {
      this->Offset[a] = origin[a];
    }
  }
  else
  {
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(n);
    if (n > 0)
    {
      std::memcpy(static_cast<vtkDoubleArray*>(points->GetData())->GetPointer(0), pc.xyz.data(),
        pc.xyz.size() * sizeof(double));
    }
  }
  this->UpdateProgress(0.95);

  // One vertex cell per point, built from offsets and connectivity directly.
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    offsets->SetValue(i, i);
    connectivity->SetValue(i, i);
  }
  offsets->SetValue(n, n);
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);

  output->SetPoints(points);
  output->SetVerts(verts);
  vtkPointData* pd = output->GetPointData();
  pd->AddArray(MakeArray<vtkUnsignedCharArray>("Classification", pc.classification, 1));
  pd->AddArray(MakeArray<vtkUnsignedShortArray>("Intensity", pc.intensity, 1));
  pd->AddArray(MakeArray<vtkUnsignedCharArray>("ReturnNumber", pc.returnNumber, 1));
  pd->AddArray(MakeArray<vtkUnsignedCharArray>("NumberOfReturns", pc.numberOfReturns, 1));
  if (!pc.gpsTime.empty())
  {
    pd->AddArray(MakeArray<vtkDoubleArray>("GpsTime", pc.gpsTime, 1));
  }
  if (!pc.rgb.empty())
  {
    pd->AddArray(MakeArray<vtkUnsignedShortArray>("RGB", pc.rgb, 3));
  }
  pd->SetActiveScalars("Classification");

  vtkNew<vtkDoubleArray> offset;
  offset->SetName("Offset");
  offset->SetNumberOfComponents(3);
  offset->InsertNextTuple(this->Offset);
  vtkNew<vtkStringArray> crs;
  crs->SetName("CRS");
  crs->InsertNextValue(this->CRS);
  output->GetFieldData()->AddArray(offset);
  output->GetFieldData()->AddArray(crs);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkUrbanMeshLASReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Classes: " << (this->Classes ? this->Classes : "(all)") << "\n";
  os << indent << "UseBounds: " << this->UseBounds << "\n";
  os << indent << "Bounds: " << this->Bounds[0] << " " << this->Bounds[1] << " "
     << this->Bounds[2] << " " << this->Bounds[3] << " " << this->Bounds[4] << " "
     << this->Bounds[5] << "\n";
  os << indent << "Recentre: " << this->Recentre << "\n";
  os << indent << "Offset: " << this->Offset[0] << " " << this->Offset[1] << " "
     << this->Offset[2] << "\n";
  os << indent << "CRS: " << this->CRS << "\n";
  os << indent << "HeaderPointCount: " << this->HeaderPointCount << "\n";
  os << indent << "PointFormat: " << this->PointFormat << "\n";
}
