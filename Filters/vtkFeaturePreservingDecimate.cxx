#include "vtkFeaturePreservingDecimate.h"

#include "vtkUrbanMeshConvert.h"

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include "umDecimate.h"
#include "umDecimateFeatureEdges.h"
#include "umDecimateTopology.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkFeaturePreservingDecimate);

vtkFeaturePreservingDecimate::vtkFeaturePreservingDecimate()
{
  this->SetNumberOfInputPorts(2);
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "IsFeature");
}

vtkFeaturePreservingDecimate::~vtkFeaturePreservingDecimate()
{
  this->SetLockedArrayName(nullptr);
}

namespace
{
// The mask array must be numeric with one component and one value per point.
bool CheckMask(vtkAbstractArray* array, vtkIdType nPoints, const char* what, std::string& error)
{
  if (!vtkDataArray::SafeDownCast(array))
  {
    error = std::string(what) + " '" + (array->GetName() ? array->GetName() : "") +
      "' is not a numeric array";
    return false;
  }
  if (array->GetNumberOfComponents() != 1)
  {
    error = std::string(what) + " '" + array->GetName() + "' has " +
      std::to_string(array->GetNumberOfComponents()) + " components, 1 is needed";
    return false;
  }
  if (array->GetNumberOfTuples() != nPoints)
  {
    error = std::string(what) + " '" + array->GetName() + "' does not have one value per point";
    return false;
  }
  return true;
}

}

