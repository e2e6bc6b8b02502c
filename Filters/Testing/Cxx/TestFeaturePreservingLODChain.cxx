// vtkFeaturePreservingLODChain in a VTK pipeline: one block a level, nested face counts, each
// level a closed manifold of the input's topology, distances growing level by level, the first
// level equal to vtkFeaturePreservingDecimate at its budget, identical with 1 and 2 threads, the
// decimator's option checks shared, bad levels refused.
#include "UrbanMeshTestUtilities.h"
#include "vtkFeaturePreservingDecimate.h"
#include "vtkFeaturePreservingLODChain.h"

#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

using namespace urbanmesh_test;

namespace
{
// A sphere (19,600 triangles) with an elevation array to carry and every seventh point marked
// in IsFeature, so the default Additive penalty runs.
vtkSmartPointer<vtkPolyData> MarkedSphere()
{
  vtkSmartPointer<vtkPolyData> out = ElevatedSphere(100);
  vtkNew<vtkUnsignedCharArray> mask;
  mask->SetName("IsFeature");
  mask->SetNumberOfTuples(out->GetNumberOfPoints());
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    mask->SetValue(i, i % 7 == 0 ? 1 : 0);
  }
  out->GetPointData()->AddArray(mask);
  return out;
}

double Field(vtkPolyData* block, const char* name)
{
  vtkDataArray* a = block->GetFieldData()->GetArray(name);
  return a ? a->GetTuple1(0) : std::nan("");
}

bool SameMesh(vtkPolyData* a, vtkPolyData* b)
{
  if (a->GetNumberOfPoints() != b->GetNumberOfPoints() ||
    a->GetNumberOfPolys() != b->GetNumberOfPolys())
  {
    return false;
  }
  for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    a->GetPoint(i, p);
    b->GetPoint(i, q);
    if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2])
    {
      return false;
    }
  }
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    vtkIdType na, nb;
    const vtkIdType *ia, *ib;
    a->GetCellPoints(c, na, ia);
    b->GetCellPoints(c, nb, ib);
    if (na != nb || !std::equal(ia, ia + na, ib))
    {
      return false;
    }
  }
  return true;
}
}

