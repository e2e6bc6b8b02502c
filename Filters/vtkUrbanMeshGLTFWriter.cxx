#include "vtkUrbanMeshGLTFWriter.h"

#include "vtkUrbanMeshConvert.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include "umGlb.h"

vtkStandardNewMacro(vtkUrbanMeshGLTFWriter);

vtkUrbanMeshGLTFWriter::vtkUrbanMeshGLTFWriter() = default;

vtkUrbanMeshGLTFWriter::~vtkUrbanMeshGLTFWriter()
{
  this->SetFileName(nullptr);
  this->SetColorArrayName(nullptr);
}

int vtkUrbanMeshGLTFWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

void vtkUrbanMeshGLTFWriter::WriteData()
{
  vtkPolyData* input = vtkPolyData::SafeDownCast(this->GetInput());
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("no FileName to write to");
    return;
  }
  if (!input)
  {
    vtkErrorMacro("the input is not a vtkPolyData");
    return;
  }
  this->UpdateProgress(0.0);
  um::GlbMesh mesh;
  std::string error;
  if (!vtkUrbanMeshConvert::ToTriangleMesh(input, mesh.mesh, error))
  {
    vtkErrorMacro("cannot write " << this->FileName << ": " << error);
    return;
  }
  // The LAS reader's recentring: back to the real coordinates.
  vtkDataArray* offset = input->GetFieldData()
    ? vtkDataArray::SafeDownCast(input->GetFieldData()->GetAbstractArray("Offset"))
    : nullptr;
  if (offset && offset->GetNumberOfComponents() == 3 && offset->GetNumberOfTuples() == 1)
  {
    const um::Vec3 o(
      offset->GetComponent(0, 0), offset->GetComponent(0, 1), offset->GetComponent(0, 2));
    for (um::Vec3& p : mesh.mesh.points)
    {
      p += o;
    }
  }
  const vtkIdType n = input->GetNumberOfPoints();
  vtkPointData* pd = input->GetPointData();
  if (this->WriteNormals)
  {
    vtkDataArray* normals = pd->GetNormals() ? pd->GetNormals() : pd->GetArray("Normals");
    if (normals && normals->GetNumberOfComponents() == 3)
    {
      mesh.normals.resize(n);
      for (vtkIdType i = 0; i < n; ++i)
      {
        double v[3];
        normals->GetTuple(i, v);
        mesh.normals[i] = { static_cast<float>(v[0]), static_cast<float>(v[1]),
          static_cast<float>(v[2]) };
      }
    }
  }
  if (this->ColorArrayName && *this->ColorArrayName)
  {
    vtkDataArray* colors = pd->GetArray(this->ColorArrayName);
    if (!colors)
    {
      vtkErrorMacro(
        "no point array '" << this->ColorArrayName << "' to colour " << this->FileName << " with");
      return;
    }
    auto* bytes = vtkUnsignedCharArray::SafeDownCast(colors);
    if (bytes && (bytes->GetNumberOfComponents() == 3 || bytes->GetNumberOfComponents() == 4))
    {
      mesh.colors.resize(n);
      for (vtkIdType i = 0; i < n; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          mesh.colors[i][k] = bytes->GetTypedComponent(i, k);
        }
      }
    }
    else
    {
      std::vector<double> values(n);
      for (vtkIdType i = 0; i < n; ++i)
      {
        values[i] = colors->GetComponent(i, 0);
      }
      mesh.colors = um::scalarColors(values, this->ColorRange[0], this->ColorRange[1]);
    }
  }
  this->UpdateProgress(0.3);
  if (this->GetAbortExecute())
  {
    return;
  }
  um::GlbOptions options;
  options.draco = this->Draco;
  options.positionTolerance = this->PositionTolerance;
  options.quantize = this->Quantize;
  options.generator = "UrbanMesh vtkUrbanMeshGLTFWriter";
  try
  {
    const um::GlbResult r = um::writeGlb(mesh, options, this->FileName);
    for (int k = 0; k < 3; ++k)
    {
      this->Origin[k] = r.origin[k];
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("cannot write " << this->FileName << ": " << e.what());
    return;
  }
  this->UpdateProgress(1.0);
}

void vtkUrbanMeshGLTFWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Draco: " << this->Draco << (um::glbHasDraco() ? "" : " (not built in)") << "\n";
  os << indent << "PositionTolerance: " << this->PositionTolerance << "\n";
  os << indent << "Quantize: " << this->Quantize << "\n";
  os << indent << "WriteNormals: " << this->WriteNormals << "\n";
  os << indent << "ColorArrayName: " << (this->ColorArrayName ? this->ColorArrayName : "(none)")
     << "\n";
  os << indent << "ColorRange: " << this->ColorRange[0] << " " << this->ColorRange[1] << "\n";
  os << indent << "Origin: " << this->Origin[0] << " " << this->Origin[1] << " " << this->Origin[2]
     << "\n";
}
