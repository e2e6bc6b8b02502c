// PLY: reading through vtkPLYReader after a full check of the file (umCliPlyCheck.h), and the
// tool's own writer (binary little-endian or ASCII).
#include "umCliAtomicWrite.h"
#include "umCliFormats.h"
#include "umCliOptions.h"
#include "umCliPlyCheck.h"
#include "umCliVtkRun.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPLYReader.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include <cstdint>
#include <vector>

namespace umCli
{
vtkSmartPointer<vtkPolyData> readPly(const std::string& path)
{
  vtkNew<vtkPLYReader> reader;
  if (!reader->CanReadFile(path.c_str()))
  {
    throw RunError("cannot read " + inQuotes(path) + ": not a PLY file");
  }
  // vtkPLYReader trusts the file: a bad one must not reach it.
  const std::string problem = plyProblem(path);
  if (!problem.empty())
  {
    throw RunError("cannot read " + inQuotes(path) + ": " + problem);
  }
  return runReader(reader.Get(), path);
}

/// PLY writer (binary little-endian or ASCII): x y z (float, or double when the points are),
/// nx ny nz when the data has normals, red green blue from a 3-component unsigned char "RGB"
/// array, and the polygons (strips triangulated). vtkPLYWriter of VTK 9.1 drops normals.
void writePly(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii)
{
  OutputFile out(file, shownPath, "wb");
  std::FILE* f = out.get();
  const vtkIdType n = data->GetNumberOfPoints();
  const bool dbl = data->GetPoints() && data->GetPoints()->GetDataType() == VTK_DOUBLE;
  vtkDataArray* normals = data->GetPointData()->GetNormals();
  if (normals && (normals->GetNumberOfComponents() != 3 || normals->GetNumberOfTuples() != n))
  {
    normals = nullptr;
  }
  vtkUnsignedCharArray* rgb =
    vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetArray("RGB"));
  if (rgb && (rgb->GetNumberOfComponents() != 3 || rgb->GetNumberOfTuples() != n))
  {
    rgb = nullptr;
  }
  // Faces: polygons as they are, strips as triangles.
  std::vector<vtkIdType> faceData;
  long long faces = 0;
  {
    auto it = vtk::TakeSmartPointer(data->GetPolys()->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType npts;
      const vtkIdType* pts;
      it->GetCurrentCell(npts, pts);
      if (npts < 3 || npts > 255)
      {
        continue;
      }
      faceData.push_back(npts);
      faceData.insert(faceData.end(), pts, pts + npts);
      ++faces;
    }
    auto st = vtk::TakeSmartPointer(data->GetStrips()->NewIterator());
    for (st->GoToFirstCell(); !st->IsDoneWithTraversal(); st->GoToNextCell())
    {
      vtkIdType npts;
      const vtkIdType* pts;
      st->GetCurrentCell(npts, pts);
      for (vtkIdType k = 0; k + 2 < npts; ++k)
      {
        faceData.push_back(3);
        if (k % 2 == 0)
        {
          faceData.insert(faceData.end(), { pts[k], pts[k + 1], pts[k + 2] });
        }
        else
        {
          faceData.insert(faceData.end(), { pts[k + 1], pts[k], pts[k + 2] });
        }
        ++faces;
      }
    }
  }
  const char* type = dbl ? "double" : "float";
  std::fprintf(f, "ply\nformat %s 1.0\ncomment written by urbanmesh\nelement vertex %lld\n",
    ascii ? "ascii" : "binary_little_endian", static_cast<long long>(n));
  std::fprintf(f, "property %s x\nproperty %s y\nproperty %s z\n", type, type, type);
  if (normals)
  {
    std::fprintf(f, "property float nx\nproperty float ny\nproperty float nz\n");
  }
  if (rgb)
  {
    std::fprintf(f, "property uchar red\nproperty uchar green\nproperty uchar blue\n");
  }
  std::fprintf(f, "element face %lld\nproperty list uchar int vertex_indices\nend_header\n", faces);
  std::vector<char> record;
  auto put = [&record](const void* v, std::size_t size)
  {
    const char* c = static_cast<const char*>(v);
    record.insert(record.end(), c, c + size);
  };
  double p[3], nn[3];
  for (vtkIdType i = 0; i < n; ++i)
  {
    data->GetPoint(i, p);
    if (normals)
    {
      normals->GetTuple(i, nn);
    }
    const unsigned char* c = rgb ? rgb->GetPointer(3 * i) : nullptr;
    if (ascii)
    {
      std::fprintf(f, dbl ? "%.17g %.17g %.17g" : "%.9g %.9g %.9g", p[0], p[1], p[2]);
      if (normals)
      {
        std::fprintf(f, " %.7g %.7g %.7g", nn[0], nn[1], nn[2]);
      }
      if (c)
      {
        std::fprintf(f, " %u %u %u", c[0], c[1], c[2]);
      }
      std::fputc('\n', f);
      continue;
    }
    record.clear();
    for (int k = 0; k < 3; ++k)
    {
      if (dbl)
      {
        put(&p[k], sizeof(double));
      }
      else
      {
        const float v = static_cast<float>(p[k]);
        put(&v, sizeof(float));
      }
    }
    if (normals)
    {
      for (int k = 0; k < 3; ++k)
      {
        const float v = static_cast<float>(nn[k]);
        put(&v, sizeof(float));
      }
    }
    if (c)
    {
      put(c, 3);
    }
    std::fwrite(record.data(), 1, record.size(), f);
  }
  for (std::size_t i = 0; i < faceData.size();)
  {
    const vtkIdType npts = faceData[i++];
    if (ascii)
    {
      std::fprintf(f, "%lld", static_cast<long long>(npts));
      for (vtkIdType k = 0; k < npts; ++k)
      {
        std::fprintf(f, " %lld", static_cast<long long>(faceData[i + k]));
      }
      std::fputc('\n', f);
    }
    else
    {
      record.clear();
      const unsigned char count = static_cast<unsigned char>(npts);
      put(&count, 1);
      for (vtkIdType k = 0; k < npts; ++k)
      {
        const std::int32_t id = static_cast<std::int32_t>(faceData[i + k]);
        put(&id, sizeof(id));
      }
      std::fwrite(record.data(), 1, record.size(), f);
    }
    i += static_cast<std::size_t>(npts);
  }
  out.close();
}
} // namespace umCli
