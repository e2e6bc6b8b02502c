#include "umCliIO.h"

#include "umCliOptions.h"
#include "umCliProgress.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkDoubleArray.h"
#include "vtkErrorCode.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkOBJWriter.h"
#include "vtkPLYReader.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataReader.h"
#include "vtkPolyDataWriter.h"
#include "vtkUnsignedCharArray.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <fstream>
#include <vector>

namespace fs = std::filesystem;

namespace umCli
{
namespace
{
// The temporary file being written, for removal on failure or on a signal.
char pendingTemporary[4096] = { 0 };

std::string quoted(const std::string& path)
{
  return "'" + path + "'";
}

/// Reads a text file in large chunks and hands out its lines (without the newline).
class LineReader
{
public:
  explicit LineReader(const std::string& path)
    : File(std::fopen(path.c_str(), "rb"))
  {
    this->Buffer.resize(1 << 22);
  }
  ~LineReader()
  {
    if (this->File)
    {
      std::fclose(this->File);
    }
  }
  bool ok() const { return this->File != nullptr; }
  long long lineNumber() const { return this->Line; }

  /// Next line as [begin, end); false at the end of the file.
  bool next(const char*& begin, const char*& end)
  {
    while (true)
    {
      const char* data = this->Buffer.data();
      const void* nl = std::memchr(data + this->Pos, '\n', this->Size - this->Pos);
      if (nl)
      {
        begin = data + this->Pos;
        end = static_cast<const char*>(nl);
        this->Pos = static_cast<std::size_t>(end - data) + 1;
        ++this->Line;
        if (end > begin && end[-1] == '\r')
        {
          --end;
        }
        return true;
      }
      if (this->Eof)
      {
        if (this->Pos < this->Size)
        {
          begin = data + this->Pos;
          end = data + this->Size;
          this->Pos = this->Size;
          ++this->Line;
          if (end > begin && end[-1] == '\r')
          {
            --end;
          }
          return true;
        }
        return false;
      }
      // Move the partial line to the front and read more.
      const std::size_t rest = this->Size - this->Pos;
      std::memmove(this->Buffer.data(), data + this->Pos, rest);
      this->Size = rest;
      this->Pos = 0;
      if (this->Size == this->Buffer.size())
      {
        this->Buffer.resize(this->Buffer.size() * 2);
      }
      const std::size_t got = std::fread(
        this->Buffer.data() + this->Size, 1, this->Buffer.size() - this->Size, this->File);
      this->Size += got;
      if (got == 0)
      {
        this->Eof = true;
      }
    }
  }

private:
  std::FILE* File;
  std::vector<char> Buffer;
  std::size_t Size = 0;
  std::size_t Pos = 0;
  bool Eof = false;
  long long Line = 0;
};

/// Splits [begin, end) into numbers (whitespace or comma separated); a '#' starts a comment.
/// Returns false on a token that is not a number.
bool parseNumbers(const char* begin, const char* end, std::vector<double>& out)
{
  out.clear();
  const char* p = begin;
  while (p < end)
  {
    while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == ';'))
    {
      ++p;
    }
    if (p >= end || *p == '#')
    {
      break;
    }
    if (*p == '+')
    {
      ++p;
    }
    double v = 0;
    auto r = std::from_chars(p, end, v);
    if (r.ec == std::errc::result_out_of_range)
    {
      v = std::numeric_limits<double>::quiet_NaN();
    }
    else if (r.ec != std::errc())
    {
      return false;
    }
    out.push_back(v);
    p = r.ptr;
    if (p < end && !(*p == ' ' || *p == '\t' || *p == ',' || *p == ';' || *p == '#'))
    {
      return false;
    }
  }
  return true;
}

bool blank(const char* begin, const char* end)
{
  for (const char* p = begin; p < end; ++p)
  {
    if (*p == '#')
    {
      return true;
    }
    if (!std::isspace(static_cast<unsigned char>(*p)))
    {
      return false;
    }
  }
  return true;
}

