// vtkHausdorffCompare against known answers: offset planes, identical meshes, translation to
// UTM-size coordinates, and bad input.
#include "UrbanMeshTestUtilities.h"
#include "vtkHausdorffCompare.h"

#include "vtkCleanPolyData.h"
#include "vtkCubeSource.h"
#include "vtkDoubleArray.h"
#include "vtkLinearSubdivisionFilter.h"
#include "vtkSphereSource.h"
#include "vtkUnsignedCharArray.h"
#include "vtkPlaneSource.h"
#include "vtkTable.h"
#include "vtkTransform.h"
#include "vtkTransformPolyDataFilter.h"
#include "vtkTriangleFilter.h"

#include <cstdlib>

using namespace urbanmesh_test;

namespace
{
vtkSmartPointer<vtkPolyData> Moved(vtkPolyData* in, double dx, double dy, double dz)
{
  vtkNew<vtkTransform> t;
  t->Translate(dx, dy, dz);
  vtkNew<vtkTransformPolyDataFilter> f;
  f->SetInputData(in);
  f->SetTransform(t);
  f->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
  f->Update();
  return f->GetOutput();
}

double Column(vtkHausdorffCompare* h, const char* name)
{
  vtkTable* table = vtkTable::SafeDownCast(h->GetOutputDataObject(2));
  vtkAbstractArray* column = table ? table->GetColumnByName(name) : nullptr;
  return column ? column->GetVariantValue(0).ToDouble() : std::nan("");
}

// A closed unit cube of welded triangles, each face cut 4^levels times.
vtkSmartPointer<vtkPolyData> Cube(int levels)
{
  vtkNew<vtkCubeSource> cube;
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(cube->GetOutputPort());
  vtkNew<vtkCleanPolyData> weld;
  weld->SetInputConnection(tri->GetOutputPort());
  vtkNew<vtkLinearSubdivisionFilter> sub;
  sub->SetInputConnection(weld->GetOutputPort());
  sub->SetNumberOfSubdivisions(levels);
  sub->Update();
  vtkSmartPointer<vtkPolyData> out = sub->GetOutput();
  return out;
}

// The feature columns: a cube against itself recalls its creases, against a sphere of the same
// size it does not (no crease left), the normal deviation of a mesh with itself is 0.
int CheckFeatureMeasures()
{
  vtkSmartPointer<vtkPolyData> cube = Cube(3);
  vtkNew<vtkUnsignedCharArray> isFeature;
  isFeature->SetName("IsFeature");
  isFeature->SetNumberOfValues(cube->GetNumberOfPoints());
  for (vtkIdType i = 0; i < cube->GetNumberOfPoints(); ++i)
  {
    double p[3];
    cube->GetPoint(i, p);
    int onSide = 0;
    for (double c : p)
    {
      onSide += std::abs(std::abs(c) - 0.5) < 1e-9;
    }
    isFeature->SetValue(i, onSide >= 2);
  }
  cube->GetPointData()->AddArray(isFeature);
  vtkNew<vtkHausdorffCompare> h;
  UM_CHECK(h->GetComputeFeatureMeasures() == 1 && h->GetReferenceCreaseAngle() == 30 &&
    h->GetComparedCreaseAngle() == 20 && h->GetCreaseAngleRadius() == 1 &&
    h->GetRecallTolerance() == 0.25 && std::string(h->GetFeatureArrayName()) == "IsFeature");
  h->SetReferenceData(cube);
  h->SetComparedData(cube);
  h->Update();
  UM_CHECK(h->GetCreaseRecall() == 1.0 && Column(h, "CreaseSamples") > 12 * 8);
  UM_CHECK(h->GetFeatureRecall() == 1.0 && Column(h, "FeatureVertices") == 12 * 7 + 8);
  UM_CHECK(h->GetNormalDeviationMean() == 0.0 && h->GetFeatureErrorMean() == 0.0);
  UM_CHECK(Column(h, "FeatureRetention010") == 1.0 && Column(h, "CreaseVertexErrorMax") == 0.0);
  UM_CHECK(std::abs(Column(h, "FeatureSpacing") - (2 + std::sqrt(2.0)) / 3 / 8) < 1e-12);
  UM_CHECK(std::isnan(Column(h, "BoundaryRecall")) && Column(h, "ReferenceBoundaryEdges") == 0);
  vtkFieldData* field = vtkPolyData::SafeDownCast(h->GetOutputDataObject(0))->GetFieldData();
  UM_CHECK(field->GetArray("CreaseRecall") && field->GetArray("NormalDeviationMean"));

  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(0.5);
  sphere->SetThetaResolution(64);
  sphere->SetPhiResolution(64);
  sphere->Update();
  h->SetComparedData(sphere->GetOutput());
  h->Update();
  UM_CHECK(h->GetCreaseRecall() < 0.2 && Column(h, "ComparedCreaseEdges") == 0);
  UM_CHECK(h->GetNormalDeviationMean() > 10);

  // Another reference: the cached analysis of the first one is not reused.
  vtkSmartPointer<vtkPolyData> coarse = Cube(2);
  h->SetReferenceData(coarse);
  h->SetComparedData(coarse);
  h->Update();
  UM_CHECK(h->GetCreaseRecall() == 1.0 && std::isnan(h->GetFeatureRecall()));
  UM_CHECK(std::abs(Column(h, "FeatureSpacing") - (2 + std::sqrt(2.0)) / 3 / 4) < 1e-12);
  h->SetReferenceData(cube);
  h->SetComparedData(sphere->GetOutput());

  // No IsFeature array: the Feature columns are NaN, the rest is there.
  h->SetFeatureArrayName("NoSuchArray");
  h->Update();
  UM_CHECK(std::isnan(h->GetFeatureRecall()) && std::isnan(Column(h, "FeatureErrorMean")));
  UM_CHECK(h->GetCreaseRecall() < 0.2);
  // Off: no feature columns, getters -1.
  h->ComputeFeatureMeasuresOff();
  h->Update();
  UM_CHECK(std::isnan(Column(h, "CreaseRecall")) && h->GetCreaseRecall() == -1);
  UM_CHECK(h->GetHausdorff() > 0);
  return EXIT_SUCCESS;
}
}

