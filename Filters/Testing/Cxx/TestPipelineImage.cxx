// Regression image of the whole pipeline on the synthetic building scan: Poisson surface ->
// structure tensor features -> feature preserving decimation, coloured by feature class.
// Arguments: -V <baseline.png> -T <temporary folder> (see vtkTesting).
#include "UrbanMeshTestUtilities.h"
#include "vtkFeaturePreservingDecimate.h"
#include "vtkPoissonSurface.h"
#include "vtkStructureTensorFeatures.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"

#include <cstdlib>

int main(int argc, char* argv[])
{
  vtkNew<vtkPoissonSurface> poisson;
  poisson->SetInputData(urbanmesh_test::BuildingScan(0.15, 0.01));
  poisson->SetDepth(7);
  poisson->SetTrimDistance(0.3);
  vtkNew<vtkStructureTensorFeatures> features;
  features->SetInputConnection(poisson->GetOutputPort());
  vtkNew<vtkFeaturePreservingDecimate> decimate;
  decimate->SetInputConnection(features->GetOutputPort());
  decimate->SetTargetReduction(0.85);
  decimate->Update();

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(decimate->GetOutputPort());
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("FeatureClass");
  mapper->SetScalarRange(0, 3);
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->EdgeVisibilityOn();
  actor->GetProperty()->SetEdgeColor(0.1, 0.1, 0.1);
  vtkNew<vtkRenderer> renderer;
  renderer->AddActor(actor);
  renderer->SetBackground(1, 1, 1);
  vtkNew<vtkRenderWindow> window;
  window->AddRenderer(renderer);
  window->SetSize(400, 300);
  window->SetMultiSamples(0);
  vtkNew<vtkRenderWindowInteractor> interactor;
  interactor->SetRenderWindow(window);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(-10, -22, 14);
  camera->SetFocalPoint(6, 4, 4);
  camera->SetViewUp(0, 0, 1);
  renderer->ResetCameraClippingRange();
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
