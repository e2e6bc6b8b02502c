// One source for each default: every option of the VTK classes (the four filters, the LOD chain,
// the LAS reader, the glb writer and the tiled pipeline) must start at the default of its core
// options struct (the plugin XML is compared with these same getters by
// Testing/Python/TestPluginDefaults.py). A property with no core counterpart is listed with the
// reason and its value is still checked, so the list cannot go stale silently; and every
// property the class prints in PrintSelf must be listed, so a new property cannot be forgotten.
#include "vtkFeaturePreservingDecimate.h"
#include "vtkFeaturePreservingLODChain.h"
#include "vtkHausdorffCompare.h"
#include "vtkPoissonSurface.h"
#include "vtkStructureTensorFeatures.h"
#include "vtkUrbanMeshLASReader.h"
#include "vtkUrbanMeshTiledPipeline.h"
#ifdef URBANMESH_HAVE_GLTF_WRITER
#include "vtkUrbanMeshGLTFWriter.h"
#endif

#include "vtkDataObject.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPolyDataAlgorithm.h"
#include "vtkAlgorithm.h"
#include "vtkObject.h"

#include "umDecimate.h"
#include "umDecimateFeatureEdges.h"
#include "umFeatureLines.h"
#include "umFeatureMeasures.h"
#include "umHausdorff.h"
#include "umLas.h"
#include "umNormalEstimation.h"
#include "umScreenedPoisson.h"
#include "umStructureTensorFeatures.h"
#include "umTiledPipeline.h"
#ifdef URBANMESH_HAVE_GLTF_WRITER
#include "umGlb.h"
#endif

#include <cstdlib>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
struct Checker
{
  std::string Filter;
  std::set<std::string> Seen;
  int Failures = 0;

  template <typename A, typename B>
  void Same(const std::string& name, const A& vtkValue, const B& coreValue)
  {
    this->Seen.insert(name);
    if (!(vtkValue == static_cast<A>(coreValue)))
    {
      std::cerr << "FAILED: " << this->Filter << "::" << name << " is " << vtkValue
                << " in the VTK class, " << coreValue << " in the core options\n";
      ++this->Failures;
    }
  }

  // No core counterpart: the reason is part of the record, the value is still checked.
  template <typename A>
  void AdapterOnly(const std::string& name, const A& vtkValue, const A& expected, const char* why)
  {
    this->Seen.insert(name);
    if (!(vtkValue == expected))
    {
      std::cerr << "FAILED: " << this->Filter << "::" << name << " is " << vtkValue << ", expected "
                << expected << " (" << why << ")\n";
      ++this->Failures;
    }
  }

  void Result(const std::string& name) { this->Seen.insert(name); }

  // Every "Name:" line that PrintSelf writes at its own indent and `base` (an instance of the
  // VTK superclass it derives from; default vtkPolyDataAlgorithm) does not.
  void AllPrintedAreListed(vtkObject* filter, vtkObject* base = nullptr)
  {
    vtkNew<vtkPolyDataAlgorithm> polyDataAlgorithm;
    if (!base)
    {
      base = polyDataAlgorithm;
    }
    auto names = [](vtkObject* o)
    {
      std::ostringstream os;
      o->PrintSelf(os, vtkIndent());
      std::set<std::string> out;
      std::istringstream in(os.str());
      for (std::string line; std::getline(in, line);)
      {
        const auto colon = line.find(':');
        if (!line.empty() && line[0] != ' ' && colon != std::string::npos)
        {
          out.insert(line.substr(0, colon));
        }
      }
      return out;
    };
    const std::set<std::string> inherited = names(base);
    for (const std::string& name : names(filter))
    {
      if (!inherited.count(name) && !this->Seen.count(name))
      {
        std::cerr << "FAILED: " << this->Filter << " prints " << name
                  << " but TestDefaults does not compare it with the core\n";
        ++this->Failures;
      }
    }
  }
};