/// Points array of the right precision: double when coordinates are far from the origin.
vtkSmartPointer<vtkPoints> makePoints(const std::vector<double>& xyz)
{
  double largest = 0;
  for (double v : xyz)
  {
    if (std::isfinite(v))
    {
      largest = std::max(largest, std::abs(v));
    }
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataType(largest > 1e5 ? VTK_DOUBLE : VTK_FLOAT);
  const vtkIdType n = static_cast<vtkIdType>(xyz.size() / 3);
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->SetPoint(i, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  }
  return points;
}

/// XYZ / Semantic3D / any whitespace-separated text point cloud, by column count.
vtkSmartPointer<vtkPolyData> readTextCloud(const std::string& path)
{
  LineReader reader(path);
  if (!reader.ok())
  {
    throw RunError("cannot open " + quoted(path) + ": " + std::strerror(errno));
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
      throw RunError(quoted(path) + " line " + std::to_string(reader.lineNumber()) +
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
        throw RunError(quoted(path) + ": " + std::to_string(columns) +
          " columns; expected 3 (x y z), 4 (x y z intensity), 6 (x y z nx ny nz) or 7 "
          "(Semantic3D: x y z intensity r g b)");
      }
    }
    if (columns == 0)
    {
      columns = static_cast<int>(values.size());
      if (columns != 3 && columns != 4 && columns != 6 && columns != 7)
      {
        throw RunError(quoted(path) + ": " + std::to_string(columns) + " columns; expected 3, 4, 6 or 7");
      }
    }
    if (static_cast<int>(values.size()) != columns)
    {
      throw RunError(quoted(path) + " line " + std::to_string(reader.lineNumber()) + ": " +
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

/// ASCII OFF (also COFF, NOFF, CNOFF headers; extra per-vertex/per-face values are ignored).
vtkSmartPointer<vtkPolyData> readOff(const std::string& path)
{
  LineReader reader(path);
  if (!reader.ok())
  {
    throw RunError("cannot open " + quoted(path) + ": " + std::strerror(errno));
  }
  auto fail = [&](const std::string& what) {
    throw RunError(quoted(path) + " line " + std::to_string(reader.lineNumber()) + ": " + what);
  };
  const char* b;
  const char* e;
  // Header keyword.
  bool gotHeader = false;
  std::vector<double> counts;
  while (reader.next(b, e))
  {
    if (blank(b, e))
    {
      continue;
    }
    while (b < e && std::isspace(static_cast<unsigned char>(*b)))
    {
      ++b;
    }
    const char* word = b;
    while (b < e && std::isalpha(static_cast<unsigned char>(*b)))
    {
      ++b;
    }
    const std::string keyword(word, b);
    if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0)
    {
      fail("not an OFF file (no OFF header)");
    }
    if (keyword.find_first_not_of("STCNOF") != std::string::npos || keyword.find('4') != std::string::npos)
    {
      fail("unsupported OFF variant '" + keyword + "'");
    }
    std::string rest(b, e);
    if (rest.find("BINARY") != std::string::npos)
    {
      fail("binary OFF is not supported, only ASCII OFF");
    }
    if (!parseNumbers(b, e, counts))
    {
      fail("bad OFF header");
    }
    gotHeader = true;
    break;
  }
  if (!gotHeader)
  {
    throw RunError(quoted(path) + " is empty");
  }
  while (counts.empty() && reader.next(b, e))
  {
    if (blank(b, e))
    {
      continue;
    }
    if (!parseNumbers(b, e, counts))
    {
      fail("bad vertex/face counts");
    }
  }
  if (counts.size() < 2 || counts[0] < 0 || counts[1] < 0 || counts[0] != std::floor(counts[0]) ||
    counts[1] != std::floor(counts[1]) || counts[0] > 2e9 || counts[1] > 2e9)
  {
    fail("bad vertex/face counts (expected 'nv nf ne')");
  }
  const long long nv = static_cast<long long>(counts[0]);
  const long long nf = static_cast<long long>(counts[1]);
  std::vector<double> xyz;
  xyz.reserve(static_cast<std::size_t>(std::min<long long>(nv, 1 << 20)) * 3);
  std::vector<double> values;
  for (long long i = 0; i < nv;)
  {
    if (!reader.next(b, e))
    {
      throw RunError(quoted(path) + ": ends after " + std::to_string(i) + " of " +
        std::to_string(nv) + " vertices");
    }
    if (blank(b, e))
    {
      continue;
    }
    if (!parseNumbers(b, e, values) || values.size() < 3)
    {
      fail("bad vertex (expected x y z)");
    }
    xyz.insert(xyz.end(), values.begin(), values.begin() + 3);
    ++i;
  }
  vtkNew<vtkCellArray> polys;
  std::vector<vtkIdType> ids;
  for (long long f = 0; f < nf;)
  {
    if (!reader.next(b, e))
    {
      throw RunError(quoted(path) + ": ends after " + std::to_string(f) + " of " +
        std::to_string(nf) + " faces");
    }
    if (blank(b, e))
    {
      continue;
    }
    if (!parseNumbers(b, e, values) || values.empty())
    {
      fail("bad face (expected n i1 ... in)");
    }
    const double count = values[0];
    if (count < 0 || count != std::floor(count) || values.size() < 1 + count)
    {
      fail("bad face (expected n i1 ... in)");
    }
    const int n = static_cast<int>(count);
    ids.resize(n);
    for (int k = 0; k < n; ++k)
    {
      const double id = values[1 + k];
      if (!(id >= 0 && id < static_cast<double>(nv)) || id != std::floor(id))
      {
        fail("face vertex index out of range");
      }
      ids[k] = static_cast<vtkIdType>(id);
    }
    if (n >= 3)
    {
      polys->InsertNextCell(n, ids.data());
    }
    ++f;
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(makePoints(xyz));
  if (polys->GetNumberOfCells() > 0)
  {
    data->SetPolys(polys);
  }
  return data;
}

/// Cloud without its non-finite points (cells dropped: a cloud's cells are vertices).
vtkSmartPointer<vtkPolyData> dropNonFinite(vtkPolyData* input, vtkIdType& dropped)
{
  const vtkIdType n = input->GetNumberOfPoints();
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
        throw RunError("cannot read " + quoted(path) + ": bad PLY header line '" + line + "'");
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
    throw RunError("cannot read " + quoted(path) + ": PLY header without end_header");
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
      throw RunError("cannot read " + quoted(path) + ": truncated ASCII PLY (" +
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
      throw RunError("cannot read " + quoted(path) + ": truncated PLY (the header announces " +
        counts + ": at least " + std::to_string(needed) + " bytes, the file has " +
        std::to_string(body) + ")");
    }
  }
}

template <class Reader>
vtkSmartPointer<vtkPolyData> runReader(Reader* reader, const std::string& path)
{
  watch(reader);
  clearErrors();
  reader->SetFileName(path.c_str());
  reader->Update();
  std::string error = lastError();
  if (error.empty())
  {
    // vtkPLY reports a truncated file only by generic warnings, and returns the points anyway.
    error = lastGenericWarning();
  }
  if (!error.empty())
  {
    throw RunError("cannot read " + quoted(path) + ": " + error);
  }
  if (reader->GetErrorCode() != vtkErrorCode::NoError)
  {
    throw RunError("cannot read " + quoted(path) + ": " +
      vtkErrorCode::GetStringFromErrorCode(reader->GetErrorCode()));
  }
  vtkPolyData* out = reader->GetOutput();
  if (!out)
  {
    throw RunError("cannot read " + quoted(path));
  }
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(out);
  return copy;
}

void writeXyz(vtkPolyData* data, const std::string& path)
{
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f)
  {
    throw RunError("cannot write " + quoted(path) + ": " + std::strerror(errno));
  }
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
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok)
  {
    throw RunError("cannot write " + quoted(path) + ": " + std::strerror(errno));
  }
}

void writeOff(vtkPolyData* data, const std::string& path)
{
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f)
  {
    throw RunError("cannot write " + quoted(path) + ": " + std::strerror(errno));
  }
  vtkCellArray* polys = data->GetPolys();
  std::fprintf(f, "OFF\n%lld %lld 0\n", static_cast<long long>(data->GetNumberOfPoints()),
    static_cast<long long>(polys->GetNumberOfCells()));
  double p[3];
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    data->GetPoint(i, p);
    std::fprintf(f, "%.9g %.9g %.9g\n", p[0], p[1], p[2]);
  }
  auto it = vtk::TakeSmartPointer(polys->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType npts;
    const vtkIdType* pts;
    it->GetCurrentCell(npts, pts);
    std::fprintf(f, "%lld", static_cast<long long>(npts));
    for (vtkIdType k = 0; k < npts; ++k)
    {
      std::fprintf(f, " %lld", static_cast<long long>(pts[k]));
    }
    std::fputc('\n', f);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok)
  {
    throw RunError("cannot write " + quoted(path) + ": " + std::strerror(errno));
  }
}

