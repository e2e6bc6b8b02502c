/**
 * @class   vtkStructureTensorFeatures
 * @brief   marks corners, edges and boundaries of facade elements (gradient structure tensor)
 *
 * Thesis section 4.3, after Chen et al. 2021. For every point: a confidence from the covariance
 * eigenvalues of its neighbourhood at several scales (eq. 4.2), the gradient of that confidence,
 * a smoothed 3x3 gradient structure tensor, the response R = e0 e1 e2 - K (e0 + e1 + e2)^3 and a
 * dual threshold (gradient and response) that makes it a feature; its class comes from the
 * tensor's eigenvalues. The core header umStructureTensorFeatures.h states the method equation by
 * equation.
 *
 * Input: any vtkPointSet (a mesh's vertices or a raw point cloud). Output: a vtkPolyData with the
 * input's points, cells (a vtkPolyData input is passed through; other point sets give one vertex
 * cell per point) and point data, plus the point arrays `Confidence`, `ConfidenceGradient`,
 * `TensorEigenvalues` (3 components, ascending), `FeatureResponse`, `FeatureClass` (uint8: 0 none,
 * 1 boundary, 2 edge, 3 corner) and `IsFeature` (uint8 mask, read by
 * vtkFeaturePreservingDecimate), and field data `MeanSpacing`, `GradientThreshold`,
 * `ResponseThreshold` (the values used).
 *
 * Output port 1, "FeatureLines" (when ExtractFeatureLines is on, the default, and the input is a
 * vtkPolyData with polygons): the feature vertices chained along mesh edges into thin crease
 * lines (um::extractFeatureLines, umFeatureLines.h states the method). A vtkPolyData that shares
 * the input's vtkPoints (same point ids as port 0, so each line segment is an edge of the input
 * mesh) with one polyline cell per line (from corner to corner; a closed line repeats its first
 * point), cell data `FeatureLineId` (int, the cell index), point data `IsCorner` (uint8: line
 * ends, junctions, sharp turns, kept detector corners) and `CreaseAngle` (float, degrees, the
 * angle between the two sides measured at CreaseScale spacings; 0 where not measured), and field
 * data `FeatureLineSpacing`. It is empty (points, no cells) for point clouds or when
 * ExtractFeatureLines is off.
 *
 * ThresholdMode RELATIVE (default) is unit-free: the same scan in millimetres or metres, or
 * moved to UTM coordinates, gives the same classes. ABSOLUTE uses GradientThreshold and
 * ResponseThreshold as given (the thesis: 2.25 and 25), whose meaning depends on units and density.
 *
 * The result is identical, bit for bit, whatever NumberOfThreads.
 */
#ifndef vtkStructureTensorFeatures_h
#define vtkStructureTensorFeatures_h

#include "UrbanMeshFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

class vtkPolyData;

#include <cstdint> // for the feature classes
#include <vector>  // for the scales

