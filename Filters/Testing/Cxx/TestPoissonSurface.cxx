// vtkPoissonSurface: a sphere from exact and from estimated normals (closed, near the sphere),
// trimming of an airborne-like half scan, bad input; with the default normal repair and
// orientation: a closed sphere, a building with an eave and a balcony (surfaces facing down) and
// a terrestrial facade scan must come out within stated errors (issue 20).
#include "../../Core/Poisson/Testing/umOrientationScenes.h" // the scenes of the core tests
#include "UrbanMeshTestUtilities.h"
#include "vtkPoissonSurface.h"

#include "vtkDataArray.h"
#include "vtkGenericCell.h"
#include "vtkStaticCellLocator.h"

#include <cstdlib>

using namespace urbanmesh_test;

namespace
{
// The scene as a point cloud: double points, float "Normals".
vtkSmartPointer<vtkPolyData> SceneCloud(const umscene::Scene& scene)
{
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  for (std::size_t i = 0; i < scene.points.size(); ++i)
  {
    pts->InsertNextPoint(scene.points[i].data());
    normals->InsertNextTuple(scene.normals[i].data());
  }
  out->SetPoints(pts);
  out->GetPointData()->SetNormals(normals);
  return out;
}

// Fibonacci points on the sphere of radius r, with outward normals; `upperOnly` keeps z > 0.
vtkSmartPointer<vtkPolyData> SpherePoints(int n, double r, bool upperOnly)
{
  umscene::Scene sphere;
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
    const umscene::P3 p = { rho * std::cos(a), rho * std::sin(a), z };
    sphere.points.push_back({ r * p[0], r * p[1], r * p[2] });
    sphere.normals.push_back(p);
  }
  return SceneCloud(sphere);
}

// mean |radius - r| of the vertices, and how many are more than 5% off
double MeanRadialError(vtkPolyData* mesh, double r, vtkIdType& bad)
{
  double sum = 0;
  bad = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
  {
    double p[3];
    mesh->GetPoint(i, p);
    const double e = std::abs(std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - r);
    sum += e;
    bad += e > 0.05 * r;
  }
  return mesh->GetNumberOfPoints() ? sum / mesh->GetNumberOfPoints() : 1e300;
}

// mean distance of the cloud's points to the surface
double MeanSampleToSurface(vtkPolyData* cloud, vtkPolyData* mesh)
{
  vtkNew<vtkStaticCellLocator> loc;
  loc->SetDataSet(mesh);
  loc->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  double sum = 0;
  for (vtkIdType i = 0; i < cloud->GetNumberOfPoints(); ++i)
  {
    double p[3], c[3], d2;
    vtkIdType cid;
    int sub;
    cloud->GetPoint(i, p);
    loc->FindClosestPoint(p, c, cell, cid, sub, d2);
    sum += std::sqrt(d2);
  }
  return sum / cloud->GetNumberOfPoints();
}

vtkIdType CountAbove(vtkDataArray* a, double limit)
{
  vtkIdType n = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    n += a->GetTuple1(i) > limit;
  }
  return n;
}