int vtkFeaturePreservingDecimate::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkFeaturePreservingDecimate::PrepareDecimation(vtkInformationVector** inputVector,
  um::TriangleMesh& mesh, um::DecimateOptions& options, std::size_t& inputFaces)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  std::string error;
  if (!vtkUrbanMeshConvert::ToTriangleMesh(input, mesh, error, this->NumberOfThreads))
  {
    vtkErrorMacro("Cannot decimate: " << error << ".");
    return 0;
  }
  const vtkIdType nPoints = input->GetNumberOfPoints();
  inputFaces = mesh.triangles.size();

  // NONE: no mask, so no penalty (the core has no "none"; its default, Lines, would refuse
  // virtual pairs). The branches below set the other modes.
  options.penalty = um::FeaturePenalty::Additive;
  options.targetReduction = this->TargetReduction;
  options.targetFaces = this->TargetNumberOfFaces;
  options.maxError = this->MaximumError;
  vtkPolyData* lines =
    this->GetNumberOfInputConnections(1) > 0 ? vtkPolyData::GetData(inputVector[1], 0) : nullptr;
  if (this->FeaturePenalty == LINES && lines)
  {
    // The feature lines' consecutive point ids are the feature edges.
    vtkCellArray* cells = lines->GetLines();
    vtkIdType npts = 0;
    const vtkIdType* ids = nullptr;
    for (cells->InitTraversal(); cells->GetNextCell(npts, ids);)
    {
      for (vtkIdType k = 0; k + 1 < npts; ++k)
      {
        if (ids[k] < 0 || ids[k] >= nPoints || ids[k + 1] < 0 || ids[k + 1] >= nPoints)
        {
          vtkErrorMacro("The FeatureLines input has point id "
            << std::max(ids[k], ids[k + 1]) << ", outside the mesh's " << nPoints
            << " points: its point ids must index the points of input 0.");
          return 0;
        }
        options.featureEdges.push_back(
          { static_cast<std::int32_t>(ids[k]), static_cast<std::int32_t>(ids[k + 1]) });
      }
    }
    options.penalty = um::FeaturePenalty::Lines;
  }
  else if (this->FeaturePenalty != NONE)
  {
    vtkAbstractArray* mask = this->GetInputAbstractArrayToProcess(0, inputVector);
    vtkInformation* selection = this->GetInputArrayInformation(0);
    const bool unnamed = !selection || !selection->Has(vtkDataObject::FIELD_NAME()) ||
      !*selection->Get(vtkDataObject::FIELD_NAME());
    if (!mask && unnamed)
    {
      // No selection (e.g. a pvpython proxy made before its input ran): the documented default.
      mask = input->GetPointData()->GetAbstractArray("IsFeature");
    }
    const char* selected = unnamed ? "IsFeature" : selection->Get(vtkDataObject::FIELD_NAME());
    // All Sharp takes every sharp edge and does not read the mask.
    const bool maskUnused =
      this->FeaturePenalty == LINES && this->FeatureEdgeMask == FEATURE_EDGES_ALL_SHARP;
    if (!mask && !maskUnused && this->FeaturePenalty == LINES &&
      std::string(selected) == "IsFeature")
    {
      // LINES (the default) on a mesh with no feature mask (not run through
      // vtkStructureTensorFeatures): no lines, the plain cost. Lines from the dihedral angle
      // alone were tried: on a Poisson surface (ahn3_00717, depth 8, 5%) its noise gave 5,719
      // edges and 1,875 corners at 30 degrees, the target was missed (4,099 faces for 1,544)
      // and the mean distance was 2.7x the plain cost's; 60 degrees still 1.4x. A mask named
      // otherwise that is missing stays an error (a typo must not go unnoticed).
      options.penalty = um::FeaturePenalty::Lines;
    }
    else if (!mask && !maskUnused)
    {
      vtkInformation* info = this->GetInputArrayInformation(0);
      const char* name = info && info->Has(vtkDataObject::FIELD_NAME())
        ? info->Get(vtkDataObject::FIELD_NAME())
        : "(none)";
      vtkErrorMacro("The feature mask point array '"
        << name
        << "' was not found: run vtkStructureTensorFeatures first, select another array, "
           "or set FeaturePenalty to NONE for plain QEM.");
      return 0;
    }
    else
    {
      if (mask && !CheckMask(mask, nPoints, "The feature mask", error))
      {
        vtkErrorMacro(<< error << ".");
        return 0;
      }
      if (mask)
      {
        options.featureMask = vtkUrbanMeshConvert::ToMask(vtkDataArray::SafeDownCast(mask));
      }
      options.penalty = this->FeaturePenalty == ADDITIVE ? um::FeaturePenalty::Additive
        : this->FeaturePenalty == MULTIPLICATIVE         ? um::FeaturePenalty::Multiplicative
        : this->FeaturePenalty == LOCK                   ? um::FeaturePenalty::Lock
                                                         : um::FeaturePenalty::Lines;
      if (this->FeaturePenalty == LINES)
      {
        um::FeatureEdgeOptions fe;
        fe.angleDeg = this->FeatureAngle;
        fe.minEdges = this->MinimumLineEdges;
        if (this->LineEdgeBudget > 0)
        {
          const double targetFaces = this->TargetNumberOfFaces >= 0
            ? static_cast<double>(this->TargetNumberOfFaces)
            : (1.0 - this->TargetReduction) * static_cast<double>(mesh.triangles.size());
          fe.maxEdges = static_cast<std::size_t>(std::max(1.0, this->LineEdgeBudget * targetFaces));
        }
        fe.mask = this->FeatureEdgeMask == FEATURE_EDGES_ALL_SHARP ? um::FeatureEdgeMask::None
          : this->FeatureEdgeMask == FEATURE_EDGES_ONE_END         ? um::FeatureEdgeMask::One
                                                                   : um::FeatureEdgeMask::Both;
        // The mask stays: the LINES collapses ignore it, the final fit's feature weight reads it.
        options.featureEdges = um::dihedralFeatureEdges(mesh, options.featureMask, fe);
      }
    }
  }
  // "(none)" is what ParaView's array list offers for no selection.
  if (this->LockedArrayName && *this->LockedArrayName &&
    std::string(this->LockedArrayName) != "(none)")
  {
    vtkAbstractArray* locked = input->GetPointData()->GetAbstractArray(this->LockedArrayName);
    if (!locked)
    {
      vtkErrorMacro(
        "The locked-vertex point array '" << this->LockedArrayName << "' was not found.");
      return 0;
    }
    if (!CheckMask(locked, nPoints, "The locked-vertex array", error))
    {
      vtkErrorMacro(<< error << ".");
      return 0;
    }
    options.lockedMask = vtkUrbanMeshConvert::ToMask(vtkDataArray::SafeDownCast(locked));
  }
  options.penaltyScale = this->PenaltyScale;
  options.cost = this->CostFunction == GARLAND_HECKBERT ? um::DecimateCost::GarlandHeckbert
                                                        : um::DecimateCost::LindstromTurk;
  options.ltTwoRing = this->CostFunction != LINDSTROM_TURK_LAZY;
  options.featureSnap = this->FeatureSnap;
  options.penaltyReference = this->PenaltyReference == INPUT_COST ? um::PenaltyReference::Input
                                                                  : um::PenaltyReference::Current;
  options.featureWeight = this->FeatureWeight;
  options.virtualPairDistance = this->VirtualPairDistance;
  options.areaWeighting = this->AreaWeighting;
  options.preventNonManifold = this->PreventNonManifold;
  options.cutHandles = this->CutHandles;
  options.maxNormalDeviationDeg = this->MaximumNormalDeviation;
  options.minTriangleQuality = this->MinimumTriangleQuality;
  options.maxValence = this->MaximumValence;
  options.boundaryConstraints = this->BoundaryConstraints;
  options.boundaryWeight = this->BoundaryWeight;
  options.lockBoundary = this->LockBoundary;
  options.preserveTopology = this->PreserveTopology;
  options.threads = this->NumberOfThreads;
  options.featureEdgeWeight = this->FeatureEdgeWeight;
  options.lockLineEnds = this->LockLineEnds;
  options.lineApexRadius = this->LineApexRadius;
  options.fitIterations = this->FitIterations;
  options.fitFeatureWeight = this->FitFeatureWeight;
  options.fitNormalWeight = this->FitNormalWeight;
  options.progress = vtkUrbanMeshConvert::Progress(this);
  this->NumberOfDroppedComponents = 0;
  if (this->MinimumComponentFaces > 1)
  {
    const std::size_t before = mesh.triangles.size();
    this->NumberOfDroppedComponents = static_cast<vtkIdType>(
      um::dropSmallComponents(mesh, static_cast<std::size_t>(this->MinimumComponentFaces)));
    if (mesh.triangles.empty())
    {
      vtkErrorMacro("Every piece of the input has fewer than "
        << this->MinimumComponentFaces << " faces (MinimumComponentFaces).");
      return 0;
    }
    if (this->NumberOfDroppedComponents > 0 && options.targetFaces < 0)
    {
      // The budget stays a share of the whole input, not of what is left.
      options.targetFaces = static_cast<std::int64_t>(
        std::ceil(static_cast<double>(before) * (1.0 - this->TargetReduction)));
    }
  }
  return 1;
}

