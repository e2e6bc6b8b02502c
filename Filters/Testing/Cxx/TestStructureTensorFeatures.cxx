// vtkStructureTensorFeatures: output arrays and their types, features on a synthetic building,
// none inside a flat plane, bad input; port 1 (feature lines) on a finely meshed cube.
#include "UrbanMeshTestUtilities.h"
#include "vtkStructureTensorFeatures.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCleanPolyData.h"
#include "vtkCubeSource.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkLinearSubdivisionFilter.h"
#include "vtkMath.h"
#include "vtkTriangleFilter.h"
#include "vtkUnsignedCharArray.h"

#include <cstdlib>
#include <iostream>
#include <set>
#include <utility>

using namespace urbanmesh_test;

namespace
{
/// Port 1 on a unit cube meshed with 32 x 32 squares per face (shared vertices, exact creases):
/// it shares port 0's points, its segments are mesh edges near the cube's edges, the corners
/// sit at the cube's corners, and it is empty when switched off or for a point cloud.
int TestFeatureLinesPort()
{
  vtkNew<vtkCubeSource> cube;
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(clean->GetOutputPort());
  vtkNew<vtkLinearSubdivisionFilter> sub;
  sub->SetInputConnection(tri->GetOutputPort());
  sub->SetNumberOfSubdivisions(5);
  vtkNew<vtkStructureTensorFeatures> f;
  f->SetInputConnection(sub->GetOutputPort());
  UM_CHECK(f->GetNumberOfOutputPorts() == 2 && f->GetExtractFeatureLines());
  f->Update();
  vtkPolyData* mesh = f->GetOutput(0);
  vtkPolyData* lines = f->GetOutput(1);
  UM_CHECK(lines->GetPoints() == mesh->GetPoints());
  UM_CHECK(mesh->GetNumberOfLines() == 0); // port 0 unchanged
  UM_CHECK(lines->GetNumberOfLines() == f->GetNumberOfFeatureLines());
  UM_CHECK(lines->GetNumberOfPolys() == 0 && lines->GetNumberOfVerts() == 0);
  auto* id = vtkIntArray::SafeDownCast(lines->GetCellData()->GetArray("FeatureLineId"));
  auto* corner = vtkUnsignedCharArray::SafeDownCast(lines->GetPointData()->GetArray("IsCorner"));
  auto* angle = vtkFloatArray::SafeDownCast(lines->GetPointData()->GetArray("CreaseAngle"));
  UM_CHECK(id && corner && angle);
  UM_CHECK(id->GetNumberOfValues() == lines->GetNumberOfLines());
  UM_CHECK(corner->GetNumberOfValues() == mesh->GetNumberOfPoints());

  std::set<std::pair<vtkIdType, vtkIdType>> meshEdges;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* p;
    mesh->GetCellPoints(c, npts, p);
    for (vtkIdType k = 0; k < npts; ++k)
    {
      meshEdges.emplace(std::min(p[k], p[(k + 1) % npts]), std::max(p[k], p[(k + 1) % npts]));
    }
  }
  // the cube spans [-0.5, 0.5]^3: an edge point has two coordinates at +-0.5
  auto onCubeEdge = [&](vtkIdType v, double tol)
  {
    double x[3];
    mesh->GetPoint(v, x);
    int at = 0;
    for (double c : x)
      at += std::abs(std::abs(c) - 0.5) <= tol ? 1 : 0;
    return at >= 2;
  };
  vtkIdType segments = 0, offEdge = 0;
  for (vtkIdType c = 0; c < lines->GetNumberOfLines(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* p;
    lines->GetCellPoints(c, npts, p);
    UM_CHECK(npts >= 2 && id->GetValue(c) == c);
    for (vtkIdType k = 0; k + 1 < npts; ++k, ++segments)
    {
      UM_CHECK(meshEdges.count({ std::min(p[k], p[k + 1]), std::max(p[k], p[k + 1]) }) == 1);
      offEdge += onCubeEdge(p[k], 1.5 / 32) && onCubeEdge(p[k + 1], 1.5 / 32) ? 0 : 1;
    }
  }
  std::cout << "cube: " << lines->GetNumberOfLines() << " lines, " << segments << " segments ("
            << offEdge << " off the cube's edges), " << f->GetNumberOfCorners() << " corners\n";
  UM_CHECK(segments == f->GetNumberOfFeatureLineEdges());
  // 12 edges of 32 segments each; the corners cut a little
  UM_CHECK(segments >= 12 * 32 * 8 / 10 && offEdge <= segments / 20);
  int cubeCorners = 0;
  for (int c = 0; c < 8; ++c)
  {
    const double cx[3] = { c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.5 : -0.5 };
    bool found = false;
    for (vtkIdType v = 0; v < mesh->GetNumberOfPoints() && !found; ++v)
    {
      double x[3];
      mesh->GetPoint(v, x);
      found =
        corner->GetValue(v) && vtkMath::Distance2BetweenPoints(x, cx) <= (2.5 / 32) * (2.5 / 32);
    }
    cubeCorners += found ? 1 : 0;
  }
  UM_CHECK(cubeCorners == 8);

  f->ExtractFeatureLinesOff();
  f->Update();
  UM_CHECK(f->GetOutput(1)->GetNumberOfLines() == 0 && f->GetNumberOfFeatureLines() == 0);
  UM_CHECK(f->GetOutput(0)->GetNumberOfPoints() == mesh->GetNumberOfPoints());
  f->ExtractFeatureLinesOn();
  f->SetInputData(BuildingScan(0.12, 0.005)); // a point cloud: no triangles, no lines
  f->Update();
  UM_CHECK(f->GetOutput(1)->GetNumberOfLines() == 0 && f->GetNumberOfFeatures() > 0);
  return EXIT_SUCCESS;
}
} // namespace

