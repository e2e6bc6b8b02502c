// Helpers shared by the UrbanMesh VTK tests: meshes made in code, error counting, checks.
#ifndef UrbanMeshTestUtilities_h
#define UrbanMeshTestUtilities_h

#include "umSyntheticBuilding.h"

#include "vtkCellArray.h"
#include "vtkCleanPolyData.h"
#include "vtkAlgorithm.h"
#include "vtkCommand.h"
#include "vtkElevationFilter.h"
#include "vtkExecutive.h"
#include "vtkFeatureEdges.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkSphereSource.h"

#include <cmath>
#include <iostream>
#include <string>

namespace urbanmesh_test
{
/// Counts the error and warning events of the objects it observes.
class ErrorCounter : public vtkCommand
{
public:
  static ErrorCounter* New() { return new ErrorCounter; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    (event == vtkCommand::ErrorEvent ? this->Errors : this->Warnings)++;
    this->Last = data ? static_cast<const char*>(data) : "";
  }
  /// Counts the algorithm's errors and warnings; its executive's follow-up "returned failure"
  /// errors are swallowed so that expected failures print nothing alarming.
  void Watch(vtkAlgorithm* algorithm)
  {
    algorithm->AddObserver(vtkCommand::ErrorEvent, this);
    algorithm->AddObserver(vtkCommand::WarningEvent, this);
    algorithm->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, this->Swallow);
  }
  void Reset()
  {
    this->Errors = this->Warnings = 0;
    this->Last.clear();
  }
  int Errors = 0;
  int Warnings = 0;
  std::string Last;

private:
  struct Swallower : public vtkCommand
  {
    static Swallower* New() { return new Swallower; }
    void Execute(vtkObject*, unsigned long, void*) override {}
  };
  vtkNew<Swallower> Swallow;
};

/// vtkSphereSource at this theta and phi resolution without its normals, with an Elevation point
/// array (z from -0.5 to 0.5) for the decimators to carry over.
inline vtkSmartPointer<vtkPolyData> ElevatedSphere(int resolution)
{
  vtkNew<vtkSphereSource> s;
  s->SetThetaResolution(resolution);
  s->SetPhiResolution(resolution);
  vtkNew<vtkElevationFilter> e;
  e->SetInputConnection(s->GetOutputPort());
  e->SetLowPoint(0, 0, -0.5);
  e->SetHighPoint(0, 0, 0.5);
  e->Update();
  vtkSmartPointer<vtkPolyData> out = vtkPolyData::SafeDownCast(e->GetOutput());
  out->GetPointData()->SetNormals(nullptr);
  return out;
}

/// A point cloud (vertex cells) with normals from the core's synthetic building scan.
inline vtkSmartPointer<vtkPolyData> BuildingScan(
  double spacing, double noise, std::uint64_t seed = 3)
{
  const um::PointCloud cloud = um::sampleSurface(um::makeSyntheticBuilding(), spacing, noise, seed);
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  vtkNew<vtkCellArray> verts;
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
  {
    const vtkIdType id = pts->InsertNextPoint(cloud.points[i].data());
    normals->InsertNextTuple(cloud.normals[i].data());
    verts->InsertNextCell(1, &id);
  }
  out->SetPoints(pts);
  out->SetVerts(verts);
  out->GetPointData()->SetNormals(normals);
  return out;
}

/// Number of non-manifold and boundary edges of a surface.
inline void EdgeCounts(vtkPolyData* mesh, vtkIdType& nonManifold, vtkIdType& boundary)
{
  vtkNew<vtkFeatureEdges> edges;
  edges->SetInputData(mesh);
  edges->FeatureEdgesOff();
  edges->ManifoldEdgesOff();
  edges->BoundaryEdgesOff();
  edges->NonManifoldEdgesOn();
  edges->Update();
  nonManifold = edges->GetOutput()->GetNumberOfLines();
  edges->NonManifoldEdgesOff();
  edges->BoundaryEdgesOn();
  edges->Update();
  boundary = edges->GetOutput()->GetNumberOfLines();
}

/// Euler characteristic V - E + F of a triangle surface (edges counted once).
inline long EulerCharacteristic(vtkPolyData* mesh)
{
  vtkNew<vtkFeatureEdges> edges;
  edges->SetInputData(mesh);
  edges->FeatureEdgesOff();
  edges->ManifoldEdgesOn();
  edges->BoundaryEdgesOn();
  edges->NonManifoldEdgesOn();
  edges->Update();
  return static_cast<long>(mesh->GetNumberOfPoints()) -
    static_cast<long>(edges->GetOutput()->GetNumberOfLines()) +
    static_cast<long>(mesh->GetNumberOfPolys());
}

#define UM_CHECK(cond)                                                                             \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::cerr << __FILE__ << ":" << __LINE__ << ": check failed: " #cond << std::endl;           \
      return EXIT_FAILURE;                                                                         \
    }                                                                                              \
  } while (0)
}

#endif
