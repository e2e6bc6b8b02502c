// vtkHausdorffCompare against known answers: offset planes, identical meshes, translation to
// UTM-size coordinates, and bad input.
#include "UrbanMeshTestUtilities.h"
#include "vtkHausdorffCompare.h"

#include "vtkDoubleArray.h"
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
}

int TestHausdorffCompare(int, char*[])
{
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
  UM_CHECK(std::abs(Column(h, "ReferenceToCompared_MaxRelative") -
             0.25 / std::sqrt(13.0)) < 1e-12);
  vtkDataArray* d = vtkPolyData::SafeDownCast(h->GetOutputDataObject(0))->GetPointData()->GetArray("Distance");
  UM_CHECK(d && d->GetNumberOfTuples() == a->GetNumberOfPoints());
  UM_CHECK(std::abs(d->GetRange()[0] - 0.25) < 1e-12 && std::abs(d->GetRange()[1] - 0.25) < 1e-12);
  UM_CHECK(vtkPolyData::SafeDownCast(h->GetOutputDataObject(1))->GetPointData()->GetArray("Distance"));

  // One direction only: the other output has no Distance array.
  h->SetDirectionToReferenceToCompared();
  h->Update();
  UM_CHECK(!vtkPolyData::SafeDownCast(h->GetOutputDataObject(1))->GetPointData()->GetArray("Distance"));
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