int Orientation(um::NormalOrientation o)
{
  switch (o)
  {
    case um::NormalOrientation::Auto:
      return vtkPoissonSurface::AUTO;
    case um::NormalOrientation::Up:
      return vtkPoissonSurface::UP;
    case um::NormalOrientation::Viewpoint:
      return vtkPoissonSurface::VIEWPOINT;
    case um::NormalOrientation::Propagate:
      return vtkPoissonSurface::PROPAGATE;
  }
  return -1;
}

int Poisson()
{
  vtkNew<vtkPoissonSurface> f;
  const um::PoissonOptions p;
  const um::NormalOptions n;
  Checker c{ "vtkPoissonSurface" };
  c.Same("Depth", f->GetDepth(), p.depth);
  c.Same("SamplesPerNode", f->GetSamplesPerNode(), p.samplesPerNode);
  c.Same("PointWeight", f->GetPointWeight(), p.pointWeight);
  c.Same("Scale", f->GetScale(), p.scale);
  c.Same("OutputNormals", f->GetOutputNormals(), p.outputNormals);
  c.Same("NumberOfThreads", f->GetNumberOfThreads(), p.threads);
  c.Same("NumberOfThreads (normals)", f->GetNumberOfThreads(), n.threads);
  c.Same("NormalNeighbours", f->GetNormalNeighbours(), n.neighbours);
  c.Same("NormalOrientation", f->GetNormalOrientation(), Orientation(n.orientation));
  const double* vp = f->GetViewpoint();
  c.Same("Viewpoint", um::Vec3(vp[0], vp[1], vp[2]), n.viewpoint);
  c.Same("UseViewpoint", f->GetUseViewpoint(), n.viewpointKnown);
  c.AdapterOnly("UseInputNormals", f->GetUseInputNormals(), true,
    "the core takes whatever normals it is given; using the input's is the adapter's choice");
  c.AdapterOnly("RepairNormals", f->GetRepairNormals(), true,
    "the adapter decides whether given normals go through um::orientNormals");
  c.AdapterOnly("NormalsArrayName", std::string(f->GetNormalsArrayName()), std::string("Normals"),
    "a VTK array lookup; the core sees normals as a vector");
  c.AdapterOnly("TrimDistance", f->GetTrimDistance(), 0.0,
    "um::trimBySampleDistance has no default distance: the adapter calls it only when > 0");
  c.AllPrintedAreListed(f);
  return c.Failures;
}

int Features()
{
  vtkNew<vtkStructureTensorFeatures> f;
  const um::FeatureOptions o;
  Checker c{ "vtkStructureTensorFeatures" };
  c.Same("NumberOfScales", f->GetNumberOfScales(), static_cast<int>(o.scales.size()));
  for (int i = 0; i < f->GetNumberOfScales() && i < static_cast<int>(o.scales.size()); ++i)
  {
    c.Same("Scales", f->GetScale(i), o.scales[i]);
  }
  c.Same("MeanSpacing", f->GetMeanSpacing(), o.meanSpacing);
  c.Same("SpacingNeighbours", f->GetSpacingNeighbours(), o.spacingNeighbours);
  c.Same("K", f->GetK(), o.k);
  c.Same("ThresholdMode", f->GetThresholdMode(),
    o.mode == um::ThresholdMode::Relative ? vtkStructureTensorFeatures::RELATIVE
                                          : vtkStructureTensorFeatures::ABSOLUTE);
  c.Same("GradientThreshold", f->GetGradientThreshold(), o.gradientThreshold);
  c.Same("ResponseThreshold", f->GetResponseThreshold(), o.responseThreshold);
  c.Same(
    "RelativeGradientThreshold", f->GetRelativeGradientThreshold(), o.relativeGradientThreshold);
  c.Same(
    "RelativeResponseThreshold", f->GetRelativeResponseThreshold(), o.relativeResponseThreshold);
  c.Same("NumberOfThreads", f->GetNumberOfThreads(), o.threads);
  const um::FeatureLineOptions l;
  c.Same("CreaseAngle", f->GetCreaseAngle(), l.creaseAngle);
  c.Same("CreaseScale", f->GetCreaseScale(), l.creaseScale);
  c.Same("MinimumLineLength", f->GetMinimumLineLength(), l.minLineLength);
  c.Same("CornerAngle", f->GetCornerAngle(), l.cornerAngle);
  c.AdapterOnly("ExtractFeatureLines", f->GetExtractFeatureLines(), vtkTypeBool(1),
    "whether the adapter calls um::extractFeatureLines for output port 1");
  c.Result("UsedMeanSpacing");
  c.Result("NumberOfFeatures");
  c.Result("NumberOfFeatureLines");
  c.Result("NumberOfFeatureLineEdges");
  c.Result("NumberOfCorners");
  c.AllPrintedAreListed(f);
  return c.Failures;
}

