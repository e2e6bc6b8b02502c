// PLY: reading through vtkPLYReader after checking the header against the file's size, and the
// tool's own writer (binary little-endian or ASCII).
#include "umCliAtomicWrite.h"
#include "umCliFormats.h"
#include "umCliOptions.h"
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
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace umCli
{
namespace
{
int plyTypeSize(const std::string& type)
{
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
  {
    return 1;
  }
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
  {
    return 2;
  }
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
    type == "float32")
  {
    return 4;
  }
  if (type == "double" || type == "float64")
  {
    return 8;
  }
  return 0;
}

/// Checks a PLY header against the file's size: vtkPLYReader notices neither a truncated file
/// (it fills in zeros and prints to stderr) nor counts far beyond the file (it allocates them).
void checkPly(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::string format;
  struct Element
  {
    std::string name;
    long long count = 0;
    long long minSize = 0;
  };
  std::vector<Element> elements;
  bool ended = false;
  for (int n = 0; n < 100000 && std::getline(in, line); ++n)
  {
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format")
    {
      words >> format;
    }
    else if (key == "element")
    {
      Element e;
      words >> e.name >> e.count;
      if (!words || e.count < 0)
      {
        throw RunError("cannot read " + inQuotes(path) + ": bad PLY header line '" + line + "'");
      }
      elements.push_back(e);
    }
    else if (key == "property" && !elements.empty())
    {
      std::string type;
      words >> type;
      if (type == "list")
      {
        std::string countType, itemType;
        words >> countType >> itemType;
        const int items = elements.back().name == "face" ? 3 : 0;
        elements.back().minSize += plyTypeSize(countType) + items * plyTypeSize(itemType);
      }
      else
      {
        elements.back().minSize += plyTypeSize(type);
      }
    }
    else if (key == "end_header")
    {
      ended = true;
      break;
    }
  }
  if (!ended)
  {
    throw RunError("cannot read " + inQuotes(path) + ": PLY header without end_header");
  }
  const long long body = static_cast<long long>(fs::file_size(path)) - static_cast<long long>(in.tellg());
  if (format == "ascii")
  {
    long long needed = 0;
    for (const Element& e : elements)
    {
      needed += e.count;
    }
    long long lines = 0;
    std::string l;
    while (lines < needed && std::getline(in, l))
    {
      if (l.find_first_not_of(" \t\r") != std::string::npos)
      {
        ++lines;
      }
    }
    if (lines < needed)
    {
      throw RunError("cannot read " + inQuotes(path) + ": truncated ASCII PLY (" +
        std::to_string(lines) + " of " + std::to_string(needed) + " element lines)");
    }
  }
  else
  {
    long long needed = 0;
    for (const Element& e : elements)
    {
      needed += e.count * e.minSize;
    }
    if (body < needed)
    {
      std::string counts;
      for (const Element& e : elements)
      {
        counts += (counts.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
      }
      throw RunError("cannot read " + inQuotes(path) + ": truncated PLY (the header announces " +
        counts + ": at least " + std::to_string(needed) + " bytes, the file has " +
        std::to_string(body) + ")");
    }
  }
}
} // namespace

vtkSmartPointer<vtkPolyData> readPly(const std::string& path)
{
  vtkNew<vtkPLYReader> reader;
  if (!reader->CanReadFile(path.c_str()))
  {
    throw RunError("cannot read " + inQuotes(path) + ": not a PLY file");
  }
  checkPly(path);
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
  auto put = [&record](const void* v, std::size_t size) {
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
