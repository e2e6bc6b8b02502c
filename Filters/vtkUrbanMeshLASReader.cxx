#include "vtkUrbanMeshLASReader.h"

#include "umLas.h"
#include "vtkUrbanMeshConvert.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTypeInt32Array.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#ifdef __linux__
#include <sys/mman.h>
#endif

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>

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

// An array of `tuples` uninitialised tuples. A large one gets a block of whole 2 MB pages marked
// for transparent huge pages, adopted by the array (freed by it with free()): the output arrays
// are fresh memory the size of the file, and their first touch on 4 KB pages was most of the
// read's time (a page fault per 4 KB, expensive in a VM); on 2 MB pages it faults 512x less.
template <typename ArrayT>
vtkSmartPointer<ArrayT> MakeArray(const char* name, int components, vtkIdType tuples)
{
  using T = typename ArrayT::ValueType;
  auto array = vtkSmartPointer<ArrayT>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
#ifdef __linux__
  constexpr std::size_t hugePage = std::size_t(2) << 20;
  const std::size_t values = static_cast<std::size_t>(tuples) * components;
  const std::size_t bytes = values * sizeof(T);
  if (bytes >= hugePage / 2)
  {
    const std::size_t rounded = (bytes + hugePage - 1) & ~(hugePage - 1);
    void* block = nullptr;
    if (posix_memalign(&block, hugePage, rounded) == 0)
    {
      madvise(block, rounded, MADV_HUGEPAGE); // a hint: refused, only the speed changes
      array->SetArray(static_cast<T*>(block), static_cast<vtkIdType>(values), 0,
        vtkAbstractArray::VTK_DATA_ARRAY_FREE);
      return array;
    }
  }
#endif
  array->SetNumberOfTuples(tuples);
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

  // The header first (its count sizes the arrays, its bounds give the origin), then the records
  // streamed chunk by chunk straight into the VTK arrays: the only full-size memory is the
  // output's. Filtered reads allocate for every record, but a page becomes resident only when a
  // kept point is written to it (large allocations are fresh mappings), and the arrays are
  // shrunk to the kept points at the end: the resident memory follows the kept points.
  um::las::Header header;
  try
  {
    header = um::las::readLasHeader(this->FileName);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what()); // the core's message names the file and the problem
    return 0;
  }
  const um::las::FormatTraits traits = um::las::formatTraits(header.pointFormat);
  const vtkIdType all = static_cast<vtkIdType>(header.pointCount);
  const bool hasGps = traits.gpsTimeOffset >= 0;
  const bool hasRgb = traits.rgbOffset >= 0;
  std::array<double, 3> origin{ { 0, 0, 0 } };
  if (this->Recentre)
  {
    origin = um::las::suggestedOrigin(header);
  }

  vtkNew<vtkPoints> points;
  if (this->Recentre)
  {
    points->SetData(MakeArray<vtkFloatArray>("Points", 3, all));
  }
  else
  {
    points->SetData(MakeArray<vtkDoubleArray>("Points", 3, all));
  }
  auto classification = MakeArray<vtkUnsignedCharArray>("Classification", 1, all);
  auto intensity = MakeArray<vtkUnsignedShortArray>("Intensity", 1, all);
  auto returnNumber = MakeArray<vtkUnsignedCharArray>("ReturnNumber", 1, all);
  auto numberOfReturns = MakeArray<vtkUnsignedCharArray>("NumberOfReturns", 1, all);
  auto gpsTime = MakeArray<vtkDoubleArray>("GpsTime", 1, hasGps ? all : 0);
  auto rgb = MakeArray<vtkUnsignedShortArray>("RGB", 3, hasRgb ? all : 0);

  vtkIdType n = 0; // points stored so far
  float* floatXyz =
    this->Recentre ? static_cast<vtkFloatArray*>(points->GetData())->GetPointer(0) : nullptr;
  double* doubleXyz =
    this->Recentre ? nullptr : static_cast<vtkDoubleArray*>(points->GetData())->GetPointer(0);
  auto sink = [&](const um::las::PointCloud& c)
  {
    const std::size_t m = c.size();
    if (n + static_cast<vtkIdType>(m) > all)
    {
      throw um::las::LasError("the file changed while it was read");
    }
    if (floatXyz)
    {
      float* dst = floatXyz + 3 * n;
      for (std::size_t i = 0; i < m; ++i)
      {
        for (int k = 0; k < 3; ++k)
        {
          dst[3 * i + k] = static_cast<float>(c.xyz[3 * i + k] - origin[k]);
        }
      }
    }
    else
    {
      std::memcpy(doubleXyz + 3 * n, c.xyz.data(), 3 * m * sizeof(double));
    }
    std::memcpy(classification->GetPointer(n), c.classification.data(), m);
    std::memcpy(intensity->GetPointer(n), c.intensity.data(), 2 * m);
    std::memcpy(returnNumber->GetPointer(n), c.returnNumber.data(), m);
    std::memcpy(numberOfReturns->GetPointer(n), c.numberOfReturns.data(), m);
    if (hasGps)
    {
      std::memcpy(gpsTime->GetPointer(n), c.gpsTime.data(), 8 * m);
    }
    if (hasRgb)
    {
      std::memcpy(rgb->GetPointer(3 * n), c.rgb.data(), 6 * m);
    }
    n += static_cast<vtkIdType>(m);
  };
  try
  {
    um::las::streamLas(this->FileName, options, sink);
  }
  catch (const um::Aborted&)
  {
    return 1; // aborted: an empty output, as VTK filters do
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  if (n < all)
  {
    // Resize() reallocates to the kept size (for large blocks without copying the pages).
    points->GetData()->Resize(n);
    points->SetNumberOfPoints(n);
    for (vtkDataArray* array :
      { static_cast<vtkDataArray*>(classification), static_cast<vtkDataArray*>(intensity),
        static_cast<vtkDataArray*>(returnNumber), static_cast<vtkDataArray*>(numberOfReturns) })
    {
      array->Resize(n);
      array->SetNumberOfTuples(n);
    }
    if (hasGps)
    {
      gpsTime->Resize(n);
      gpsTime->SetNumberOfTuples(n);
    }
    if (hasRgb)
    {
      rgb->Resize(n);
      rgb->SetNumberOfTuples(n);
    }
  }
  this->CRS = header.crs;
  this->HeaderPointCount = all;
  this->PointFormat = header.pointFormat;
  for (int k = 0; k < 3; ++k)
  {
    this->Offset[k] = origin[k];
  }
  this->UpdateProgress(0.95);

  // One vertex cell per point, built from offsets and connectivity directly; 32-bit ids when
  // they fit (half the memory of vtkIdType, and this array is as large as the points).
  vtkNew<vtkCellArray> verts;
  auto fillVerts = [&](auto offsets, auto connectivity)
  {
    auto* o = offsets->GetPointer(0);
    auto* c = connectivity->GetPointer(0);
    for (vtkIdType i = 0; i < n; ++i)
    {
      o[i] = static_cast<typename std::remove_pointer<decltype(o)>::type>(i);
      c[i] = static_cast<typename std::remove_pointer<decltype(c)>::type>(i);
    }
    o[n] = static_cast<typename std::remove_pointer<decltype(o)>::type>(n);
    verts->SetData(offsets, connectivity);
  };
  if (n < VTK_INT_MAX)
  {
    fillVerts(MakeArray<vtkTypeInt32Array>("Offsets", 1, n + 1),
      MakeArray<vtkTypeInt32Array>("Connectivity", 1, n));
  }
  else
  {
    fillVerts(MakeArray<vtkTypeInt64Array>("Offsets", 1, n + 1),
      MakeArray<vtkTypeInt64Array>("Connectivity", 1, n));
  }

  output->SetPoints(points);
  output->SetVerts(verts);
  vtkPointData* pd = output->GetPointData();
  pd->AddArray(classification);
  pd->AddArray(intensity);
  pd->AddArray(returnNumber);
  pd->AddArray(numberOfReturns);
  if (hasGps)
  {
    pd->AddArray(gpsTime);
  }
  if (hasRgb)
  {
    pd->AddArray(rgb);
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
  os << indent << "Bounds: " << this->Bounds[0] << " " << this->Bounds[1] << " " << this->Bounds[2]
     << " " << this->Bounds[3] << " " << this->Bounds[4] << " " << this->Bounds[5] << "\n";
  os << indent << "Recentre: " << this->Recentre << "\n";
  os << indent << "Offset: " << this->Offset[0] << " " << this->Offset[1] << " " << this->Offset[2]
     << "\n";
  os << indent << "CRS: " << this->CRS << "\n";
  os << indent << "HeaderPointCount: " << this->HeaderPointCount << "\n";
  os << indent << "PointFormat: " << this->PointFormat << "\n";
}
