#include "umCliIO.h"

#include "umCliAtomicWrite.h"
#include "umCliDiagnostics.h"
#include "umCliFormats.h"
#include "umCliOptions.h"
#include "umCliProgress.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace umCli
{
namespace
{
/// Cloud without its non-finite points (cells dropped: a cloud's cells are vertices).
vtkSmartPointer<vtkPolyData> dropNonFinite(vtkPolyData* input, vtkIdType& dropped)
{
  const vtkIdType n = input->GetNumberOfPoints();
  // A count first, on the raw array where it is float or double: clouds (20M-point LAS tiles)
  // almost never hold a NaN, and the id list of every point was most of their read stage.
  vtkDataArray* raw = input->GetPoints()->GetData();
  auto countBad = [&](const auto* v)
  {
    vtkIdType bad = 0;
    for (vtkIdType i = 0; i < 3 * n; ++i)
    {
      bad += !std::isfinite(v[i]);
    }
    return bad;
  };
  if (auto* f = vtkFloatArray::SafeDownCast(raw))
  {
    if (countBad(f->GetPointer(0)) == 0)
    {
      dropped = 0;
      return input;
    }
  }
  else if (auto* d = vtkDoubleArray::SafeDownCast(raw))
  {
    if (countBad(d->GetPointer(0)) == 0)
    {
      dropped = 0;
      return input;
    }
  }
  vtkNew<vtkIdList> keep;
  double p[3];
  for (vtkIdType i = 0; i < n; ++i)
  {
    input->GetPoint(i, p);
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))
    {
      keep->InsertNextId(i);
    }
  }
  dropped = n - keep->GetNumberOfIds();
  if (dropped == 0)
  {
    return input;
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataType(input->GetPoints()->GetDataType());
  input->GetPoints()->GetPoints(keep, points);
  out->SetPoints(points);
  out->GetPointData()->CopyAllocate(input->GetPointData(), keep->GetNumberOfIds());
  for (vtkIdType j = 0; j < keep->GetNumberOfIds(); ++j)
  {
    out->GetPointData()->CopyData(input->GetPointData(), keep->GetId(j), j);
  }
  return out;
}
} // namespace

std::string extensionOf(const std::string& path)
{
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool hasSurface(vtkPolyData* data)
{
  return data && (data->GetNumberOfPolys() > 0 || data->GetNumberOfStrips() > 0);
}

long long countTriangles(vtkPolyData* data)
{
  if (!data)
  {
    return 0;
  }
  long long n = 0;
  auto count = [&n](vtkCellArray* cells, bool strips)
  {
    auto it = vtk::TakeSmartPointer(cells->NewIterator());
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
    {
      vtkIdType npts;
      const vtkIdType* pts;
      it->GetCurrentCell(npts, pts);
      if (npts >= 3)
      {
        n += npts - 2;
      }
    }
    (void)strips;
  };
  count(data->GetPolys(), false);
  count(data->GetStrips(), true);
  return n;
}

vtkSmartPointer<vtkPolyData> readPolyData(const std::string& path)
{
  std::error_code ec;
  if (!fs::exists(path, ec))
  {
    throw RunError("input " + inQuotes(path) + " does not exist");
  }
  if (fs::is_directory(path, ec))
  {
    throw RunError("input " + inQuotes(path) + " is a directory");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
    {
      throw RunError("cannot open " + inQuotes(path) + ": " + std::strerror(errno));
    }
  }
  if (fs::file_size(path, ec) == 0)
  {
    throw RunError("input " + inQuotes(path) + " is empty");
  }
  const std::string ext = extensionOf(path);
  const Format* format = findFormat(ext);
  if (!format || !format->read)
  {
    throw RunError("unsupported input extension '" + ext + "' of " + inQuotes(path) +
      " (read: " + extensionList(Listed::Readable) + ")");
  }
  vtkSmartPointer<vtkPolyData> data = format->read(path);
  if (!data || data->GetNumberOfPoints() == 0)
  {
    throw RunError("input " + inQuotes(path) + " has no points");
  }
  if (!hasSurface(data))
  {
    vtkIdType dropped = 0;
    data = dropNonFinite(data, dropped);
    if (dropped > 0)
    {
      if (data->GetNumberOfPoints() == 0)
      {
        throw RunError("input " + inQuotes(path) + " has no point with finite coordinates");
      }
      addWarning("dropped " + thousands(dropped) + " points with NaN/Inf coordinates from " +
        inQuotes(path));
    }
  }
  else
  {
    double p[3];
    for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
    {
      data->GetPoint(i, p);
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
      {
        throw RunError("input mesh " + inQuotes(path) + ": point " + std::to_string(i) +
          " has NaN/Inf coordinates");
      }
    }
  }
  return data;
}

void checkOutputPath(const std::string& path, bool createDirectory)
{
  const std::string ext = extensionOf(path);
  const Format* format = findFormat(ext);
  if (!format || !format->write)
  {
    throw RunError("unsupported output extension '" + ext + "' of " + inQuotes(path) +
      " (write: " + extensionList(Listed::Writable) + ")");
  }
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty())
  {
    dir = ".";
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
  {
    if (createDirectory)
    {
      fs::create_directories(dir, ec);
      if (ec)
      {
        throw RunError("cannot create directory " + inQuotes(dir.string()) + ": " + ec.message());
      }
    }
    else
    {
      throw RunError("output directory " + inQuotes(dir.string()) + " does not exist");
    }
  }
  if (fs::is_directory(path, ec))
  {
    throw RunError("output " + inQuotes(path) + " is a directory");
  }
}

void writePolyData(vtkPolyData* data, const std::string& path, bool ascii)
{
  checkOutputPath(path);
  const Format* format = findFormat(extensionOf(path));
  writeAtomically(
    path, [&](const std::string& temporary) { format->write(data, temporary, path, ascii); });
}
} // namespace umCli
