// Regression images of each filter's result on a small real scan (ahn3_00717: 8,310 airborne
// LiDAR points) and of the whole pipeline on the synthetic building:
//   TestFilterImages <stage> -D <shared folder> -V <baseline.png> -T <temporary folder>
// stage: poisson | features | decimate | compare | pipeline. Every filter is deterministic
// whatever the thread count, so the images are stable.
#include "UrbanMeshTestUtilities.h"
#include "vtkFeaturePreservingDecimate.h"
#include "vtkHausdorffCompare.h"
#include "vtkPoissonSurface.h"
#include "vtkStructureTensorFeatures.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkLookupTable.h"
#include "vtkPLYReader.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include "vtkTestUtilities.h"

#include <cstdlib>
#include <string>

namespace
{
// Colours by a point array, or plain grey when `array` is null.
void Show(vtkRenderer* renderer, vtkAlgorithm* source, int port, const char* array, double lo,
  double hi, bool edges)
{
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(source->GetOutputPort(port));
  if (array)
  {
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray(array);
    mapper->SetScalarRange(lo, hi);
    mapper->ScalarVisibilityOn();
    mapper->SetColorModeToMapScalars(); // FeatureClass is uint8: map it, do not take it as a colour
    vtkNew<vtkLookupTable> lut;
    if (std::string(array) == "FeatureClass")
    {
      // none, boundary, edge, corner
      lut->SetNumberOfTableValues(4);
      lut->SetTableValue(0, 0.85, 0.85, 0.8);
      lut->SetTableValue(1, 0.2, 0.4, 0.9);
      lut->SetTableValue(2, 1.0, 0.6, 0.0);
      lut->SetTableValue(3, 0.9, 0.1, 0.1);
    }
    else
    {
      lut->SetHueRange(0.667, 0.0);
    }
    lut->SetRange(lo, hi);
    lut->Build();
    if (std::string(array) == "FeatureClass")
    {
      lut->SetTableValue(0, 0.85, 0.85, 0.8);
      lut->SetTableValue(1, 0.2, 0.4, 0.9);
      lut->SetTableValue(2, 1.0, 0.6, 0.0);
      lut->SetTableValue(3, 0.9, 0.1, 0.1);
    }
    mapper->SetLookupTable(lut);
  }
  else
  {
    mapper->ScalarVisibilityOff();
  }
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetEdgeVisibility(edges);
  actor->GetProperty()->SetEdgeColor(0.3, 0.3, 0.3);
  actor->GetProperty()->SetColor(0.85, 0.85, 0.8);
  renderer->AddActor(actor);
}
}

int main(int argc, char* argv[])
{
  const std::string stage = argc > 1 ? argv[1] : "";
  if (stage != "poisson" && stage != "features" && stage != "decimate" && stage != "compare" &&
    stage != "pipeline")
  {
    std::cerr << "usage: TestFilterImages poisson|features|decimate|compare|pipeline -D shared "
                 "-V baseline.png -T tmp"
              << std::endl;
    return EXIT_FAILURE;
  }
  vtkNew<vtkPoissonSurface> poisson;
  if (stage == "pipeline")
  {
    poisson->SetInputData(urbanmesh_test::BuildingScan(0.2, 0.01));
    poisson->SetTrimDistance(0.4);
  }
  else
  {
    char* path = vtkTestUtilities::ExpandDataFileName(argc, argv, "data/city3d/ahn3_00717.ply");
    vtkNew<vtkPLYReader> reader;
    reader->SetFileName(path);
    delete[] path;
    reader->Update();
    if (reader->GetOutput()->GetNumberOfPoints() == 0)
    {
      std::cerr << "cannot read the shared scan ahn3_00717.ply (pass -D <shared folder>)"
                << std::endl;
      return EXIT_FAILURE;
    }
    poisson->SetInputConnection(reader->GetOutputPort());
    poisson->SetTrimDistance(1.0);
  }
  poisson->SetDepth(7);
  vtkNew<vtkStructureTensorFeatures> features;
  features->SetInputConnection(poisson->GetOutputPort());
  vtkNew<vtkFeaturePreservingDecimate> decimate;
  decimate->SetInputConnection(features->GetOutputPort());
  decimate->SetTargetReduction(stage == "pipeline" ? 0.95 : 0.85);
  vtkNew<vtkHausdorffCompare> compare;
  compare->SetReferenceConnection(poisson->GetOutputPort());
  compare->SetComparedConnection(decimate->GetOutputPort());
  compare->SetDirectionToReferenceToCompared();

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  if (stage == "poisson")
  {
    Show(renderer, poisson, 0, nullptr, 0, 0, false);
  }
  else if (stage == "features")
  {
    Show(renderer, features, 0, "FeatureClass", 0, 3, false);
  }
  else if (stage == "decimate" || stage == "pipeline")
  {
    Show(renderer, decimate, 0, "FeatureClass", 0, 3, stage == "decimate");
  }
  else
  {
    compare->Update();
    Show(renderer, compare, 0, "Distance", 0, 0.2, false);
  }
  vtkNew<vtkRenderWindow> window;
  window->AddRenderer(renderer);
  window->SetSize(400, 300);
  window->SetMultiSamples(0);
  vtkNew<vtkRenderWindowInteractor> interactor;
  interactor->SetRenderWindow(window);
  // An oblique view from above and from the south-west, fitted to the scene.
  double b[6];
  renderer->ComputeVisiblePropBounds(b);
  const double c[3] = { (b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2 };
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0] - 0.5, c[1] - 1.0, c[2] + 0.9);
  camera->SetViewUp(0, 0, 1);
  renderer->ResetCamera();
  camera->Zoom(1.25);
  window->Render();

  const int result = vtkRegressionTestImage(window);
  if (result == vtkRegressionTester::DO_INTERACTOR)
  {
    interactor->Start();
  }
  return result == vtkRegressionTester::PASSED || result == vtkRegressionTester::DO_INTERACTOR
    ? EXIT_SUCCESS
    : EXIT_FAILURE;
}