// The decimator's properties, also those the LOD chain inherits.
void DecimateProperties(Checker& c, vtkFeaturePreservingDecimate* f)
{
  const um::DecimateOptions o;
  c.Same("TargetReduction", f->GetTargetReduction(), o.targetReduction);
  c.Same("TargetNumberOfFaces", f->GetTargetNumberOfFaces(), o.targetFaces);
  c.Same("MaximumError", f->GetMaximumError(), o.maxError);
  int penalty = -1;
  switch (o.penalty)
  {
    case um::FeaturePenalty::Additive:
      penalty = vtkFeaturePreservingDecimate::ADDITIVE;
      break;
    case um::FeaturePenalty::Multiplicative:
      penalty = vtkFeaturePreservingDecimate::MULTIPLICATIVE;
      break;
    case um::FeaturePenalty::Lock:
      penalty = vtkFeaturePreservingDecimate::LOCK;
      break;
    case um::FeaturePenalty::Lines:
      penalty = vtkFeaturePreservingDecimate::LINES;
      break;
  }
  c.Same("FeaturePenalty", f->GetFeaturePenalty(), penalty);
  c.Same("PenaltyScale", f->GetPenaltyScale(), o.penaltyScale);
  c.Same("PenaltyReference", f->GetPenaltyReference(),
    o.penaltyReference == um::PenaltyReference::Current ? vtkFeaturePreservingDecimate::CURRENT_COST
                                                        : vtkFeaturePreservingDecimate::INPUT_COST);
  c.Same("FeatureSnap", f->GetFeatureSnap(), o.featureSnap);
  c.Same("FeatureWeight", f->GetFeatureWeight(), o.featureWeight);
  c.Same("LockedArrayName", f->GetLockedArrayName() == nullptr, o.lockedMask.empty());
  c.Same("VirtualPairDistance", f->GetVirtualPairDistance(), o.virtualPairDistance);
  c.Same("AreaWeighting", f->GetAreaWeighting(), o.areaWeighting);
  c.Same("PreventNonManifold", f->GetPreventNonManifold(), o.preventNonManifold);
  c.Same("CutHandles", f->GetCutHandles(), o.cutHandles);
  c.Same("MaximumNormalDeviation", f->GetMaximumNormalDeviation(), o.maxNormalDeviationDeg);
  c.Same("MinimumTriangleQuality", f->GetMinimumTriangleQuality(), o.minTriangleQuality);
  c.Same("MaximumValence", f->GetMaximumValence(), o.maxValence);
  c.Same("BoundaryConstraints", f->GetBoundaryConstraints(), o.boundaryConstraints);
  c.Same("BoundaryWeight", f->GetBoundaryWeight(), o.boundaryWeight);
  c.Same("LockBoundary", f->GetLockBoundary(), o.lockBoundary);
  c.Same("PreserveTopology", f->GetPreserveTopology(), o.preserveTopology);
  c.Same("NumberOfThreads", f->GetNumberOfThreads(), o.threads);
  c.Same("CostFunction", f->GetCostFunction(),
    o.cost == um::DecimateCost::GarlandHeckbert ? vtkFeaturePreservingDecimate::GARLAND_HECKBERT
      : o.ltTwoRing                             ? vtkFeaturePreservingDecimate::LINDSTROM_TURK
                    : vtkFeaturePreservingDecimate::LINDSTROM_TURK_LAZY);
  c.Same("FeatureEdgeWeight", f->GetFeatureEdgeWeight(), o.featureEdgeWeight);
  c.Same("LockLineEnds", f->GetLockLineEnds(), o.lockLineEnds);
  c.Same("LineApexRadius", f->GetLineApexRadius(), o.lineApexRadius);
  c.Same("FitIterations", f->GetFitIterations(), o.fitIterations);
  c.Same("FitFeatureWeight", f->GetFitFeatureWeight(), o.fitFeatureWeight);
  c.Same("FitNormalWeight", f->GetFitNormalWeight(), o.fitNormalWeight);
  c.AdapterOnly("FeatureAngle", f->GetFeatureAngle(), 30.0,
    "the adapter derives feature edges from the mask when no FeatureLines input is given");
  c.AdapterOnly("MinimumLineEdges", f->GetMinimumLineEdges(), 5,
    "the adapter's filter of the feature edges it derives from the mask");
  const um::FeatureEdgeOptions fe;
  c.Same("FeatureEdgeMask", f->GetFeatureEdgeMask(),
    fe.mask == um::FeatureEdgeMask::Both ? vtkFeaturePreservingDecimate::FEATURE_EDGES_BOTH_ENDS
      : fe.mask == um::FeatureEdgeMask::One
      ? vtkFeaturePreservingDecimate::FEATURE_EDGES_ONE_END
      : vtkFeaturePreservingDecimate::FEATURE_EDGES_ALL_SHARP);
  c.AdapterOnly("LineEdgeBudget", f->GetLineEdgeBudget(), 0.0,
    "the adapter turns it into FeatureEdgeOptions::maxEdges (0: no cap) with the face target");
  c.AdapterOnly("MinimumComponentFaces", f->GetMinimumComponentFaces(), vtkIdType(0),
    "the adapter calls um::dropSmallComponents before decimating only when > 1");
  vtkInformation* mask = f->GetInputArrayInformation(0);
  c.AdapterOnly("FeatureMask", std::string(mask->Get(vtkDataObject::FIELD_NAME())),
    std::string("IsFeature"), "the array name; the core takes the mask as bytes");
  c.AdapterOnly("FeatureMask association", mask->Get(vtkDataObject::FIELD_ASSOCIATION()),
    static_cast<int>(vtkDataObject::FIELD_ASSOCIATION_POINTS), "one mask value per vertex");
  c.Result("NumberOfCollapses");
  c.Result("MeanVertexCost");
  c.Result("NumberOfVirtualPairs");
  c.Result("NumberOfVirtualCollapses");
  for (const char* result : { "NumberOfFeatureEdges", "NumberOfLineCorners",
         "NumberOfLineVerticesMoved", "TargetNotReached", "NumberOfComponentsAtStop",
         "NumberOfClosedComponentsAtStop", "NumberOfHandlesAtStop", "TopologyFaceFloor",
         "NumberOfDroppedComponents", "NumberOfHandleCuts", "NumberOfFitMoved" })
  {
    c.Result(result);
  }
}