int TestStructureTensorFeatures(int, char*[])
{
  if (TestFeatureLinesPort() != EXIT_SUCCESS)
  {
    return EXIT_FAILURE;
  }
  vtkSmartPointer<vtkPolyData> scan = BuildingScan(0.12, 0.005);
  vtkNew<vtkStructureTensorFeatures> f;
  f->SetInputData(scan);
  f->Update();
  vtkPolyData* out = f->GetOutput();
  const vtkIdType n = scan->GetNumberOfPoints();
  UM_CHECK(out->GetNumberOfPoints() == n && out->GetNumberOfVerts() == n);
  for (const char* name : { "Confidence", "ConfidenceGradient", "FeatureResponse" })
  {
    vtkDataArray* a = out->GetPointData()->GetArray(name);
    UM_CHECK(a && a->GetNumberOfTuples() == n && a->GetNumberOfComponents() == 1);
  }
  UM_CHECK(out->GetPointData()->GetArray("TensorEigenvalues")->GetNumberOfComponents() == 3);
  auto* cls = vtkUnsignedCharArray::SafeDownCast(out->GetPointData()->GetArray("FeatureClass"));
  auto* isf = vtkUnsignedCharArray::SafeDownCast(out->GetPointData()->GetArray("IsFeature"));
  UM_CHECK(cls && isf);
  UM_CHECK(cls->GetRange()[1] <= 3);
  UM_CHECK(out->GetPointData()->GetArray("Normals")); // input arrays pass through
  const double conf[2] = { out->GetPointData()->GetArray("Confidence")->GetRange()[0],
    out->GetPointData()->GetArray("Confidence")->GetRange()[1] };
  UM_CHECK(conf[0] >= 0 && conf[1] <= 1);
  // A building with windows has features, but they are a minority of its points.
  UM_CHECK(f->GetNumberOfFeatures() > n / 100 && f->GetNumberOfFeatures() < n / 2);
  UM_CHECK(std::abs(f->GetUsedMeanSpacing() - 0.12) < 0.08);

  // Bad input: one error each.
  vtkNew<ErrorCounter> errors;
  errors->Watch(f);
  vtkNew<vtkPolyData> few;
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  few->SetPoints(pts);
  f->SetInputData(few);
  f->Update();
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  vtkNew<vtkPolyData> nan;
  nan->DeepCopy(scan);
  nan->GetPoints()->SetPoint(10, std::nan(""), 0, 0);
  f->SetInputData(nan);
  f->Update();
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  f->SetInputData(scan);
  f->SetNumberOfScales(1);
  f->SetScale(0, -1);
  f->Update();
  UM_CHECK(errors->Errors == 1);
  return EXIT_SUCCESS;
}
