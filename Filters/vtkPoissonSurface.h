/**
 * @class   vtkPoissonSurface
 * @brief   screened Poisson surface reconstruction of a point cloud, trimmed to its samples
 *
 * Thesis section 4.2 (Kazhdan and Hoppe 2013). Input: a point cloud (any vtkPointSet), with or
 * without normals. Normals are the input's point normals (or the point array named
 * NormalsArrayName) when present and UseInputNormals is on; otherwise they are estimated by PCA
 * over NormalNeighbours nearest neighbours. RepairNormals replaces invalid input normals and
 * re-orients only those that disagree with their neighbourhood (a given normal that agrees with
 * its neighbours is never flipped); the signs that are missing come from a propagation over the
 * neighbour graph, seeded by the NormalOrientation rule where that rule is reliable: AUTO (the
 * default: VIEWPOINT when UseViewpoint; UP when the cloud looks airborne or closed; otherwise
 * PROPAGATE with an outward test), UP (near-horizontal surfaces with nothing above them face
 * up: airborne scans, the top of closed objects), VIEWPOINT (toward Viewpoint, a scanner
 * station), PROPAGATE (from each part's highest point). Documentation/PoissonSurface.md,
 * "Normal orientation", has the details and the measurements.
 *
 * The screened Poisson equation is solved on an adaptive octree of maximum Depth; SamplesPerNode,
 * PointWeight and Scale are the parameters of the thesis (and of PoissonRecon). The output is a
 * triangle mesh with point arrays `SampleDistance` (distance to the nearest input point),
 * `SampleDensity` and, with OutputNormals, `Normals` from the implicit function's gradient.
 * TrimDistance > 0 removes the faces whose vertices lie farther than that from every input
 * sample: airborne scans see roofs, not walls, and untrimmed Poisson closes them with invented
 * blobs.
 *
 * Coordinates far from the origin are recentred internally; the output is in place. Written in
 * the VTK-free core so that it runs inside ParaView (no PCL, no second VTK). The result is
 * identical, bit for bit, whatever NumberOfThreads.
 *
 * @sa vtkStructureTensorFeatures vtkFeaturePreservingDecimate
 */
#ifndef vtkPoissonSurface_h
#define vtkPoissonSurface_h

#include "UrbanMeshFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

class URBANMESHFILTERS_EXPORT vtkPoissonSurface : public vtkPolyDataAlgorithm
{
public:
  static vtkPoissonSurface* New();
  vtkTypeMacro(vtkPoissonSurface, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum NormalOrientationType
  {
    UP = 0,
    VIEWPOINT = 1,
    PROPAGATE = 2,
    AUTO = 3
  };

  ///@{
  /**
   * Maximum octree depth: the finest cells are (Scale x bounding cube) / 2^Depth. Default 8.
   */
  vtkSetClampMacro(Depth, int, 1, 12);
  vtkGetMacro(Depth, int);
  ///@}

  ///@{
  /**
   * An octree node is refined only while it holds more than this many samples, counted as
   * PCL's pcl::Poisson (PoissonRecon 4) counts them, so the same value gives about the same
   * octree depths as PCL; larger values smooth noisy data. Default 1.5.
   */
  vtkSetClampMacro(SamplesPerNode, double, 0.0, 1000.0);
  vtkGetMacro(SamplesPerNode, double);
  ///@}

  ///@{
  /**
   * Screening weight: how strongly the surface is pulled through the samples. Default 4.
   */
  vtkSetClampMacro(PointWeight, double, 0.0, 1000.0);
  vtkGetMacro(PointWeight, double);
  ///@}

  ///@{
  /**
   * Ratio of the reconstruction cube to the samples' bounding cube. Default 1.1.
   */
  vtkSetClampMacro(Scale, double, 1.0, 10.0);
  vtkGetMacro(Scale, double);
  ///@}

  ///@{
  /**
   * Output point normals from the gradient of the implicit function. Default off.
   */
  vtkSetMacro(OutputNormals, bool);
  vtkGetMacro(OutputNormals, bool);
  vtkBooleanMacro(OutputNormals, bool);
  ///@}

  ///@{
  /**
   * Use the input's normals when it has them. Default on. NormalsArrayName names a point array
   * to use when the input has no active normals (default "Normals").
   */
  vtkSetMacro(UseInputNormals, bool);
  vtkGetMacro(UseInputNormals, bool);
  vtkBooleanMacro(UseInputNormals, bool);
  vtkSetStringMacro(NormalsArrayName);
  vtkGetStringMacro(NormalsArrayName);
  ///@}

  ///@{
  /**
   * Repair input normals: replace zero/NaN ones, and re-orient those that disagree with their
   * neighbourhood (some airborne normals point down) by propagation from the ones that agree,
   * which are kept as given. Default on.
   */
  vtkSetMacro(RepairNormals, bool);
  vtkGetMacro(RepairNormals, bool);
  vtkBooleanMacro(RepairNormals, bool);
  ///@}

  ///@{
  /**
   * The rule that seeds the orientation of estimated normals and of repaired ones that have no
   * trusted neighbour (see the class description and Documentation/PoissonSurface.md).
   * Default AUTO. Viewpoint is the scanner position for VIEWPOINT, and for AUTO when
   * UseViewpoint is on (default off).
   */
  vtkSetClampMacro(NormalOrientation, int, UP, AUTO);
  vtkGetMacro(NormalOrientation, int);
  void SetNormalOrientationToUp() { this->SetNormalOrientation(UP); }
  void SetNormalOrientationToViewpoint() { this->SetNormalOrientation(VIEWPOINT); }
  void SetNormalOrientationToPropagate() { this->SetNormalOrientation(PROPAGATE); }
  void SetNormalOrientationToAuto() { this->SetNormalOrientation(AUTO); }
  vtkSetVector3Macro(Viewpoint, double);
  vtkGetVector3Macro(Viewpoint, double);
  vtkSetMacro(UseViewpoint, bool);
  vtkGetMacro(UseViewpoint, bool);
  vtkBooleanMacro(UseViewpoint, bool);
  ///@}

  ///@{
  /**
   * Neighbours used for PCA normals. Default 16.
   */
  vtkSetClampMacro(NormalNeighbours, int, 3, 256);
  vtkGetMacro(NormalNeighbours, int);
  ///@}

  ///@{
  /**
   * Remove faces whose vertices are all farther than this from every input sample (input
   * units); 0 (default) keeps the whole closed surface.
   */
  vtkSetClampMacro(TrimDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(TrimDistance, double);
  ///@}

  ///@{
  /**
   * Threads used; 0 (default) uses every core. Results do not depend on it.
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

protected:
  vtkPoissonSurface();
  ~vtkPoissonSurface() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Depth = 8;
  double SamplesPerNode = 1.5;
  double PointWeight = 4.0;
  double Scale = 1.1;
  bool OutputNormals = false;
  bool UseInputNormals = true;
  char* NormalsArrayName = nullptr;
  bool RepairNormals = true;
  int NormalOrientation = AUTO;
  double Viewpoint[3] = { 0.0, 0.0, 0.0 };
  bool UseViewpoint = false;
  int NormalNeighbours = 16;
  double TrimDistance = 0.0;
  int NumberOfThreads = 0;

private:
  vtkPoissonSurface(const vtkPoissonSurface&) = delete;
  void operator=(const vtkPoissonSurface&) = delete;
};

#endif