int Decimate()
{
  vtkNew<vtkFeaturePreservingDecimate> f;
  Checker c{ "vtkFeaturePreservingDecimate" };
  DecimateProperties(c, f);
  c.AllPrintedAreListed(f);
  return c.Failures;
}

int LODChain()
{
  vtkNew<vtkFeaturePreservingLODChain> f;
  Checker c{ "vtkFeaturePreservingLODChain" };
  DecimateProperties(c, f);
  std::ostringstream levels;
  for (int i = 0; i < f->GetNumberOfLevels(); ++i)
  {
    levels << (i ? " " : "") << f->GetLevel(i);
  }
  c.AdapterOnly("Levels", levels.str(), std::string("0.1 0.03 0.01"),
    "um::decimateChain takes the levels as an argument; `urbanmesh lod --levels` has the same");
  c.AdapterOnly("ComputeErrors", f->GetComputeErrors(), true,
    "the adapter measures each level against the input with um::oneSidedDistance");
  c.AllPrintedAreListed(f);
  return c.Failures;
}

std::string Join(const double* v, int n)
{
  std::ostringstream os;
  for (int i = 0; i < n; ++i)
  {
    os << (i ? " " : "") << v[i];
  }
  return os.str();
}

int LASReader()
{
  vtkNew<vtkUrbanMeshLASReader> f;
  const um::las::ReadOptions o;
  Checker c{ "vtkUrbanMeshLASReader" };
  c.Same("Classes", f->GetClasses() == nullptr, o.classes.empty());
  c.Same("UseBounds", f->GetUseBounds(), o.useBounds);
  const double core[6] = { o.boundsMin[0], o.boundsMax[0], o.boundsMin[1], o.boundsMax[1],
    o.boundsMin[2], o.boundsMax[2] };
  c.Same("Bounds", Join(f->GetBounds(), 6), Join(core, 6));
  c.AdapterOnly("Recentre", f->GetRecentre(), true,
    "the core reads absolute doubles; the adapter stores float32 points around an origin");
  c.AdapterOnly("FileName", f->GetFileName() == nullptr, true, "no file until one is given");
  for (const char* result : { "Offset", "CRS", "HeaderPointCount", "PointFormat" })
  {
    c.Result(result);
  }
  c.AllPrintedAreListed(f);
  return c.Failures;
}