int vtkFeaturePreservingDecimate::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  this->NumberOfCollapses = 0;
  this->MeanVertexCost = 0;
  this->NumberOfVirtualPairs = 0;
  this->NumberOfVirtualCollapses = 0;
  this->NumberOfFeatureEdges = 0;
  this->NumberOfLineCorners = 0;
  this->NumberOfLineVerticesMoved = 0;
  this->NumberOfFitMoved = 0;

  um::TriangleMesh mesh;
  um::DecimateOptions options;
  std::size_t inputFaces = 0;
  if (!this->PrepareDecimation(inputVector, mesh, options, inputFaces))
  {
    return 0;
  }

  um::DecimateResult result;
  try
  {
    result = um::decimate(std::move(mesh), options);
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
  mesh = um::TriangleMesh(); // release the input copy before building the output

  FillOutput(input, result, output);
  this->NumberOfCollapses = static_cast<vtkIdType>(result.collapses);
  this->MeanVertexCost = result.meanVertexCost;
  this->NumberOfVirtualPairs = static_cast<vtkIdType>(result.virtualPairs);
  this->NumberOfVirtualCollapses = static_cast<vtkIdType>(result.virtualCollapses);
  this->NumberOfFeatureEdges = static_cast<vtkIdType>(result.lineEdges);
  this->NumberOfLineCorners = static_cast<vtkIdType>(result.lineCorners);
  this->NumberOfLineVerticesMoved = static_cast<vtkIdType>(result.lineVerticesMoved);
  this->NumberOfFitMoved = static_cast<vtkIdType>(result.fitMoved);
  this->TargetNotReached = result.targetNotReached;
  this->NumberOfHandleCuts = static_cast<vtkIdType>(result.handleCuts);
  this->NumberOfComponentsAtStop = this->NumberOfClosedComponentsAtStop = 0;
  this->NumberOfHandlesAtStop = this->TopologyFaceFloor = 0;
  if (result.targetNotReached && this->MaximumError < 0)
  {
    // Say what kept the target out of reach: with the topology kept, every piece and handle
    // costs faces (a closed piece at least 4, every handle at least 4 more).
    const um::SurfaceTopology topo = um::surfaceTopology(result.mesh);
    this->NumberOfComponentsAtStop = static_cast<vtkIdType>(topo.components);
    this->NumberOfClosedComponentsAtStop = static_cast<vtkIdType>(topo.closedComponents);
    this->NumberOfHandlesAtStop = static_cast<vtkIdType>(topo.genus);
    this->TopologyFaceFloor = static_cast<vtkIdType>(topo.minimumFaces);
    vtkWarningMacro("Face target not reached: stopped at "
      << result.mesh.triangles.size() << " faces, no valid collapse left. The output has "
      << topo.components << " connected pieces (" << topo.closedComponents
      << " closed, the smallest " << topo.smallestComponentFaces << " faces) and " << topo.genus
      << " handles, which PreserveTopology and PreventNonManifold keep; a surface "
      << "with that topology needs about " << topo.minimumFaces
      << " faces or more. Turn CutHandles on (or PreventNonManifold off) to let handles open, or "
      << "remove small pieces from the input (MinimumComponentFaces).");
  }
  return 1;
}

