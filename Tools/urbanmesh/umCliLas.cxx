// LAS and LAZ point clouds: read through vtkUrbanMeshLASReader (absolute double coordinates, so
// PLY and VTP outputs keep the file's millimetres; LAZ of formats 0-3 and 6-8 decoded, others
// refused with the conversion message), written by the um_las core writer.
#include "umCliFormats.h"
#include "umCliIO.h"
#include "umCliOptions.h"
#include "umCliVtkRun.h"

#include "umLas.h"
#include "vtkUrbanMeshLASReader.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace umCli
{
namespace
{
std::string& classesSetting()
{
  static std::string classes;
  return classes;
}

// --bounds: xmin,xmax,ymin,ymax,zmin,zmax in file coordinates; empty when not given.
std::vector<double>& boundsSetting()
{
  static std::vector<double> bounds;
  return bounds;
}

// The first component of `name` as integers clamped to [0, top], or empty when absent.
template <class Vec>
void copyArray(
  vtkPolyData* data, const char* name, int components, double top, double factor, Vec& out)
{
  vtkDataArray* a = data->GetPointData()->GetArray(name);
  if (!a || a->GetNumberOfComponents() < components)
  {
    return;
  }
  const vtkIdType n = data->GetNumberOfPoints();
  out.resize(static_cast<std::size_t>(n) * components);
  for (vtkIdType i = 0; i < n; ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      const double v = a->GetComponent(i, c) * factor;
      out[std::size_t(i) * components + c] = static_cast<typename Vec::value_type>(
        std::isfinite(v) ? std::min(std::max(std::round(v), 0.0), top) : 0.0);
    }
  }
}
} // namespace

void setLasClasses(const Options& options, const std::string& input)
{
  classesSetting().clear();
  boundsSetting().clear();
  const std::string ext = extensionOf(input);
  const bool las = ext == ".las" || ext == ".laz";
  if (options.given("bounds"))
  {
    if (!las)
    {
      throw UsageError("--bounds crops a .las/.laz input while reading, not " + inQuotes(input));
    }
    std::vector<double> b = options.numbers("bounds", -1e300, 1e300);
    if (b.size() != 6)
    {
      throw UsageError("--bounds needs six numbers XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX (got " +
        std::to_string(b.size()) + ")");
    }
    for (int a = 0; a < 3; ++a)
    {
      if (!(b[2 * a] <= b[2 * a + 1]))
      {
        throw UsageError(
          "--bounds: the minimum of " + std::string(1, "xyz"[a]) + " is above its maximum");
      }
    }
    boundsSetting() = b;
  }
  if (!options.given("classes"))
  {
    return;
  }
  if (!las)
  {
    throw UsageError("--classes selects LiDAR classes of a .las input, not of " + inQuotes(input));
  }
  std::string list;
  for (double c : options.numbers("classes", 0, 255))
  {
    if (c != std::floor(c))
    {
      throw UsageError("--classes: " + std::to_string(c) + " is not a class number (0-255)");
    }
    list += (list.empty() ? "" : ",") + std::to_string(static_cast<int>(c));
  }
  classesSetting() = list;
}

vtkSmartPointer<vtkPolyData> readLas(const std::string& path)
{
  vtkNew<vtkUrbanMeshLASReader> reader;
  reader->RecentreOff();
  reader->SetClasses(classesSetting().c_str());
  const std::vector<double>& bounds = boundsSetting();
  if (!bounds.empty())
  {
    reader->UseBoundsOn();
    reader->SetBounds(bounds.data());
  }
  vtkSmartPointer<vtkPolyData> data;
  try
  {
    data = runReader(reader.Get(), path);
  }
  catch (const RunError& e)
  {
    // The reader's messages start with the quoted path, which runReader also names.
    std::string what = e.what();
    const std::string twice = inQuotes(path) + ": " + inQuotes(path) + ": ";
    const std::size_t at = what.find(twice);
    if (at != std::string::npos)
    {
      what.erase(at, inQuotes(path).size() + 2);
    }
    throw RunError(what);
  }
  if (data->GetNumberOfPoints() == 0 && (!classesSetting().empty() || !bounds.empty()) &&
    reader->GetHeaderPointCount() > 0)
  {
    std::string why = classesSetting().empty() ? "" : "is of class " + classesSetting();
    if (!bounds.empty())
    {
      why += std::string(why.empty() ? "" : " and ") + "lies inside --bounds";
    }
    throw RunError("none of the " + std::to_string(reader->GetHeaderPointCount()) + " points of " +
      inQuotes(path) + " " + why);
  }
  return data;
}

