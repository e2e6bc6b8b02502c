// vtkFeaturePreservingDecimate in a VTK pipeline: exact cube corners, closed manifold output,
// point data carried, thread-count independence, feature protection, virtual pairs and bad
// input.
#include "UrbanMeshTestUtilities.h"
#include "vtkFeaturePreservingDecimate.h"
#include "vtkHausdorffCompare.h"

#include "vtkAppendPolyData.h"
#include "vtkCellArray.h"
#include "vtkCubeSource.h"
#include "vtkLinearSubdivisionFilter.h"
#include "vtkPolyDataConnectivityFilter.h"
#include "vtkTriangleFilter.h"
#include "vtkUnsignedCharArray.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

using namespace urbanmesh_test;

namespace
{
vtkSmartPointer<vtkPolyData> SubdividedCube(int levels)
{
  vtkNew<vtkCubeSource> cube;
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkCleanPolyData> clean; // the cube source repeats corners per face
  clean->SetInputConnection(tri->GetOutputPort());
  clean->PointMergingOn();
  vtkNew<vtkLinearSubdivisionFilter> sub;
  sub->SetInputConnection(clean->GetOutputPort());
  sub->SetNumberOfSubdivisions(levels);
  sub->Update();
  vtkSmartPointer<vtkPolyData> out = sub->GetOutput();
  out->GetPointData()->Initialize();
  return out;
}

// Two unit cubes (triangulated, subdivided twice: spacing 0.25), the second shifted by 1 + gap
// along x: two closed parts whose facing sides are `gap` apart.
vtkSmartPointer<vtkPolyData> TwoCubes(double gap)
{
  vtkSmartPointer<vtkPolyData> a = SubdividedCube(2);
  vtkNew<vtkPolyData> b;
  b->DeepCopy(a);
  for (vtkIdType i = 0; i < b->GetNumberOfPoints(); ++i)
  {
    double p[3];
    b->GetPoint(i, p);
    b->GetPoints()->SetPoint(i, p[0] + 1 + gap, p[1], p[2]);
  }
  vtkNew<vtkAppendPolyData> append;
  append->AddInputData(a);
  append->AddInputData(b);
  append->Update();
  return append->GetOutput();
}

int Regions(vtkPolyData* mesh)
{
  vtkNew<vtkPolyDataConnectivityFilter> c;
  c->SetInputData(mesh);
  c->SetExtractionModeToAllRegions();
  c->Update();
  return c->GetNumberOfExtractedRegions();
}

// The unit cube (centre 0) decimated to its 12 triangles on its 8 corners, exactly in place.
bool IsCornerCube(vtkPolyData* out)
{
  if (out->GetNumberOfPolys() != 12 || out->GetNumberOfPoints() != 8)
  {
    return false;
  }
  for (vtkIdType i = 0; i < 8; ++i)
  {
    double p[3];
    out->GetPoint(i, p);
    for (double c : p)
    {
      if (!(std::abs(std::abs(c) - 0.5) < 1e-9))
      {
        return false;
      }
    }
  }
  return true;
}
}

double SignedVolume(vtkPolyData* mesh)
{
  double v = 0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    mesh->GetCellPoints(c, n, ids);
    if (n != 3)
    {
      continue;
    }
    double a[3], b[3], d[3];
    mesh->GetPoint(ids[0], a);
    mesh->GetPoint(ids[1], b);
    mesh->GetPoint(ids[2], d);
    v += (a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0]) +
           a[2] * (b[0] * d[1] - b[1] * d[0])) /
      6.0;
  }
  return v;
}