// Defaults everywhere except Depth (and the viewpoint / trimming where said): what a user gets.
int TestDefaultOrientation()
{
  int failures = 0;
  auto check = [&](bool ok, const char* what)
  {
    if (!ok)
    {
      std::cerr << "FAILED: " << what << std::endl;
      ++failures;
    }
  };
  // A closed unit sphere, 40,000 exact outward normals, depth 7. The old default (Up) flipped
  // the lower half: mean radial error 0.011, 5,176 of 71,994 vertices > 5% off.
  vtkSmartPointer<vtkPolyData> sphere = SpherePoints(40000, 1.0, false);
  for (bool given : { true, false })
  {
    vtkNew<vtkPoissonSurface> p;
    p->SetInputData(sphere);
    p->SetDepth(7);
    p->SetUseInputNormals(given);
    p->Update();
    vtkIdType bad;
    const double mean = MeanRadialError(p->GetOutput(), 1.0, bad);
    std::cout << "defaults, sphere, " << (given ? "given" : "estimated")
              << " normals: mean radial error " << mean << ", " << bad << " of "
              << p->GetOutput()->GetNumberOfPoints() << " vertices > 5% off" << std::endl;
    check(mean < 0.001 && bad == 0, "sphere within 0.001 mean radial error, no vertex 5% off");
  }

  // A building with eaves and a balcony (closed, 0.1 m spacing), depth 8: every vertex within
  // one spacing of a sample (the old default: 17% of the vertices farther, blobs under the eaves).
  vtkSmartPointer<vtkPolyData> building = SceneCloud(umscene::eaveBalconyBuilding(0.1));
  for (bool given : { true, false })
  {
    vtkNew<vtkPoissonSurface> p;
    p->SetInputData(building);
    p->SetDepth(8);
    p->SetUseInputNormals(given);
    p->Update();
    vtkPolyData* out = p->GetOutput();
    const vtkIdType far = CountAbove(out->GetPointData()->GetArray("SampleDistance"), 0.1);
    const double mean = MeanSampleToSurface(building, out);
    std::cout << "defaults, eave+balcony building, " << (given ? "given" : "estimated")
              << " normals: " << far << " of " << out->GetNumberOfPoints()
              << " vertices > 0.1 from every sample, samples to surface " << mean << std::endl;
    check(out->GetNumberOfPoints() > 0 && far <= out->GetNumberOfPoints() / 1000 && mean < 0.005,
      "building: <= 0.1% of the vertices off the samples, mean sample distance < 0.005");
  }

  // A terrestrial facade scan with recessed windows (0.05 m spacing), depth 8, trimmed at 3
  // spacings: planar error of the kept surface (old default: mean 0.0128, 11.9% > 0.05).
  const umscene::P3 vp = umscene::facadeViewpoint();
  vtkSmartPointer<vtkPolyData> facade = SceneCloud(umscene::facadeScan(0.05, vp));
  for (bool given : { true, false })
  {
    vtkNew<vtkPoissonSurface> p;
    p->SetInputData(facade);
    p->SetDepth(8);
    p->SetTrimDistance(0.15);
    p->SetUseInputNormals(given);
    if (!given)
    {
      p->SetViewpoint(vp[0], vp[1], vp[2]);
      p->UseViewpointOn();
    }
    p->Update();
    vtkPolyData* out = p->GetOutput();
    double sum = 0;
    vtkIdType off = 0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      umscene::P3 x;
      out->GetPoint(i, x.data());
      const double d = umscene::facadeDistance(x);
      sum += d;
      off += d > 0.05;
    }
    const vtkIdType nv = out->GetNumberOfPoints();
    const double mean = nv ? sum / nv : 1e300;
    std::cout << "defaults, facade scan, "
              << (given ? "given normals" : "estimated normals, viewpoint")
              << ": planar error mean " << mean << ", " << off << " of " << nv << " vertices > 0.05"
              << std::endl;
    check(nv > 10000 && mean < 0.008 && off < 0.07 * nv,
      "facade: planar error mean < 0.008, < 7% of the vertices > 0.05");
  }
  return failures;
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
  vtkPolyData* sphere6000 = cloud;
  vtkNew<vtkPoissonSurface> p;
  p->SetInputData(cloud);
  p->SetDepth(6);
  p->Update(); // default repair: the exact normals are kept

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
  std::cout << "half sphere: " << untrimmed << " faces untrimmed, " << trimmed
            << " trimmed, lowest z " << lowest << std::endl;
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

  // Bad normals: all zero (estimated instead), NaN, too few points; one error or a result.
  errors->Reset();
  vtkSmartPointer<vtkPolyData> zero = SpherePoints(2000, r, false);
  vtkDataArray* zn = zero->GetPointData()->GetNormals();
  for (vtkIdType i = 0; i < zn->GetNumberOfTuples(); ++i)
  {
    zn->SetTuple3(i, (i % 7) ? 0.0 : std::nan(""), 0.0, 0.0);
  }
  p->SetInputData(zero);
  p->SetTrimDistance(0);
  p->Update();
  std::cout << "zero/NaN normals: " << p->GetOutput()->GetNumberOfPolys()
            << " faces, max radial error " << MaxRadialError(p->GetOutput(), r) << std::endl;
  UM_CHECK(errors->Errors == 0 && MaxRadialError(p->GetOutput(), r) < 0.05 * r);
  vtkSmartPointer<vtkPolyData> three = SpherePoints(3, r, false);
  p->SetInputData(three);
  p->Update();
  UM_CHECK(errors->Errors == 1 && p->GetOutput()->GetNumberOfPoints() == 0);
  errors->Reset();
  for (int count : { 1, 2, 50 }) // too few points; 50 coincident points
  {
    vtkSmartPointer<vtkPolyData> same = SpherePoints(count, r, false);
    for (vtkIdType i = 0; i < same->GetNumberOfPoints(); ++i)
    {
      same->GetPoints()->SetPoint(i, 1, 2, 3);
    }
    p->SetInputData(same);
    p->Update();
    UM_CHECK(errors->Errors == 1 && p->GetOutput()->GetNumberOfPoints() == 0);
    errors->Reset();
  }
  p->UseViewpointOn();
  p->SetViewpoint(std::nan(""), 0, 0);
  p->SetInputData(sphere6000);
  p->Update();
  UM_CHECK(errors->Errors == 1);

  UM_CHECK(TestDefaultOrientation() == 0);
  return EXIT_SUCCESS;
}