void vtkFeaturePreservingDecimate::FillOutput(
  vtkPolyData* input, const um::DecimateResult& result, vtkPolyData* output)
{
  vtkSmartPointer<vtkPolyData> decimated =
    vtkUrbanMeshConvert::NewPolyData(result.mesh, vtkUrbanMeshConvert::PointDataType(input));
  output->ShallowCopy(decimated);

  // Moved vertices get their data interpolated along the collapsed edge.
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  const vtkIdType nOut = output->GetNumberOfPoints();
  outPD->InterpolateAllocate(inPD, nOut);
  for (vtkIdType i = 0; i < nOut; ++i)
  {
    const auto a = static_cast<vtkIdType>(result.sourceA[i]);
    const auto b = static_cast<vtkIdType>(result.sourceB[i]);
    const double t = result.sourceT[i];
    if (a == b || t == 0.0)
    {
      outPD->CopyData(inPD, a, i);
    }
    else
    {
      outPD->InterpolateEdge(inPD, i, a, b, t);
    }
  }
}

void vtkFeaturePreservingDecimate::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  static const char* penalties[] = { "None", "Additive", "Multiplicative", "Lock", "Lines" };
  os << indent << "TargetReduction: " << this->TargetReduction << "\n";
  os << indent << "TargetNumberOfFaces: " << this->TargetNumberOfFaces << "\n";
  os << indent << "MaximumError: " << this->MaximumError << "\n";
  os << indent << "FeaturePenalty: " << penalties[this->FeaturePenalty] << "\n";
  os << indent << "PenaltyScale: " << this->PenaltyScale << "\n";
  os << indent << "FeatureSnap: " << this->FeatureSnap << "\n";
  os << indent << "CostFunction: "
     << (this->CostFunction == LINDSTROM_TURK           ? "LindstromTurk"
            : this->CostFunction == LINDSTROM_TURK_LAZY ? "LindstromTurkLazy"
                                                        : "GarlandHeckbert")
     << "\n";
  os << indent
     << "PenaltyReference: " << (this->PenaltyReference == INPUT_COST ? "InputCost" : "CurrentCost")
     << "\n";
  os << indent << "FeatureWeight: " << this->FeatureWeight << "\n";
  os << indent << "LockedArrayName: " << (this->LockedArrayName ? this->LockedArrayName : "(none)")
     << "\n";
  os << indent << "VirtualPairDistance: " << this->VirtualPairDistance << "\n";
  os << indent << "AreaWeighting: " << this->AreaWeighting << "\n";
  os << indent << "PreventNonManifold: " << this->PreventNonManifold << "\n";
  os << indent << "MaximumNormalDeviation: " << this->MaximumNormalDeviation << "\n";
  os << indent << "MinimumTriangleQuality: " << this->MinimumTriangleQuality << "\n";
  os << indent << "MaximumValence: " << this->MaximumValence << "\n";
  os << indent << "BoundaryConstraints: " << this->BoundaryConstraints << "\n";
  os << indent << "BoundaryWeight: " << this->BoundaryWeight << "\n";
  os << indent << "LockBoundary: " << this->LockBoundary << "\n";
  os << indent << "PreserveTopology: " << this->PreserveTopology << "\n";
  os << indent << "CutHandles: " << this->CutHandles << "\n";
  os << indent << "NumberOfHandleCuts: " << this->NumberOfHandleCuts << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "FeatureAngle: " << this->FeatureAngle << "\n";
  os << indent << "MinimumLineEdges: " << this->MinimumLineEdges << "\n";
  os << indent << "FeatureEdgeMask: " << this->FeatureEdgeMask << "\n";
  os << indent << "LineEdgeBudget: " << this->LineEdgeBudget << "\n";
  os << indent << "LockLineEnds: " << this->LockLineEnds << "\n";
  os << indent << "LineApexRadius: " << this->LineApexRadius << "\n";
  os << indent << "FitIterations: " << this->FitIterations << "\n";
  os << indent << "FitFeatureWeight: " << this->FitFeatureWeight << "\n";
  os << indent << "FitNormalWeight: " << this->FitNormalWeight << "\n";
  os << indent << "FeatureEdgeWeight: " << this->FeatureEdgeWeight << "\n";
  os << indent << "NumberOfFeatureEdges: " << this->NumberOfFeatureEdges << "\n";
  os << indent << "NumberOfLineCorners: " << this->NumberOfLineCorners << "\n";
  os << indent << "NumberOfLineVerticesMoved: " << this->NumberOfLineVerticesMoved << "\n";
  os << indent << "NumberOfFitMoved: " << this->NumberOfFitMoved << "\n";
  os << indent << "NumberOfCollapses: " << this->NumberOfCollapses << "\n";
  os << indent << "MeanVertexCost: " << this->MeanVertexCost << "\n";
  os << indent << "NumberOfVirtualPairs: " << this->NumberOfVirtualPairs << "\n";
  os << indent << "NumberOfVirtualCollapses: " << this->NumberOfVirtualCollapses << "\n";
  os << indent << "MinimumComponentFaces: " << this->MinimumComponentFaces << "\n";
  os << indent << "NumberOfDroppedComponents: " << this->NumberOfDroppedComponents << "\n";
  os << indent << "TargetNotReached: " << this->TargetNotReached << "\n";
  os << indent << "NumberOfComponentsAtStop: " << this->NumberOfComponentsAtStop << "\n";
  os << indent << "NumberOfClosedComponentsAtStop: " << this->NumberOfClosedComponentsAtStop
     << "\n";
  os << indent << "NumberOfHandlesAtStop: " << this->NumberOfHandlesAtStop << "\n";
  os << indent << "TopologyFaceFloor: " << this->TopologyFaceFloor << "\n";
}
