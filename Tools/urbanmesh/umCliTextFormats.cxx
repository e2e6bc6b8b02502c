// Text point clouds: XYZ, Semantic3D, Leica PTS and any whitespace- or comma-separated table of
// 3, 4, 6 or 7 columns (the column count decides the meaning), and the XYZ writer.
#include "umCliAtomicWrite.h"
#include "umCliFormats.h"
#include "umCliOptions.h"
#include "umCliTextTokens.h"

#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace umCli
{
vtkSmartPointer<vtkPolyData> readTextCloud(const std::string& path)
{
  LineReader reader(path);
  if (!reader.ok())
  {
    throw RunError("cannot open " + inQuotes(path) + ": " + std::strerror(errno));
  }
  std::vector<double> xyz, normals, intensity;
  std::vector<unsigned char> rgb;
  std::vector<double> values;
  int columns = 0;
  bool first = true;
  const char* b;
  const char* e;
  while (reader.next(b, e))
  {
    if (blank(b, e))
    {
      continue;
    }
    if (!parseNumbers(b, e, values))
    {
      throw RunError(inQuotes(path) + " line " + std::to_string(reader.lineNumber()) +
        ": not a list of numbers (expected x y z [nx ny nz] or x y z intensity r g b)");
    }
    if (first)
    {
      first = false;
      if (values.size() == 1)
      {
        continue; // a point count header (Leica .pts)
      }
      columns = static_cast<int>(values.size());
      if (columns != 3 && columns != 4 && columns != 6 && columns != 7)
      {
        throw RunError(inQuotes(path) + ": " + std::to_string(columns) +
          " columns; expected 3 (x y z), 4 (x y z intensity), 6 (x y z nx ny nz) or 7 "
          "(Semantic3D: x y z intensity r g b)");
      }
    }
    if (columns == 0)
    {
      columns = static_cast<int>(values.size());
      if (columns != 3 && columns != 4 && columns != 6 && columns != 7)
      {
        throw RunError(
          inQuotes(path) + ": " + std::to_string(columns) + " columns; expected 3, 4, 6 or 7");
      }
    }
    if (static_cast<int>(values.size()) != columns)
    {
      throw RunError(inQuotes(path) + " line " + std::to_string(reader.lineNumber()) + ": " +
        std::to_string(values.size()) + " columns, the file started with " +
        std::to_string(columns));
    }
    xyz.insert(xyz.end(), values.begin(), values.begin() + 3);
    if (columns == 6)
    {
      normals.insert(normals.end(), values.begin() + 3, values.end());
    }
    else if (columns == 4 || columns == 7)
    {
      intensity.push_back(values[3]);
      if (columns == 7)
      {
        for (int c = 4; c < 7; ++c)
        {
          const double v = values[c];
          rgb.push_back(static_cast<unsigned char>(
            std::isfinite(v) ? std::min(255.0, std::max(0.0, std::round(v))) : 0.0));
        }
      }
    }
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(makePoints(xyz));
  const vtkIdType n = data->GetNumberOfPoints();
  if (!normals.empty())
  {
    vtkNew<vtkFloatArray> array;
    array->SetName("Normals");
    array->SetNumberOfComponents(3);
    array->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < 3 * n; ++i)
    {
      array->SetValue(i, static_cast<float>(normals[i]));
    }
    data->GetPointData()->SetNormals(array);
  }
  if (!intensity.empty())
  {
    vtkNew<vtkFloatArray> array;
    array->SetName("Intensity");
    array->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      array->SetValue(i, static_cast<float>(intensity[i]));
    }
    data->GetPointData()->AddArray(array);
  }
  if (!rgb.empty())
  {
    vtkNew<vtkUnsignedCharArray> array;
    array->SetName("RGB");
    array->SetNumberOfComponents(3);
    array->SetNumberOfTuples(n);
    std::copy(rgb.begin(), rgb.end(), array->GetPointer(0));
    data->GetPointData()->SetScalars(array);
  }
  return data;
}

void writeXyz(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool)
{
  OutputFile out(file, shownPath, "w");
  std::FILE* f = out.get();
  vtkDataArray* normals = data->GetPointData()->GetNormals();
  double p[3], n[3];
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    data->GetPoint(i, p);
    if (normals)
    {
      normals->GetTuple(i, n);
      std::fprintf(f, "%.9g %.9g %.9g %.6g %.6g %.6g\n", p[0], p[1], p[2], n[0], n[1], n[2]);
    }
    else
    {
      std::fprintf(f, "%.9g %.9g %.9g\n", p[0], p[1], p[2]);
    }
  }
  out.close();
}
} // namespace umCli
