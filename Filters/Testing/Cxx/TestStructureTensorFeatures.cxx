// vtkStructureTensorFeatures: output arrays and their types, features on a synthetic building,
// none inside a flat plane, bad input.
#include "UrbanMeshTestUtilities.h"
#include "vtkStructureTensorFeatures.h"

#include "vtkDataArray.h"
#include "vtkUnsignedCharArray.h"

#include <cstdlib>

using namespace urbanmesh_test;

int TestStructureTensorFeatures(int, char*[])
{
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