namespace
{
void writeLasOrLaz(
  vtkPolyData* data, const std::string& file, const std::string& shownPath, bool laz)
{
  um::las::PointCloud pc;
  const vtkIdType n = data->GetNumberOfPoints();
  // Points read with Recentre (ParaView) are relative to the field data Offset: add it back.
  double offset[3] = { 0, 0, 0 };
  if (auto* o = vtkDataArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("Offset")))
  {
    if (o->GetNumberOfComponents() == 3 && o->GetNumberOfTuples() == 1)
    {
      o->GetTuple(0, offset);
    }
  }
  pc.xyz.resize(3 * static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3];
    data->GetPoint(i, p);
    for (int a = 0; a < 3; ++a)
    {
      pc.xyz[3 * std::size_t(i) + a] = p[a] + offset[a];
    }
  }
  copyArray(data, "Classification", 1, 255, 1, pc.classification);
  copyArray(data, "Intensity", 1, 65535, 1, pc.intensity);
  copyArray(data, "ReturnNumber", 1, 15, 1, pc.returnNumber);
  copyArray(data, "NumberOfReturns", 1, 15, 1, pc.numberOfReturns);
  copyArray(data, "GpsTime", 1, 1e300, 1, pc.gpsTime);
  if (vtkDataArray* rgb = data->GetPointData()->GetArray("RGB"))
  {
    // 8-bit colours (PLY) spread over LAS's 16 bits: 255 -> 65535.
    copyArray(data, "RGB", 3, 65535, vtkUnsignedCharArray::SafeDownCast(rgb) ? 257.0 : 1.0, pc.rgb);
  }
  if (!pc.gpsTime.empty())
  {
    vtkDataArray* g = data->GetPointData()->GetArray("GpsTime");
    for (vtkIdType i = 0; i < n; ++i)
    {
      pc.gpsTime[std::size_t(i)] = g->GetComponent(i, 0); // not rounded: a time in seconds
    }
  }
  um::las::WriteOptions options;
  // by the shown name's extension: `file` is a temporary name
  options.compression =
    laz ? um::las::WriteOptions::Compression::Laz : um::las::WriteOptions::Compression::None;
  if (auto* crs = vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("CRS")))
  {
    if (crs->GetNumberOfValues() > 0)
    {
      options.crs = crs->GetValue(0);
    }
  }
  try
  {
    um::las::writeLas(file, pc, options);
  }
  catch (const std::exception& e)
  {
    throw RunError("cannot write " + inQuotes(shownPath) + ": " + e.what());
  }
}
} // namespace

void writeLas(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool)
{
  writeLasOrLaz(data, file, shownPath, false);
}

void writeLaz(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool)
{
  writeLasOrLaz(data, file, shownPath, true);
}

int epsgOfCrs(vtkPolyData* data)
{
  auto* crs =
    data ? vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("CRS")) : nullptr;
  if (!crs || crs->GetNumberOfValues() == 0)
  {
    return 0;
  }
  const std::string text = crs->GetValue(0);
  auto digits = [](const std::string& t, std::size_t at)
  {
    long v = 0;
    std::size_t k = at;
    while (k < t.size() && t[k] >= '0' && t[k] <= '9' && v < 1000000)
    {
      v = 10 * v + (t[k++] - '0');
    }
    return k > at && v < 1000000 ? static_cast<int>(v) : 0;
  };
  if (text.compare(0, 5, "EPSG:") == 0)
  {
    return digits(text, 5); // "EPSG:28992+5709": the horizontal code
  }
  // WKT of a projected CRS: its own identifier is the EPSG authority at bracket depth 1 (the
  // last one; those of its datum, units etc. are deeper).
  const bool projected = text.compare(0, 6, "PROJCS") == 0 || text.compare(0, 7, "PROJCRS") == 0 ||
    text.compare(0, 12, "PROJECTEDCRS") == 0;
  if (!projected)
  {
    return 0;
  }
  int depth = 0;
  int found = 0;
  for (std::size_t i = 0; i < text.size(); ++i)
  {
    const char c = text[i];
    if (c == '[' || c == '(')
    {
      ++depth;
    }
    else if (c == ']' || c == ')')
    {
      --depth;
    }
    else if (depth == 1)
    {
      for (const char* key : { "AUTHORITY[\"EPSG\",\"", "ID[\"EPSG\"," })
      {
        const std::size_t len = std::char_traits<char>::length(key);
        if (text.compare(i, len, key) == 0)
        {
          found = digits(text, i + len);
        }
      }
    }
  }
  return found;
}
} // namespace umCli