int TestHausdorffCompare(int, char*[])
{
  if (CheckFeatureMeasures() != EXIT_SUCCESS)
  {
    return EXIT_FAILURE;
  }
  vtkNew<vtkPlaneSource> plane;
  plane->SetResolution(30, 20);
  plane->SetOrigin(0, 0, 0);
  plane->SetPoint1(3, 0, 0);
  plane->SetPoint2(0, 2, 0);
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputConnection(plane->GetOutputPort());
  tri->Update();
  vtkSmartPointer<vtkPolyData> a = Moved(tri->GetOutput(), 0, 0, 0);
  vtkSmartPointer<vtkPolyData> b = Moved(a, 0, 0, 0.25);

  // A plane against the same plane offset by 0.25: every distance is 0.25.
  vtkNew<vtkHausdorffCompare> h;
  h->SetReferenceData(a);
  h->SetComparedData(b);
  h->Update();
  UM_CHECK(std::abs(h->GetHausdorff() - 0.25) < 1e-12);
  UM_CHECK(std::abs(h->GetReferenceToComparedMean() - 0.25) < 1e-12);
  UM_CHECK(std::abs(h->GetComparedToReferenceRMS() - 0.25) < 1e-12);
  UM_CHECK(std::abs(h->GetCompressionRatio() - 1.0) < 1e-15);
  UM_CHECK(Column(h, "ReferenceFaces") == 1200 && Column(h, "ComparedFaces") == 1200);
  UM_CHECK(std::abs(Column(h, "ReferenceToCompared_MaxRelative") - 0.25 / std::sqrt(13.0)) < 1e-12);
  vtkDataArray* d =
    vtkPolyData::SafeDownCast(h->GetOutputDataObject(0))->GetPointData()->GetArray("Distance");
  UM_CHECK(d && d->GetNumberOfTuples() == a->GetNumberOfPoints());
  UM_CHECK(std::abs(d->GetRange()[0] - 0.25) < 1e-12 && std::abs(d->GetRange()[1] - 0.25) < 1e-12);
  UM_CHECK(
    vtkPolyData::SafeDownCast(h->GetOutputDataObject(1))->GetPointData()->GetArray("Distance"));

  // One direction only: the other output has no Distance array.
  h->SetDirectionToReferenceToCompared();
  h->Update();
  UM_CHECK(
    !vtkPolyData::SafeDownCast(h->GetOutputDataObject(1))->GetPointData()->GetArray("Distance"));
  UM_CHECK(h->GetComparedToReferenceMax() == -1);

  // Identical meshes: zero, also with face samples.
  h->SetDirectionToSymmetric();
  h->SetComparedData(a);
  h->SetNumberOfFaceSamples(5000);
  h->Update();
  UM_CHECK(h->GetHausdorff() < 1e-12);
  UM_CHECK(Column(h, "ReferenceToCompared_Samples") == a->GetNumberOfPoints() + 5000);

  // Translation by 1e6 (UTM-size coordinates) changes nothing beyond rounding.
  h->SetNumberOfFaceSamples(0);
  h->SetReferenceData(Moved(a, 1e6, 1e6, 0));
  h->SetComparedData(Moved(b, 1e6, 1e6, 0));
  h->Update();
  UM_CHECK(std::abs(h->GetHausdorff() - 0.25) < 1e-9);

  // Bad input: an error, no crash, and no stale results.
  vtkNew<ErrorCounter> errors;
  errors->Watch(h);
  vtkNew<vtkPolyData> empty;
  h->SetReferenceData(empty);
  h->Update();
  UM_CHECK(errors->Errors == 1 && h->GetHausdorff() == -1);
  errors->Reset();
  vtkNew<vtkPolyData> pointsOnly;
  pointsOnly->SetPoints(a->GetPoints());
  h->SetReferenceData(pointsOnly);
  h->Update();
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  vtkSmartPointer<vtkPolyData> nan = Moved(a, 0, 0, 0);
  nan->GetPoints()->SetPoint(7, std::nan(""), 0, 0);
  h->SetReferenceData(nan);
  h->Update();
  UM_CHECK(errors->Errors == 1);
  errors->Reset();
  // Far apart: a documented result (large distances) and a warning.
  h->SetReferenceData(a);
  h->SetComparedData(Moved(a, 100, 0, 0));
  h->Update();
  UM_CHECK(errors->Errors == 0 && errors->Warnings == 1 && h->GetHausdorff() > 97);
  return EXIT_SUCCESS;
}
