// A VTK C++ application building the UrbanMesh pipeline in code:
//   UrbanMeshPipelineExample scan.ply decimated.ply
// reads a point cloud, reconstructs it (screened Poisson, trimmed), marks facade features,
// decimates to 10% of the faces keeping them, measures the error and writes the result.
#include "vtkFeaturePreservingDecimate.h"
#include "vtkHausdorffCompare.h"
#include "vtkPoissonSurface.h"
#include "vtkStructureTensorFeatures.h"

#include "vtkNew.h"
#include "vtkPLYReader.h"
#include "vtkPLYWriter.h"
#include "vtkPolyData.h"

#include <cstdlib>
#include <iostream>

int main(int argc, char* argv[])
{
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " scan.ply decimated.ply" << std::endl;
    return EXIT_FAILURE;
  }
  vtkNew<vtkPLYReader> reader;
  reader->SetFileName(argv[1]);

  vtkNew<vtkPoissonSurface> surface; // normals come from the scan, repaired to point up
  surface->SetInputConnection(reader->GetOutputPort());
  surface->SetDepth(8);
  surface->SetTrimDistance(1.5); // metres: drops the walls Poisson invents under a roof scan

  vtkNew<vtkStructureTensorFeatures> features;
  features->SetInputConnection(surface->GetOutputPort());

  vtkNew<vtkFeaturePreservingDecimate> decimate;
  decimate->SetInputConnection(features->GetOutputPort());
  decimate->SetTargetReduction(0.9);

  vtkNew<vtkHausdorffCompare> compare;
  compare->SetReferenceConnection(surface->GetOutputPort());
  compare->SetComparedConnection(decimate->GetOutputPort());
  compare->Update();
  if (surface->GetOutput()->GetNumberOfPolys() == 0 ||
    decimate->GetOutput()->GetNumberOfPolys() == 0)
  {
    std::cerr << "the pipeline produced no surface" << std::endl;
    return EXIT_FAILURE;
  }

  std::cout << "faces: " << surface->GetOutput()->GetNumberOfPolys() << " -> "
            << decimate->GetOutput()->GetNumberOfPolys() << " (ratio "
            << compare->GetCompressionRatio() << ")\n"
            << "features: " << features->GetNumberOfFeatures() << " of "
            << features->GetOutput()->GetNumberOfPoints() << " vertices\n"
            << "distance original -> decimated: mean " << compare->GetReferenceToComparedMean()
            << ", RMS " << compare->GetReferenceToComparedRMS() << ", Hausdorff "
            << compare->GetHausdorff() << std::endl;

  vtkNew<vtkPLYWriter> writer;
  writer->SetInputConnection(decimate->GetOutputPort());
  writer->SetFileName(argv[2]);
  writer->SetFileTypeToBinary();
  return writer->Write() == 1 ? EXIT_SUCCESS : EXIT_FAILURE;
}