int TiledPipeline()
{
  vtkNew<vtkUrbanMeshTiledPipeline> f;
  const um::tiles::TiledPipelineOptions o;
  Checker c{ "vtkUrbanMeshTiledPipeline" };
  c.Same("TileSize", f->GetTileSize(), o.tiling.tileSize);
  c.Same("TilePoints", static_cast<std::int64_t>(f->GetTilePoints()), o.tiling.pointsPerTile);
  c.Same("TileMargin", f->GetTileMargin(), o.tiling.margin);
  c.Same("SeamWindowReach", f->GetSeamWindowReach(), o.seamWindowReach);
  c.Same("Depth", f->GetDepth(), o.poisson.depth);
  c.Same("Keep", f->GetKeep(), o.keep);
  c.Same("TargetFaces", static_cast<std::int64_t>(f->GetTargetFaces()), o.targetFaces);
  c.Same("TrimDistance", f->GetTrimDistance(), o.trimDistance);
  c.Same("Features", f->GetFeatures(), o.features);
  c.Same("Threads", f->GetThreads(), o.poisson.threads);
  c.Same("Threads (features)", f->GetThreads(), o.featureOptions.threads);
  c.Same("Threads (decimate)", f->GetThreads(), o.decimate.threads);
  c.AdapterOnly("Verbose", f->GetVerbose(), false, "the adapter's log of the core's stages");
  c.AdapterOnly("InputFileName", f->GetInputFileName() == nullptr, true, "given by the caller");
  c.AdapterOnly("OutputFileName", f->GetOutputFileName() == nullptr, true, "given by the caller");
  c.AdapterOnly("TileDirectory", f->GetTileDirectory() == nullptr, true, "off unless given");
  c.AdapterOnly("ScratchDirectory", f->GetScratchDirectory() == nullptr, true,
    "next to the output unless given");
  for (const char* result :
    { "Controller", "ParallelMode", "NumberOfProcesses", "TilesRun", "TilesRunHere", "TilesSkipped",
      "CroppedFaces", "GlobalTargetFaces", "FinalFaces", "FinalVertices", "SeamBoundaryEdges",
      "TilesX", "TilesY", "OriginX", "OriginY", "TileEdge" })
  {
    c.Result(result);
  }
  c.AllPrintedAreListed(f);
  return c.Failures;
}

