#include "vtkFeaturePreservingLODChain.h"

#include "vtkCompositeDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPolyData.h"

#include "umDecimateChain.h"
#include "umHausdorff.h"
#include "umTriangleBVH.h"

#include "vtkUrbanMeshConvert.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

vtkStandardNewMacro(vtkFeaturePreservingLODChain);

vtkFeaturePreservingLODChain::vtkFeaturePreservingLODChain()
  : Levels{ 0.1, 0.03, 0.01 }
{
}

vtkFeaturePreservingLODChain::~vtkFeaturePreservingLODChain() = default;

void vtkFeaturePreservingLODChain::SetNumberOfLevels(int n)
{
  n = std::max(0, n);
  if (static_cast<std::size_t>(n) != this->Levels.size())
  {
    this->Levels.resize(static_cast<std::size_t>(n), 0.01);
    this->Modified();
  }
}

void vtkFeaturePreservingLODChain::SetLevel(int i, double keepFraction)
{
  if (i < 0)
  {
    vtkErrorMacro("SetLevel: negative level index " << i << ".");
    return;
  }
  if (static_cast<std::size_t>(i) >= this->Levels.size())
  {
    this->Levels.resize(static_cast<std::size_t>(i) + 1, 0.01);
  }
  keepFraction = std::min(1.0, std::max(1e-6, keepFraction));
  if (this->Levels[i] != keepFraction)
  {
    this->Levels[i] = keepFraction;
    this->Modified();
  }
}

double vtkFeaturePreservingLODChain::GetLevel(int i) const
{
  return i >= 0 && static_cast<std::size_t>(i) < this->Levels.size() ? this->Levels[i] : 0.0;
}

vtkMultiBlockDataSet* vtkFeaturePreservingLODChain::GetOutput()
{
  return vtkMultiBlockDataSet::SafeDownCast(this->GetOutputDataObject(0));
}

int vtkFeaturePreservingLODChain::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkMultiBlockDataSet");
  return 1;
}

namespace
{
void AddValue(vtkFieldData* fd, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  fd->AddArray(a);
}
}

int vtkFeaturePreservingLODChain::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkMultiBlockDataSet* output = vtkMultiBlockDataSet::GetData(outputVector, 0);
  this->NumberOfCollapses = 0;
  this->MeanVertexCost = 0;
  this->NumberOfVirtualPairs = this->NumberOfVirtualCollapses = 0;
  this->NumberOfFeatureEdges = this->NumberOfLineCorners = 0;
  this->TargetNotReached = false;
  if (this->Levels.empty())
  {
    vtkErrorMacro("No level: set at least one keep fraction (SetLevel).");
    return 0;
  }

  um::TriangleMesh mesh;
  um::DecimateOptions options;
  std::size_t inputFaces = 0;
  if (!this->PrepareDecimation(inputVector, mesh, options, inputFaces))
  {
    return 0;
  }
  // Dropped pieces (MinimumComponentFaces): a level stays a share of the whole input.
  const double scale = mesh.triangles.empty()
    ? 1.0
    : static_cast<double>(inputFaces) / static_cast<double>(mesh.triangles.size());
  std::vector<double> keep;
  for (const double f : this->Levels)
  {
    keep.push_back(std::min(1.0, f * scale));
  }
  const bool errors = this->ComputeErrors;
  // Decimation first, the distances after it.
  options.progress = vtkUrbanMeshConvert::Progress(this, 0.0, errors ? 0.8 : 1.0);

  std::vector<um::DecimateResult> levels;
  try
  {
    levels = um::decimateChain(mesh, keep, options);
  }
  catch (const um::Aborted&)
  {
    return 1;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Decimation failed: " << e.what());
    return 0;
  }

  std::unique_ptr<um::TriangleBVH> inputBVH;
  um::DistanceOptions vertices = um::optionsFor(um::SampleMode::Vertices);
  vertices.threads = this->NumberOfThreads;
  output->SetNumberOfBlocks(static_cast<unsigned int>(levels.size()));
  for (std::size_t i = 0; i < levels.size(); ++i)
  {
    if (this->GetAbortExecute())
    {
      output->Initialize();
      return 1;
    }
    const um::DecimateResult& r = levels[i];
    vtkNew<vtkPolyData> block;
    FillOutput(input, r, block);
    vtkFieldData* fd = block->GetFieldData();
    AddValue(fd, "KeepFraction", this->Levels[i]);
    AddValue(fd, "NumberOfCollapses", static_cast<double>(r.collapses));
    {
      vtkNew<vtkIntArray> a;
      a->SetName("TargetNotReached");
      a->InsertNextValue(r.targetNotReached ? 1 : 0);
      fd->AddArray(a);
    }
    if (errors && !r.mesh.triangles.empty())
    {
      try
      {
        if (!inputBVH)
        {
          inputBVH = std::make_unique<um::TriangleBVH>(mesh, 4, this->NumberOfThreads);
        }
        const um::OneSidedDistance toLevel = um::oneSidedDistance(mesh, r.mesh, vertices);
        const um::OneSidedDistance toInput = um::oneSidedDistance(r.mesh, *inputBVH, vertices);
        AddValue(fd, "InputToLevelMean", toLevel.stats.mean);
        AddValue(fd, "InputToLevelRMS", toLevel.stats.rms);
        AddValue(fd, "InputToLevelMax", toLevel.stats.max);
        AddValue(fd, "Hausdorff", std::max(toLevel.stats.max, toInput.stats.max));
      }
      catch (const std::exception& e)
      {
        vtkErrorMacro("Distance of level " << i << " failed: " << e.what());
        return 0;
      }
      this->UpdateProgress(0.8 + 0.2 * static_cast<double>(i + 1) / levels.size());
    }
    output->SetBlock(static_cast<unsigned int>(i), block);
    char name[64];
    std::snprintf(name, sizeof name, "Level %zu (keep %g)", i, this->Levels[i]);
    output->GetMetaData(static_cast<unsigned int>(i))->Set(vtkCompositeDataSet::NAME(), name);
    if (r.targetNotReached && this->MaximumError < 0)
    {
      vtkWarningMacro("Level " << i << " (keep " << this->Levels[i] << "): face target not "
                               << "reached, stopped at " << r.mesh.triangles.size()
                               << " faces (no valid collapse left; see "
                                  "vtkFeaturePreservingDecimate's TopologyFaceFloor).");
    }
  }
  // The summary getters of the superclass describe the coarsest level.
  const um::DecimateResult* coarsest = &levels.front();
  for (const um::DecimateResult& r : levels)
  {
    coarsest = r.collapses > coarsest->collapses ? &r : coarsest;
  }
  this->NumberOfCollapses = static_cast<vtkIdType>(coarsest->collapses);
  this->MeanVertexCost = coarsest->meanVertexCost;
  this->NumberOfVirtualPairs = static_cast<vtkIdType>(coarsest->virtualPairs);
  this->NumberOfVirtualCollapses = static_cast<vtkIdType>(coarsest->virtualCollapses);
  this->NumberOfFeatureEdges = static_cast<vtkIdType>(coarsest->lineEdges);
  this->NumberOfLineCorners = static_cast<vtkIdType>(coarsest->lineCorners);
  this->TargetNotReached = coarsest->targetNotReached;
  return 1;
}

void vtkFeaturePreservingLODChain::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Levels:";
  for (const double f : this->Levels)
  {
    os << " " << f;
  }
  os << "\n";
  os << indent << "ComputeErrors: " << this->ComputeErrors << "\n";
}
