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

#include <vector> // for the scales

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

  /**
   * After an update: the mean spacing used and how many points are features.
   */
  vtkGetMacro(UsedMeanSpacing, double);
  vtkGetMacro(NumberOfFeatures, vtkIdType);

protected:
  vtkStructureTensorFeatures();
  ~vtkStructureTensorFeatures() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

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
  double UsedMeanSpacing = 0.0;
  vtkIdType NumberOfFeatures = 0;

private:
  vtkStructureTensorFeatures(const vtkStructureTensorFeatures&) = delete;
  void operator=(const vtkStructureTensorFeatures&) = delete;
};

#endif