#ifdef URBANMESH_HAVE_GLTF_WRITER
int GLTFWriter()
{
  vtkNew<vtkUrbanMeshGLTFWriter> f;
  const um::GlbOptions o;
  Checker c{ "vtkUrbanMeshGLTFWriter" };
  c.AdapterOnly("Draco", f->GetDraco(), true,
    "ParaView's export is for the web: compressed unless turned off, while um::writeGlb and "
    "`urbanmesh export` write plain float32 unless asked (GlbOptions::draco false)");
  c.Same("PositionTolerance", f->GetPositionTolerance(), o.positionTolerance);
  c.Same("Quantize", f->GetQuantize(), o.quantize);
  c.AdapterOnly("WriteNormals", f->GetWriteNormals(), true,
    "whether the adapter fills GlbMesh::normals from the point data");
  c.AdapterOnly("ColorArrayName", f->GetColorArrayName() == nullptr, true,
    "whether the adapter fills GlbMesh::colors from a point array");
  c.AdapterOnly("ColorRange", Join(f->GetColorRange(), 2), std::string("0 0"),
    "the adapter's mapping of a scalar array to colours (0 0: the array's range)");
  c.AdapterOnly("FileName", f->GetFileName() == nullptr, true, "given by the caller");
  c.Result("Origin");
  vtkNew<vtkAlgorithm> base;
  c.AllPrintedAreListed(f, base);
  return c.Failures;
}
#endif

int Hausdorff()
{
  vtkNew<vtkHausdorffCompare> f;
  const um::DistanceOptions o;
  Checker c{ "vtkHausdorffCompare" };
  c.Same("NumberOfFaceSamples", f->GetNumberOfFaceSamples(), o.faceSamples);
  c.Same("FaceSampleDensity", f->GetFaceSampleDensity(), o.faceSampleDensity);
  c.Same("Seed", static_cast<std::uint64_t>(f->GetSeed()), o.seed);
  c.Same("NumberOfThreads", f->GetNumberOfThreads(), o.threads);
  c.AdapterOnly("Direction", f->GetDirection(), static_cast<int>(vtkHausdorffCompare::SYMMETRIC),
    "the core has one call per direction (oneSidedDistance, hausdorffDistance): the thesis "
    "samples the reference only, but both directions bound the Hausdorff distance");
  const um::FeatureMeasureOptions m;
  c.Same("Spacing", f->GetSpacing(), m.spacing);
  c.Same("ReferenceCreaseAngle", f->GetReferenceCreaseAngle(), m.referenceCreaseAngle);
  c.Same("ComparedCreaseAngle", f->GetComparedCreaseAngle(), m.comparedCreaseAngle);
  c.Same("CreaseAngleRadius", f->GetCreaseAngleRadius(), m.angleRadius);
  c.Same("RecallTolerance", f->GetRecallTolerance(), m.recallTolerance);
  c.AdapterOnly("ComputeFeatureMeasures", f->GetComputeFeatureMeasures(), vtkTypeBool(1),
    "whether the adapter calls the um_measures core at all");
  c.AdapterOnly("FeatureArrayName", std::string(f->GetFeatureArrayName()), std::string("IsFeature"),
    "a VTK array lookup; the core takes the marked vertices as bytes");
  c.Result("CreaseRecall");
  c.Result("NormalDeviationMean");
  c.Result("Hausdorff");
  c.Result("CompressionRatio");
  c.AllPrintedAreListed(f);
  return c.Failures;
}
} // namespace

int TestDefaults(int, char*[])
{
  int failures =
    Poisson() + Features() + Decimate() + LODChain() + Hausdorff() + LASReader() + TiledPipeline();
#ifdef URBANMESH_HAVE_GLTF_WRITER
  failures += GLTFWriter();
#endif
  if (failures)
  {
    std::cerr << failures << " defaults disagree\n";
    return EXIT_FAILURE;
  }
  std::cout << "VTK class defaults agree with the core options\n";
  return EXIT_SUCCESS;
}
