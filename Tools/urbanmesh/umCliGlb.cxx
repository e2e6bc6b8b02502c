// .glb output of the format table: vtkUrbanMeshGLTFWriter with Draco when built in, the normals
// and an "RGB" colour array when the data has them.
#include "umCliFormats.h"
#include "umCliVtkRun.h"

#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUrbanMeshGLTFWriter.h"

#include "umGlb.h"

namespace umCli
{
void writeGlbFile(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool)
{
  vtkNew<vtkUrbanMeshGLTFWriter> writer;
  writer->SetDraco(um::glbHasDraco());
  auto* rgb = vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetArray("RGB"));
  if (rgb && rgb->GetNumberOfComponents() >= 3)
  {
    writer->SetColorArrayName("RGB");
  }
  runWriter(writer.Get(), data, file, shownPath);
}
} // namespace umCli