/// PLY writer (binary little-endian or ASCII): x y z (float, or double when the points are),
/// nx ny nz when the data has normals, red green blue from a 3-component unsigned char "RGB"
/// array, and the polygons (strips triangulated). vtkPLYWriter of VTK 9.1 drops normals.
void writePly(vtkPolyData* data, const std::string& path, bool ascii)
{
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f)
  {
    throw RunError("cannot write " + quoted(path) + ": " + std::strerror(errno));
  }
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
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok)
  {
    throw RunError("cannot write " + quoted(path) + ": " + std::strerror(errno));
  }
}

template <class Writer>
void runWriter(Writer* writer, vtkPolyData* data, const std::string& tmp, const std::string& path)
{
  watch(writer);
  clearErrors();
  writer->SetInputData(data);
  writer->SetFileName(tmp.c_str());
  const int ok = writer->Write();
  const std::string error = lastError();
  if (!ok || !error.empty() || writer->GetErrorCode() != vtkErrorCode::NoError)
  {
    std::string why = error;
    if (why.empty() && writer->GetErrorCode() != vtkErrorCode::NoError)
    {
      why = vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode());
    }
    throw RunError("cannot write " + quoted(path) + (why.empty() ? "" : ": " + why));
  }
}

const char* const writable[] = { ".ply", ".obj", ".vtp", ".vtk", ".off", ".xyz" };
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
  auto count = [&n](vtkCellArray* cells, bool strips) {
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
    throw RunError("input " + quoted(path) + " does not exist");
  }
  if (fs::is_directory(path, ec))
  {
    throw RunError("input " + quoted(path) + " is a directory");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
    {
      throw RunError("cannot open " + quoted(path) + ": " + std::strerror(errno));
    }
  }
  if (fs::file_size(path, ec) == 0)
  {
    throw RunError("input " + quoted(path) + " is empty");
  }
  const std::string ext = extensionOf(path);
  vtkSmartPointer<vtkPolyData> data;
  if (ext == ".ply")
  {
    vtkNew<vtkPLYReader> reader;
    if (!reader->CanReadFile(path.c_str()))
    {
      throw RunError("cannot read " + quoted(path) + ": not a PLY file");
    }
    checkPly(path);
    data = runReader(reader.Get(), path);
  }
  else if (ext == ".obj")
  {
    vtkNew<vtkOBJReader> reader;
    data = runReader(reader.Get(), path);
  }
  else if (ext == ".vtp")
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    if (!reader->CanReadFile(path.c_str()))
    {
      throw RunError("cannot read " + quoted(path) + ": not a VTK XML polydata (.vtp) file");
    }
    data = runReader(reader.Get(), path);
  }
  else if (ext == ".vtk")
  {
    vtkNew<vtkPolyDataReader> reader;
    reader->SetFileName(path.c_str());
    if (!reader->IsFilePolyData())
    {
      throw RunError("cannot read " + quoted(path) + ": not a legacy VTK polydata file");
    }
    data = runReader(reader.Get(), path);
  }
  else if (ext == ".off")
  {
    data = readOff(path);
  }
  else if (ext == ".xyz" || ext == ".txt" || ext == ".pts" || ext == ".asc")
  {
    data = readTextCloud(path);
  }
  else
  {
    throw RunError("unsupported input extension '" + ext + "' of " + quoted(path) +
      " (read: .ply .obj .off .vtp .vtk .xyz .txt .pts)");
  }
  if (!data || data->GetNumberOfPoints() == 0)
  {
    throw RunError("input " + quoted(path) + " has no points");
  }
  if (!hasSurface(data))
  {
    vtkIdType dropped = 0;
    data = dropNonFinite(data, dropped);
    if (dropped > 0)
    {
      if (data->GetNumberOfPoints() == 0)
      {
        throw RunError("input " + quoted(path) + " has no point with finite coordinates");
      }
      addWarning("dropped " + thousands(dropped) + " points with NaN/Inf coordinates from " +
        quoted(path));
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
        throw RunError("input mesh " + quoted(path) + ": point " + std::to_string(i) +
          " has NaN/Inf coordinates");
      }
    }
  }
  return data;
}

