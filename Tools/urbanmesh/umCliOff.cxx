// ASCII OFF: reader (OFF, COFF, NOFF, CNOFF headers; extra per-vertex and per-face values such
// as colours are ignored) and writer (vertices and polygons).
#include "umCliAtomicWrite.h"
#include "umCliFormats.h"
#include "umCliOptions.h"
#include "umCliTextTokens.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkNew.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace umCli
{
vtkSmartPointer<vtkPolyData> readOff(const std::string& path)
{
  LineReader reader(path);
  if (!reader.ok())
  {
    throw RunError("cannot open " + inQuotes(path) + ": " + std::strerror(errno));
  }
  auto fail = [&](const std::string& what) {
    throw RunError(inQuotes(path) + " line " + std::to_string(reader.lineNumber()) + ": " + what);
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
    if (keyword.find_first_not_of("STCNOF") != std::string::npos ||
      keyword.find('4') != std::string::npos)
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
    throw RunError(inQuotes(path) + " is empty");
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
      throw RunError(inQuotes(path) + ": ends after " + std::to_string(i) + " of " +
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
      throw RunError(inQuotes(path) + ": ends after " + std::to_string(f) + " of " +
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

void writeOff(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool)
{
  OutputFile out(file, shownPath, "w");
  std::FILE* f = out.get();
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
  out.close();
}
} // namespace umCli
