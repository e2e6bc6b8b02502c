// vtkPoissonSurface: a sphere from exact and from estimated normals (closed, near the sphere),
// trimming of an airborne-like half scan, bad input.
#include "UrbanMeshTestUtilities.h"
#include "vtkPoissonSurface.h"

#include "vtkDataArray.h"

#include <cstdlib>

using namespace urbanmesh_test;

namespace
{
// Fibonacci points on the sphere of radius r, with outward normals; `upperOnly` keeps z > 0.
vtkSmartPointer<vtkPolyData> SpherePoints(int n, double r, bool upperOnly)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i)
  {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    if (upperOnly && z <= 0)
    {
      continue;
    }
    const double rho = std::sqrt(1 - z * z);
    const double a = golden * i;
    const double p[3] = { rho * std::cos(a), rho * std::sin(a), z };
    pts->InsertNextPoint(r * p[0], r * p[1], r * p[2]);
    normals->InsertNextTuple(p);
  }
  out->SetPoints(pts);
  out->GetPointData()->SetNormals(normals);
  return out;
}

double MaxRadialError(vtkPolyData* mesh, double r)
{
  double worst = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3];
    mesh->GetPoint(i, p);
    worst = std::max(worst, std::abs(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - r));
  }
  return worst;
}
}

int TestPoissonSurface(int, char*[])
{
  const double r = 2.0;
  vtkSmartPointer<vtkPolyData> cloud = SpherePoints(6000, r, false);
  vtkNew<vtkPoissonSurface> p;
  p->SetInputData(cloud);
  p->SetDepth(6);
  p->RepairNormalsOff(); // the default Up rule is for airborne scans: it would flip the lower half
  p->Update();
  vtkPolyData* out = p->GetOutput();
  vtkIdType nonManifold, boundary;
  EdgeCounts(out, nonManifold, boundary);
  std::cout << "sphere, input normals: " << out->GetNumberOfPolys() << " faces, max radial error "
            << MaxRadialError(out, r) << std::endl;
  UM_CHECK(out->GetNumberOfPolys() > 1000 && nonManifold == 0 && boundary == 0);
  UM_CHECK(MaxRadialError(out, r) < 0.05 * r);
  UM_CHECK(out->GetPointData()->GetArray("SampleDistance"));

  // Estimated normals, consistently propagated.
  p->UseInputNormalsOff();
  p->SetNormalOrientationToPropagate();
  p->Update();
  EdgeCounts(p->GetOutput(), nonManifold, boundary);
  std::cout << "sphere, estimated normals: max radial error " << MaxRadialError(p->GetOutput(), r)
            << std::endl;
  UM_CHECK(nonManifold == 0 && boundary == 0 && MaxRadialError(p->GetOutput(), r) < 0.05 * r);

  // The upper half only (an "airborne" view): trimming removes the invented lower part.
  p->UseInputNormalsOn();
  p->RepairNormalsOn();
  p->SetInputData(SpherePoints(6000, r, true));
  p->Update();
  const vtkIdType untrimmed = p->GetOutput()->GetNumberOfPolys();
  p->SetTrimDistance(0.1 * r);
  p->Update();
  const vtkIdType trimmed = p->GetOutput()->GetNumberOfPolys();
  double lowest = 0;
  for (vtkIdType i = 0; i < p->GetOutput()->GetNumberOfPoints(); ++i)
  {
    lowest = std::min(lowest, p->GetOutput()->GetPoint(i)[2]);
  }
  std::cout << "half sphere: " << untrimmed << " faces untrimmed, " << trimmed << " trimmed, lowest z "
            << lowest << std::endl;
  UM_CHECK(trimmed < untrimmed && lowest > -0.3 * r);
  // Every kept vertex is backed by samples (the trim rule removes faces with a far vertex).
  UM_CHECK(p->GetOutput()->GetPointData()->GetArray("SampleDistance")->GetRange()[1] <= 0.1 * r);

  // Bad input: one error each.
  vtkNew<ErrorCounter> errors;
  errors->Watch(p);
  vtkNew<vtkPolyData> empty;
  p->SetInputData(empty);
  p->Update();
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  vtkSmartPointer<vtkPolyData> nan = SpherePoints(500, r, false);
  nan->GetPoints()->SetPoint(5, std::nan(""), 0, 0);
  p->SetInputData(nan);
  p->Update();
  UM_CHECK(errors->Errors == 1);
  return EXIT_SUCCESS;
}