void checkOutputPath(const std::string& path, bool createDirectory)
{
  const std::string ext = extensionOf(path);
  if (std::find(std::begin(writable), std::end(writable), ext) == std::end(writable))
  {
    throw RunError("unsupported output extension '" + ext + "' of " + quoted(path) +
      " (write: .ply .obj .vtp .vtk .off .xyz)");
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
        throw RunError("cannot create directory " + quoted(dir.string()) + ": " + ec.message());
      }
    }
    else
    {
      throw RunError("output directory " + quoted(dir.string()) + " does not exist");
    }
  }
  if (fs::is_directory(path, ec))
  {
    throw RunError("output " + quoted(path) + " is a directory");
  }
}

void writePolyData(vtkPolyData* data, const std::string& path, bool ascii)
{
  checkOutputPath(path);
  const fs::path target(path);
  // Keeps the extension last: vtkPLYWriter appends ".ply" to names that do not end with it.
  const std::string tmp = (target.parent_path() /
    ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) + target.extension().string()))
                            .string();
  if (tmp.size() + 1 > sizeof(pendingTemporary))
  {
    throw RunError("output path too long: " + quoted(path));
  }
  std::strcpy(pendingTemporary, tmp.c_str());
  try
  {
    const std::string ext = extensionOf(path);
    if (ext == ".ply")
    {
      writePly(data, tmp, ascii);
    }
    else if (ext == ".obj")
    {
      vtkNew<vtkOBJWriter> writer;
      runWriter(writer.Get(), data, tmp, path);
    }
    else if (ext == ".vtp")
    {
      vtkNew<vtkXMLPolyDataWriter> writer;
      if (ascii)
      {
        writer->SetDataModeToAscii();
      }
      runWriter(writer.Get(), data, tmp, path);
    }
    else if (ext == ".vtk")
    {
      vtkNew<vtkPolyDataWriter> writer;
      if (ascii)
      {
        writer->SetFileTypeToASCII();
      }
      else
      {
        writer->SetFileTypeToBinary();
      }
      runWriter(writer.Get(), data, tmp, path);
    }
    else if (ext == ".off")
    {
      writeOff(data, tmp);
    }
    else
    {
      writeXyz(data, tmp);
    }
    std::error_code ec;
    if (!fs::exists(tmp, ec) || fs::file_size(tmp, ec) == 0)
    {
      throw RunError("cannot write " + quoted(path) + ": nothing was written");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
    {
      throw RunError("cannot rename the temporary file to " + quoted(path) + ": " +
        std::strerror(errno));
    }
    pendingTemporary[0] = '\0';
  }
  catch (...)
  {
    removePendingTemporary();
    throw;
  }
}

void removePendingTemporary()
{
  if (pendingTemporary[0])
  {
    unlink(pendingTemporary); // async-signal-safe
    pendingTemporary[0] = '\0';
  }
}
} // namespace umCli