int TestFeaturePreservingLODChain(int, char*[])
{
  vtkSmartPointer<vtkPolyData> sphere = MarkedSphere();
  const vtkIdType inFaces = sphere->GetNumberOfPolys();
  const long chi = EulerCharacteristic(sphere);

  vtkNew<vtkFeaturePreservingLODChain> chain;
  UM_CHECK(chain->GetNumberOfLevels() == 3);
  UM_CHECK(chain->GetLevel(0) == 0.1 && chain->GetLevel(1) == 0.03 && chain->GetLevel(2) == 0.01);
  UM_CHECK(chain->GetComputeErrors());
  chain->SetInputData(sphere);
  chain->SetNumberOfThreads(1);
  chain->Update();
  vtkMultiBlockDataSet* out = chain->GetOutput();
  UM_CHECK(out && out->GetNumberOfBlocks() == 3);
  vtkIdType lastFaces = inFaces + 1;
  double lastMean = 0, lastHausdorff = 0;
  for (unsigned int i = 0; i < 3; ++i)
  {
    vtkPolyData* level = vtkPolyData::SafeDownCast(out->GetBlock(i));
    UM_CHECK(level);
    const vtkIdType faces = level->GetNumberOfPolys();
    // Nested: each level has fewer faces than the one before, and is at its budget.
    UM_CHECK(faces < lastFaces);
    UM_CHECK(faces <= static_cast<vtkIdType>(std::ceil(inFaces * chain->GetLevel(i))));
    UM_CHECK(faces + 2 >= static_cast<vtkIdType>(std::ceil(inFaces * chain->GetLevel(i))));
    lastFaces = faces;
    vtkIdType nonManifold = 0, boundary = 0;
    EdgeCounts(level, nonManifold, boundary);
    UM_CHECK(nonManifold == 0 && boundary == 0);
    UM_CHECK(EulerCharacteristic(level) == chi);
    UM_CHECK(level->GetPointData()->GetArray("Elevation") != nullptr);
    UM_CHECK(Field(level, "KeepFraction") == chain->GetLevel(i));
    UM_CHECK(Field(level, "TargetNotReached") == 0);
    // The errors grow from level to level.
    const double mean = Field(level, "InputToLevelMean");
    const double rms = Field(level, "InputToLevelRMS");
    const double mx = Field(level, "InputToLevelMax");
    const double h = Field(level, "Hausdorff");
    UM_CHECK(mean > lastMean);
    UM_CHECK(mean <= rms && rms <= mx && mx <= h);
    UM_CHECK(h >= lastHausdorff);
    lastMean = mean;
    lastHausdorff = h;
    const char* name = out->GetMetaData(i)->Get(vtkCompositeDataSet::NAME());
    UM_CHECK(name && std::string(name).find("Level " + std::to_string(i)) == 0);
  }
  UM_CHECK(chain->GetNumberOfCollapses() > 0);

  // The first level is vtkFeaturePreservingDecimate at its budget (same option mapping).
  {
    vtkNew<vtkFeaturePreservingDecimate> d;
    d->SetInputData(sphere);
    d->SetTargetReduction(1.0 - 0.1);
    d->Update();
    UM_CHECK(SameMesh(d->GetOutput(), vtkPolyData::SafeDownCast(out->GetBlock(0))));
  }

  // Identical with 2 threads.
  {
    vtkNew<vtkFeaturePreservingLODChain> two;
    two->SetInputData(sphere);
    two->SetNumberOfThreads(2);
    two->Update();
    for (unsigned int i = 0; i < 3; ++i)
    {
      vtkPolyData* a = vtkPolyData::SafeDownCast(out->GetBlock(i));
      vtkPolyData* b = vtkPolyData::SafeDownCast(two->GetOutput()->GetBlock(i));
      UM_CHECK(SameMesh(a, b));
      UM_CHECK(Field(a, "InputToLevelMean") == Field(b, "InputToLevelMean"));
      UM_CHECK(Field(a, "Hausdorff") == Field(b, "Hausdorff"));
    }
  }

  // Blocks follow the given order; a level of 1 keeps the input.
  {
    vtkNew<vtkFeaturePreservingLODChain> c;
    c->SetInputData(sphere);
    c->SetNumberOfLevels(2);
    c->SetLevel(0, 0.01);
    c->SetLevel(1, 5.0); // clamped to 1
    UM_CHECK(c->GetLevel(1) == 1.0);
    c->ComputeErrorsOff();
    c->Update();
    vtkPolyData* coarse = vtkPolyData::SafeDownCast(c->GetOutput()->GetBlock(0));
    vtkPolyData* whole = vtkPolyData::SafeDownCast(c->GetOutput()->GetBlock(1));
    UM_CHECK(SameMesh(coarse, vtkPolyData::SafeDownCast(out->GetBlock(2))));
    UM_CHECK(whole->GetNumberOfPolys() == inFaces);
    UM_CHECK(!whole->GetFieldData()->GetArray("Hausdorff"));
    std::ostringstream os;
    c->Print(os);
    UM_CHECK(os.str().find("Levels: 0.01 1") != std::string::npos);
  }

  // The decimator's checks apply (shared option mapping): no IsFeature with the Additive
  // penalty is an error; so is an empty level list.
  {
    vtkNew<ErrorCounter> errors;
    vtkNew<vtkFeaturePreservingLODChain> c;
    errors->Watch(c);
    vtkNew<vtkPolyData> plain;
    plain->DeepCopy(sphere);
    plain->GetPointData()->RemoveArray("IsFeature");
    c->SetInputData(plain);
    c->SetFeaturePenaltyToAdditive(); // the default LINES decimates without lines instead
    c->Update();
    UM_CHECK(errors->Errors == 1);
    UM_CHECK(errors->Last.find("IsFeature") != std::string::npos);
    errors->Reset();
    c->SetInputData(sphere);
    c->SetNumberOfLevels(0);
    c->Update();
    UM_CHECK(errors->Errors == 1);
    errors->Reset();
    c->SetNumberOfLevels(1);
    c->Update();
    UM_CHECK(errors->Errors == 0);
    UM_CHECK(c->GetOutput()->GetNumberOfBlocks() == 1);
  }
  return EXIT_SUCCESS;
}