int TestFeaturePreservingDecimate(int, char*[])
{
  // CostFunction: both Lindstrom-Turk modes reach the target on a sphere and keep its volume
  // (LT's volume-preserving placement); the value is clamped and printed.
  {
    vtkSmartPointer<vtkPolyData> sphere = ElevatedSphere(64);
    const double v0 = SignedVolume(sphere);
    for (int mode : { vtkFeaturePreservingDecimate::LINDSTROM_TURK,
           vtkFeaturePreservingDecimate::LINDSTROM_TURK_LAZY })
    {
      vtkNew<vtkFeaturePreservingDecimate> d;
      d->SetInputData(sphere);
      d->SetFeaturePenaltyToNone();
      d->SetCostFunction(mode);
      d->SetTargetReduction(0.9);
      d->Update();
      vtkPolyData* out = d->GetOutput();
      UM_CHECK(out->GetNumberOfPolys() <= sphere->GetNumberOfPolys() / 10 + 1);
      UM_CHECK(std::abs(SignedVolume(out) - v0) < 0.005 * std::abs(v0));
    }
    vtkNew<vtkFeaturePreservingDecimate> d;
    UM_CHECK(d->GetCostFunction() == vtkFeaturePreservingDecimate::LINDSTROM_TURK_LAZY);
    d->SetCostFunction(-3);
    UM_CHECK(d->GetCostFunction() == vtkFeaturePreservingDecimate::GARLAND_HECKBERT);
    d->SetCostFunction(7);
    UM_CHECK(d->GetCostFunction() == vtkFeaturePreservingDecimate::LINDSTROM_TURK_LAZY);
    d->SetCostFunctionToLindstromTurk();
    std::ostringstream os;
    d->Print(os);
    UM_CHECK(os.str().find("CostFunction: LindstromTurk") != std::string::npos);
  }

  // A subdivided cube goes down to its 8 corners and 12 triangles, exactly in place.
  {
    vtkNew<vtkFeaturePreservingDecimate> d;
    d->SetInputData(SubdividedCube(3));
    d->SetFeaturePenaltyToNone();
    d->SetTargetNumberOfFaces(12);
    d->Update();
    UM_CHECK(IsCornerCube(d->GetOutput()));
  }

  // LINES: the cube's 12 edges as feature lines, from the mask (every vertex a feature, dihedral
  // 90 > 30 degrees) or from a FeatureLines input holding the same edges; both find the 96 edge
  // segments and the 8 corners, and the cube still goes down to its 12 triangles, exactly.
  {
    vtkSmartPointer<vtkPolyData> cube = SubdividedCube(3);
    vtkNew<vtkUnsignedCharArray> all;
    all->SetName("IsFeature");
    all->SetNumberOfTuples(cube->GetNumberOfPoints());
    all->Fill(1);
    cube->GetPointData()->AddArray(all);
    vtkNew<vtkPolyData> lines;
    lines->SetPoints(cube->GetPoints());
    vtkNew<vtkCellArray> segs;
    const auto onEdge = [&](vtkIdType a, vtkIdType b)
    {
      double pa[3], pb[3];
      cube->GetPoint(a, pa);
      cube->GetPoint(b, pb);
      int same = 0;
      for (int k = 0; k < 3; ++k)
      {
        same += std::abs(std::abs(pa[k]) - 0.5) < 1e-12 && pa[k] == pb[k];
      }
      return same >= 2;
    };
    for (vtkIdType c = 0; c < cube->GetNumberOfCells(); ++c)
    {
      vtkIdType n;
      const vtkIdType* ids;
      cube->GetCellPoints(c, n, ids);
      for (vtkIdType k = 0; k < n; ++k)
      {
        const vtkIdType a = ids[k], b = ids[(k + 1) % n];
        if (a < b && onEdge(a, b))
        {
          const vtkIdType seg[2] = { a, b };
          segs->InsertNextCell(2, seg);
        }
      }
    }
    lines->SetLines(segs);
    for (int withLines = 0; withLines < 2; ++withLines)
    {
      vtkNew<vtkFeaturePreservingDecimate> d;
      d->SetInputData(cube);
      if (withLines)
      {
        d->SetFeatureLinesData(lines);
      }
      d->SetFeaturePenaltyToLines();
      d->SetTargetNumberOfFaces(12);
      d->Update();
      UM_CHECK(d->GetNumberOfFeatureEdges() == 96);
      UM_CHECK(d->GetNumberOfLineCorners() == 8);
      UM_CHECK(IsCornerCube(d->GetOutput()));
    }
    // The defaults (LINES, Lindstrom-Turk lazy, free line ends) on the cube without IsFeature:
    // no error, no lines (the plain cost), and still the 12 triangles on the corners. A named
    // mask that is missing stays an error.
    {
      vtkSmartPointer<vtkPolyData> bare = SubdividedCube(3);
      vtkNew<vtkFeaturePreservingDecimate> d;
      vtkNew<ErrorCounter> missing;
      missing->Watch(d);
      d->SetInputData(bare);
      d->SetTargetNumberOfFaces(12);
      d->Update();
      UM_CHECK(missing->Errors == 0);
      UM_CHECK(d->GetFeaturePenalty() == vtkFeaturePreservingDecimate::LINES);
      UM_CHECK(d->GetNumberOfFeatureEdges() == 0);
      UM_CHECK(IsCornerCube(d->GetOutput()));
      d->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "NoSuchArray");
      d->Update();
      UM_CHECK(missing->Errors == 1);
    }
    // A sphere has no crease: with the defaults and no IsFeature nothing breaks, no line is
    // found, the target is reached and the surface stays closed.
    {
      vtkSmartPointer<vtkPolyData> round = ElevatedSphere(48);
      vtkNew<ErrorCounter> none;
      vtkNew<vtkFeaturePreservingDecimate> d;
      none->Watch(d);
      d->SetInputData(round);
      d->Update();
      UM_CHECK(none->Errors == 0);
      UM_CHECK(d->GetNumberOfFeatureEdges() == 0);
      UM_CHECK(std::abs(d->GetOutput()->GetNumberOfPolys() - round->GetNumberOfPolys() / 10) <= 2);
      vtkIdType nonManifold, boundary;
      EdgeCounts(d->GetOutput(), nonManifold, boundary);
      UM_CHECK(nonManifold == 0 && boundary == 0);
    }
    // Lines whose point ids do not index the mesh are refused.
    vtkNew<ErrorCounter> errors;
    vtkNew<vtkPolyData> bad;
    bad->SetPoints(cube->GetPoints());
    vtkNew<vtkCellArray> badSegs;
    const vtkIdType far[2] = { 0, cube->GetNumberOfPoints() + 5 };
    badSegs->InsertNextCell(2, far);
    bad->SetLines(badSegs);
    vtkNew<vtkFeaturePreservingDecimate> d;
    errors->Watch(d);
    d->SetInputData(cube);
    d->SetFeatureLinesData(bad);
    d->SetFeaturePenaltyToLines();
    d->Update();
    UM_CHECK(errors->Errors == 1);
  }

  // Nothing collapsible, every vertex locked by the locked array or, with LOCK, by the feature
  // mask: the mesh comes back whole and without error (the empty queue used to crash it).
  {
    vtkSmartPointer<vtkPolyData> cube = SubdividedCube(2);
    for (const char* name : { "Locked", "IsFeature" })
    {
      vtkNew<vtkUnsignedCharArray> all;
      all->SetName(name);
      all->SetNumberOfTuples(cube->GetNumberOfPoints());
      all->FillValue(1);
      cube->GetPointData()->AddArray(all);
    }
    vtkNew<vtkFeaturePreservingDecimate> locked;
    locked->SetInputData(cube);
    locked->SetTargetReduction(0.9);
    locked->SetFeaturePenaltyToNone();
    locked->SetLockedArrayName("Locked");
    locked->Update();
    UM_CHECK(locked->GetOutput()->GetNumberOfPolys() == cube->GetNumberOfPolys());
    UM_CHECK(locked->GetNumberOfCollapses() == 0);
    vtkNew<vtkFeaturePreservingDecimate> features;
    features->SetInputData(cube);
    features->SetTargetReduction(0.9);
    features->SetFeaturePenaltyToLock();
    features->Update();
    UM_CHECK(features->GetOutput()->GetNumberOfPolys() == cube->GetNumberOfPolys());
    UM_CHECK(features->GetNumberOfCollapses() == 0);
  }

  // A closed sphere stays closed, manifold, of Euler characteristic 2; point data is carried;
  // the result does not depend on the thread count.
  vtkSmartPointer<vtkPolyData> sphere = ElevatedSphere(80);
  vtkNew<vtkFeaturePreservingDecimate> d;
  d->SetInputData(sphere);
  d->SetFeaturePenaltyToNone();
  d->SetTargetReduction(0.9);
  d->SetNumberOfThreads(1);
  d->Update();
  vtkNew<vtkPolyData> one;
  one->DeepCopy(d->GetOutput());
  const vtkIdType target = sphere->GetNumberOfPolys() / 10;
  UM_CHECK(std::abs(one->GetNumberOfPolys() - target) <= 2);
  vtkIdType nonManifold, boundary;
  EdgeCounts(one, nonManifold, boundary);
  UM_CHECK(nonManifold == 0 && boundary == 0);
  UM_CHECK(EulerCharacteristic(one) == 2);
  vtkDataArray* elevation = one->GetPointData()->GetArray("Elevation");
  UM_CHECK(elevation && elevation->GetNumberOfTuples() == one->GetNumberOfPoints());
  UM_CHECK(elevation->GetRange()[0] >= -1e-6 && elevation->GetRange()[1] <= 1 + 1e-6);
  d->SetNumberOfThreads(2);
  d->Update();
  UM_CHECK(d->GetOutput()->GetNumberOfPoints() == one->GetNumberOfPoints());
  for (vtkIdType i = 0; i < one->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    one->GetPoint(i, p);
    d->GetOutput()->GetPoint(i, q);
    UM_CHECK(p[0] == q[0] && p[1] == q[1] && p[2] == q[2]);
  }
  vtkNew<vtkHausdorffCompare> h;
  h->SetReferenceData(sphere);
  h->SetComparedData(one);
  h->Update();
  UM_CHECK(h->GetHausdorff() < 0.02); // radius 0.5: the 10% sphere stays within 4% of it

  // Feature vertices (one hemisphere) survive far more often than the others.
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("IsFeature");
  mask->SetNumberOfValues(sphere->GetNumberOfPoints());
  for (vtkIdType i = 0; i < sphere->GetNumberOfPoints(); ++i)
  {
    mask->SetValue(i, sphere->GetPoint(i)[0] > 0 ? 1 : 0);
  }
  sphere->GetPointData()->AddArray(mask);
  d->SetFeaturePenaltyToAdditive();
  d->SetPenaltyScale(10);
  d->Update();
  vtkIdType east = 0, west = 0;
  for (vtkIdType i = 0; i < d->GetOutput()->GetNumberOfPoints(); ++i)
  {
    (d->GetOutput()->GetPoint(i)[0] > 0 ? east : west)++;
  }
  UM_CHECK(east > 2 * west);
  vtkDataArray* outMask = d->GetOutput()->GetPointData()->GetArray("IsFeature");
  UM_CHECK(outMask != nullptr);

  // Bad input: one clear error each, no crash.
  vtkNew<ErrorCounter> errors;

  // Virtual pairs join two cubes 0.1 apart, only with the link condition and the topology check
  // off (one clear error otherwise). Below 24 faces (two 12-face cubes) the cheapest collapses
  // are those of the facing corners.
  {
    vtkSmartPointer<vtkPolyData> cubes = TwoCubes(0.1);
    UM_CHECK(Regions(cubes) == 2);
    vtkNew<vtkFeaturePreservingDecimate> v;
    errors->Watch(v);
    v->SetInputData(cubes);
    v->SetFeaturePenaltyToNone();
    // Garland-Heckbert virtual pairs (the cost they were written for; LINES refuses them).
    v->SetCostFunctionToGarlandHeckbert();
    v->SetTargetNumberOfFaces(20);
    v->SetVirtualPairDistance(0.15);
    UM_CHECK(v->GetVirtualPairDistance() == 0.15);
    v->Update();
    UM_CHECK(errors->Errors == 1);
    UM_CHECK(errors->Last.find("PreventNonManifold") != std::string::npos ||
      errors->Last.find("preventNonManifold") != std::string::npos);
    UM_CHECK(v->GetOutput()->GetNumberOfPolys() == 0);
    errors->Reset();
    v->PreventNonManifoldOff();
    v->PreserveTopologyOff();
    v->Update();
    UM_CHECK(errors->Errors == 0);
    UM_CHECK(v->GetOutput()->GetNumberOfPolys() == 20);
    UM_CHECK(v->GetNumberOfVirtualPairs() > 0 && v->GetNumberOfVirtualCollapses() > 0);
    UM_CHECK(Regions(v->GetOutput()) == 1);
    v->SetVirtualPairDistance(0);
    v->Update();
    UM_CHECK(errors->Errors == 0);
    UM_CHECK(v->GetNumberOfVirtualPairs() == 0 && v->GetNumberOfVirtualCollapses() == 0);
    UM_CHECK(Regions(v->GetOutput()) == 2);
    // With the lazy LT cost the decimation of this input once never ended (a stale virtual
    // pair cost): it ends and joins the parts.
    v->SetCostFunctionToLindstromTurkLazy();
    v->SetVirtualPairDistance(0.15);
    v->Update();
    UM_CHECK(errors->Errors == 0);
    UM_CHECK(v->GetOutput()->GetNumberOfPolys() == 20);
    UM_CHECK(Regions(v->GetOutput()) == 1);
  }

  errors->Watch(d);
  sphere->GetPointData()->RemoveArray("IsFeature");
  d->Update(); // penalty on, mask missing
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  vtkNew<vtkFloatArray> wide;
  wide->SetName("IsFeature");
  wide->SetNumberOfComponents(3);
  wide->SetNumberOfTuples(sphere->GetNumberOfPoints());
  wide->Fill(1);
  sphere->GetPointData()->AddArray(wide);
  d->Modified();
  d->Update();
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  d->SetFeaturePenaltyToNone();
  vtkNew<vtkPolyData> empty;
  d->SetInputData(empty);
  d->Update();
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  vtkNew<vtkPolyData> nan;
  nan->DeepCopy(SubdividedCube(1));
  nan->GetPoints()->SetPoint(3, 0, std::nan(""), 0);
  d->SetInputData(nan);
  d->Update();
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  // The points are copied and checked in parallel chunks of 65536: the error names the first
  // bad point whatever the chunk it lies in and the number of threads.
  vtkNew<vtkPolyData> nanFar;
  nanFar->DeepCopy(SubdividedCube(1));
  for (int i = 0; i < 140000; ++i)
  {
    nanFar->GetPoints()->InsertNextPoint(i, 0, 0); // unreferenced: copied and checked all the same
  }
  nanFar->GetPoints()->SetPoint(131000, std::nan(""), 0, 0);
  nanFar->GetPoints()->SetPoint(70001, 0, 0, std::numeric_limits<double>::infinity());
  d->SetInputData(nanFar);
  for (int threads : { 1, 2, 3 })
  {
    d->SetNumberOfThreads(threads);
    d->Modified();
    d->Update();
    UM_CHECK(errors->Errors == 1);
    UM_CHECK(errors->Last.find("point 70001 has a NaN or infinite") != std::string::npos);
    errors->Reset();
  }
  d->SetNumberOfThreads(0);
  vtkNew<vtkPolyData> huge;
  huge->DeepCopy(SubdividedCube(1));
  huge->GetPoints()->SetPoint(3, 1e300, 0, 0);
  d->SetInputData(huge);
  d->Update();
  UM_CHECK(errors->Errors == 1);
  return EXIT_SUCCESS;
}
