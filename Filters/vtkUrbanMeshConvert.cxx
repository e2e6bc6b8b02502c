#include "vtkUrbanMeshConvert.h"

#include "umParallel.h"
#include "umScratchVector.h"

#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTriangleFilter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace vtkUrbanMeshConvert
{
namespace
{
// Items a chunk of the parallel copies (a fixed size: the chunks, hence the first bad index
// reported, do not depend on the thread count).
constexpr std::size_t kGrain = 65536;
}

bool ToPoints(vtkPointSet* input, std::vector<um::Vec3>& points, std::string& error, int threads)
{
  points.clear();
  vtkPoints* pts = input ? input->GetPoints() : nullptr;
  const vtkIdType n = pts ? pts->GetNumberOfPoints() : 0;
  if (n == 0)
  {
    error = "the input has no points";
    return false;
  }
  um::reserveHuge(points, static_cast<std::size_t>(n));
  points.resize(static_cast<std::size_t>(n));
  // Float and double coordinates are read straight from their buffer (no virtual call a point),
  // copied and checked in one pass, in parallel chunks: this conversion is part of every
  // filter's run time, and most of its cost is the first touch of the copy's pages.
  // firstBad: the lowest index of a NaN or infinite point of each chunk (n: none).
  std::vector<vtkIdType> firstBad(um::chunkCount(static_cast<std::size_t>(n), kGrain), n);
  auto copy = [&](const auto* xyz)
  {
    um::parallelChunks(
      static_cast<std::size_t>(n), kGrain,
      [&](std::size_t chunk, std::size_t b, std::size_t e)
      {
        for (std::size_t i = b; i < e; ++i)
        {
          points[i] = um::Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
          if (!points[i].allFinite() && firstBad[chunk] == n)
          {
            firstBad[chunk] = static_cast<vtkIdType>(i);
          }
        }
      },
      threads);
  };
  vtkDataArray* data = pts->GetData();
  if (auto* f = vtkFloatArray::SafeDownCast(data))
  {
    copy(f->GetPointer(0));
  }
  else if (auto* d = vtkDoubleArray::SafeDownCast(data))
  {
    copy(d->GetPointer(0));
  }
  else
  {
    for (vtkIdType i = 0; i < n; ++i)
    {
      double p[3];
      pts->GetPoint(i, p);
      points[i] = um::Vec3(p[0], p[1], p[2]);
      if (!points[i].allFinite() && firstBad[0] == n)
      {
        firstBad[0] = i;
      }
    }
  }
  const vtkIdType bad = *std::min_element(firstBad.begin(), firstBad.end());
  if (bad < n)
  {
    error = "point " + std::to_string(bad) + " has a NaN or infinite coordinate";
    points.clear();
    return false;
  }
  return true;
}

namespace
{
bool OnlyTriangles(vtkPolyData* input)
{
  if (input->GetNumberOfStrips() > 0)
  {
    return false;
  }
  vtkCellArray* polys = input->GetPolys();
  return polys->GetNumberOfCells() == 0 ||
    polys->GetNumberOfConnectivityIds() == 3 * polys->GetNumberOfCells();
}
}

bool ToTriangleMesh(vtkPolyData* input, um::TriangleMesh& mesh, std::string& error, int threads)
{
  mesh = um::TriangleMesh();
  if (!input)
  {
    error = "no input";
    return false;
  }
  if (!ToPoints(input, mesh.points, error, threads))
  {
    return false;
  }
  vtkSmartPointer<vtkPolyData> tris = input;
  if (!OnlyTriangles(input))
  {
    vtkNew<vtkPolyData> surface;
    surface->SetPoints(input->GetPoints());
    surface->SetPolys(input->GetPolys());
    surface->SetStrips(input->GetStrips());
    vtkNew<vtkTriangleFilter> triangulate;
    triangulate->SetInputData(surface);
    triangulate->PassVertsOff();
    triangulate->PassLinesOff();
    triangulate->Update();
    tris = triangulate->GetOutput();
  }
  vtkCellArray* polys = tris->GetPolys();
  if (!polys || polys->GetNumberOfCells() == 0)
  {
    error = "the input has no polygons (a surface mesh is needed)";
    return false;
  }
  if (polys->GetNumberOfConnectivityIds() != 3 * polys->GetNumberOfCells())
  {
    error = "the input's polygons could not be triangulated";
    return false;
  }
  const vtkIdType nPoints = input->GetNumberOfPoints();
  if (nPoints > std::numeric_limits<std::int32_t>::max())
  {
    error = "more than 2^31 points are not supported";
    return false;
  }
  // Only triangles: the connectivity array is the flat list of their corners.
  const std::size_t nTri = static_cast<std::size_t>(polys->GetNumberOfCells());
  um::reserveHuge(mesh.triangles, nTri);
  mesh.triangles.resize(nTri);
  std::vector<char> inRange(um::chunkCount(nTri, kGrain), 1); // per chunk
  auto copy = [&](const auto* ids)
  {
    um::parallelChunks(
      nTri, kGrain,
      [&](std::size_t chunk, std::size_t b, std::size_t e)
      {
        bool ok = true;
        for (std::size_t i = b; i < e; ++i)
        {
          for (int k = 0; k < 3; ++k)
          {
            const auto id = ids[3 * i + k];
            ok = ok && id >= 0 && id < nPoints;
            mesh.triangles[i][k] = static_cast<std::int32_t>(id);
          }
        }
        inRange[chunk] = ok;
      },
      threads);
  };
  if (polys->IsStorage64Bit())
  {
    copy(polys->GetConnectivityArray64()->GetPointer(0));
  }
  else
  {
    copy(polys->GetConnectivityArray32()->GetPointer(0));
  }
  if (std::find(inRange.begin(), inRange.end(), 0) != inRange.end())
  {
    error = "a polygon refers to a point that does not exist";
    mesh = um::TriangleMesh();
    return false;
  }
  return true;
}

vtkSmartPointer<vtkPoints> NewPoints(const std::vector<um::Vec3>& points, int dataType)
{
  auto out = vtkSmartPointer<vtkPoints>::New();
  out->SetDataType(dataType == VTK_DOUBLE ? VTK_DOUBLE : VTK_FLOAT);
  out->SetNumberOfPoints(static_cast<vtkIdType>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    out->SetPoint(static_cast<vtkIdType>(i), points[i].data());
  }
  return out;
}

vtkSmartPointer<vtkPolyData> NewPolyData(const um::TriangleMesh& mesh, int dataType)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->SetPoints(NewPoints(mesh.points, dataType));
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> conn;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(mesh.triangles.size() + 1));
  conn->SetNumberOfValues(static_cast<vtkIdType>(3 * mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
  {
    offsets->SetValue(static_cast<vtkIdType>(i), static_cast<vtkIdType>(3 * i));
    for (int k = 0; k < 3; ++k)
    {
      conn->SetValue(static_cast<vtkIdType>(3 * i + k), mesh.triangles[i][k]);
    }
  }
  offsets->SetValue(static_cast<vtkIdType>(mesh.triangles.size()),
    static_cast<vtkIdType>(3 * mesh.triangles.size()));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, conn);
  out->SetPolys(polys);
  return out;
}

int PointDataType(vtkPointSet* input)
{
  return input && input->GetPoints() ? input->GetPoints()->GetDataType() : VTK_FLOAT;
}

um::ProgressCallback Progress(vtkAlgorithm* algorithm, double begin, double end)
{
  const std::thread::id owner = std::this_thread::get_id();
  return [algorithm, begin, end, owner](double f)
  {
    if (std::this_thread::get_id() == owner)
    {
      algorithm->UpdateProgress(begin + f * (end - begin));
    }
    return !algorithm->GetAbortExecute();
  };
}

std::vector<std::uint8_t> ToMask(vtkDataArray* array)
{
  std::vector<std::uint8_t> mask;
  if (!array)
  {
    return mask;
  }
  const vtkIdType n = array->GetNumberOfTuples();
  mask.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double v = array->GetComponent(i, 0);
    mask[i] = (v != 0.0 && !std::isnan(v)) ? 1 : 0;
  }
  return mask;
}
}