class URBANMESHFILTERS_EXPORT vtkStructureTensorFeatures : public vtkPolyDataAlgorithm
{
public:
  static vtkStructureTensorFeatures* New();
  vtkTypeMacro(vtkStructureTensorFeatures, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum ThresholdModeType
  {
    RELATIVE = 0,
    ABSOLUTE = 1
  };

  ///@{
  /**
   * Neighbourhood radii in units of the mean point spacing. Default 1.0, 1.5, 2.0 (thesis).
   */
  void SetNumberOfScales(int n);
  int GetNumberOfScales() const { return static_cast<int>(this->Scales.size()); }
  void SetScale(int i, double scale);
  double GetScale(int i) const;
  ///@}

  ///@{
  /**
   * Mean point spacing; 0 (default) measures it from the data with SpacingNeighbours nearest
   * neighbours (default 6).
   */
  vtkSetClampMacro(MeanSpacing, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MeanSpacing, double);
  vtkSetClampMacro(SpacingNeighbours, int, 1, 256);
  vtkGetMacro(SpacingNeighbours, int);
  ///@}

  ///@{
  /**
   * K of the response R = e0 e1 e2 - K (e0 + e1 + e2)^3. Default 0.04.
   */
  vtkSetClampMacro(K, double, 0.0, 1.0);
  vtkGetMacro(K, double);
  ///@}

  ///@{
  /**
   * RELATIVE (default, unit-free) or ABSOLUTE thresholds.
   */
  vtkSetClampMacro(ThresholdMode, int, RELATIVE, ABSOLUTE);
  vtkGetMacro(ThresholdMode, int);
  void SetThresholdModeToRelative() { this->SetThresholdMode(RELATIVE); }
  void SetThresholdModeToAbsolute() { this->SetThresholdMode(ABSOLUTE); }
  ///@}

  ///@{
  /**
   * ABSOLUTE mode thresholds T_G on the confidence gradient and T_M on the response.
   * Defaults 2.25 and 25 (thesis).
   */
  vtkSetMacro(GradientThreshold, double);
  vtkGetMacro(GradientThreshold, double);
  vtkSetMacro(ResponseThreshold, double);
  vtkGetMacro(ResponseThreshold, double);
  ///@}

  ///@{
  /**
   * RELATIVE mode thresholds (see umStructureTensorFeatures.h for their definition).
   */
  vtkSetMacro(RelativeGradientThreshold, double);
  vtkGetMacro(RelativeGradientThreshold, double);
  vtkSetMacro(RelativeResponseThreshold, double);
  vtkGetMacro(RelativeResponseThreshold, double);
  ///@}

  ///@{
  /**
   * Threads used; 0 (default) uses every core. Results do not depend on it.
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Feature lines on output port 1: on (default) or off.
   */
  vtkSetMacro(ExtractFeatureLines, vtkTypeBool);
  vtkGetMacro(ExtractFeatureLines, vtkTypeBool);
  vtkBooleanMacro(ExtractFeatureLines, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Smallest crease angle (degrees, between the two sides' normals) of a line vertex, measured
   * over CreaseScale mesh spacings around it. Defaults 25 and 2.
   */
  vtkSetClampMacro(CreaseAngle, double, 0.0, 180.0);
  vtkGetMacro(CreaseAngle, double);
  vtkSetClampMacro(CreaseScale, double, 0.1, 100.0);
  vtkGetMacro(CreaseScale, double);
  ///@}

  ///@{
  /**
   * Connected lines shorter than MinimumLineLength mesh spacings are dropped (default 6); a line
   * turning by CornerAngle degrees or more (default 60) has a corner there.
   */
  vtkSetClampMacro(MinimumLineLength, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MinimumLineLength, double);
  vtkSetClampMacro(CornerAngle, double, 0.0, 180.0);
  vtkGetMacro(CornerAngle, double);
  ///@}

  /**
   * After an update: the mean spacing used and how many points are features.
   */
  vtkGetMacro(UsedMeanSpacing, double);
  vtkGetMacro(NumberOfFeatures, vtkIdType);

  /**
   * After an update: number of feature lines, of their edges and of corner points (port 1).
   */
  vtkGetMacro(NumberOfFeatureLines, vtkIdType);
  vtkGetMacro(NumberOfFeatureLineEdges, vtkIdType);
  vtkGetMacro(NumberOfCorners, vtkIdType);

protected:
  vtkStructureTensorFeatures();
  ~vtkStructureTensorFeatures() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Port 1 from the triangles of `input` and the detector's classes; false after an error.
  bool RequestFeatureLines(
    vtkPolyData* input, const std::vector<std::uint8_t>& featureClass, vtkPolyData* linesOutput);

  std::vector<double> Scales;
  double MeanSpacing = 0.0;
  int SpacingNeighbours = 6;
  double K = 0.04;
  int ThresholdMode = RELATIVE;
  double GradientThreshold = 2.25;
  double ResponseThreshold = 25.0;
  double RelativeGradientThreshold;
  double RelativeResponseThreshold;
  int NumberOfThreads = 0;
  vtkTypeBool ExtractFeatureLines = 1;
  double CreaseAngle;
  double CreaseScale;
  double MinimumLineLength;
  double CornerAngle;
  double UsedMeanSpacing = 0.0;
  vtkIdType NumberOfFeatures = 0;
  vtkIdType NumberOfFeatureLines = 0;
  vtkIdType NumberOfFeatureLineEdges = 0;
  vtkIdType NumberOfCorners = 0;

private:
  vtkStructureTensorFeatures(const vtkStructureTensorFeatures&) = delete;
  void operator=(const vtkStructureTensorFeatures&) = delete;
};

#endif
