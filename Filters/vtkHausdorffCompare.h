/**
 * @class   vtkHausdorffCompare
 * @brief   exact distances between a reference surface and a compared (e.g. simplified) one
 *
 * Input port 0 is the reference (original) surface, port 1 the compared (simplified) surface.
 * Every vertex of a sampled mesh (optionally plus area-uniform samples on its faces, Metro-style)
 * is projected onto the other mesh's triangles through a bounding-volume hierarchy: the distances
 * are exact point-to-triangle distances, computed in parallel, identical for any thread count.
 *
 * With Direction ReferenceToCompared the reference is sampled (the thesis' definition: original
 * vertices against the simplified faces); ComparedToReference samples the compared mesh;
 * Symmetric does both.
 *
 * Outputs:
 * - port 0: the reference surface with point array `Distance` (its vertices' distance to the
 *   compared surface) when the direction samples the reference;
 * - port 1: the compared surface with point array `Distance` when the direction samples it;
 * - port 2: a one-row vtkTable of statistics (see below); the same values are also put in the
 *   field data of output 0.
 * Table columns, for D in {ReferenceToCompared, ComparedToReference} when computed:
 * `D_Samples`, `D_Min`, `D_Max`, `D_Mean`, `D_RMS`, and `D_MaxRelative`, `D_MeanRelative`,
 * `D_RMSRelative` (divided by the reference's bounding-box diagonal); then `Hausdorff` (the
 * larger maximum of the directions computed), `ReferenceDiagonal`, `ReferenceFaces`,
 * `ComparedFaces` and `CompressionRatio` = compared faces / reference faces (thesis Table 4.1).
 * Face samples count in the statistics only; per-point arrays hold the vertex distances.
 *
 * Feature measures (ComputeFeatureMeasures, on by default; see Documentation/HausdorffCompare.md),
 * of the compared surface against the reference, lengths in units of the spacing s
 * (`FeatureSpacing`: Spacing, or the reference's mean edge length when Spacing is 0):
 * - `CreaseRecall`, `CreaseRecallWide`, `CreaseSamples`: crest samples of the reference's creases
 *   (angle >= ReferenceCreaseAngle measured over faces within CreaseAngleRadius s, samples every
 *   s/2) that lie within RecallTolerance s (Wide: 2x) of a crease edge of the compared surface
 *   (angle >= ComparedCreaseAngle); a rounded corner fails it although it lies near the surface;
 * - `BoundaryRecall`, `BoundaryRecallWide`, `BoundarySamples`: the same for boundary edges;
 * - `FeatureRecall`, `FeatureRecallWide`, `FeatureVertices`: the reference's FeatureArrayName
 *   (IsFeature) vertices against the compared crease edges (NaN without that array);
 * - `FeatureErrorMean/P95/Max` and `CreaseVertexErrorMean/P95/Max` (with `CreaseVertices`):
 *   distance to the compared surface of the marked vertices and of the reference's crest vertices;
 * - `FeatureRetention010/025/050`, `CreaseVertexRetention010/025/050`: their shares within
 *   0.1, 0.25 and 0.5 s of the compared surface;
 * - `NormalDeviationMean`, `NormalDeviationP95`: area-weighted angle (degrees) between each
 *   reference face normal and the normal of the compared face closest to its centroid;
 * - `ReferenceCreaseEdges`, `ReferenceBoundaryEdges`, `ComparedCreaseEdges`,
 *   `ComparedBoundaryEdges`.
 * The feature measures do not depend on Direction. The reference's crease analysis (most of
 * their cost) is kept and reused while the reference, its feature array and the reference-side
 * options are unchanged, so comparing many outputs against one input pays for it once.
 *
 * Polygons with more than three corners and strips are triangulated; vertices and lines are
 * ignored. Empty inputs, inputs without polygons and NaN/Inf coordinates are refused with an
 * error. Inputs that do not overlap give (large) distances and a warning.
 */
#ifndef vtkHausdorffCompare_h
#define vtkHausdorffCompare_h

#include "UrbanMeshFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <memory> // for the cached reference analysis

class URBANMESHFILTERS_EXPORT vtkHausdorffCompare : public vtkPolyDataAlgorithm
{
public:
  static vtkHausdorffCompare* New();
  vtkTypeMacro(vtkHausdorffCompare, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum DirectionType
  {
    REFERENCE_TO_COMPARED = 0,
    COMPARED_TO_REFERENCE = 1,
    SYMMETRIC = 2
  };

  ///@{
  /**
   * Which mesh is sampled against which. Default SYMMETRIC.
   */
  vtkSetClampMacro(Direction, int, REFERENCE_TO_COMPARED, SYMMETRIC);
  vtkGetMacro(Direction, int);
  void SetDirectionToReferenceToCompared() { this->SetDirection(REFERENCE_TO_COMPARED); }
  void SetDirectionToComparedToReference() { this->SetDirection(COMPARED_TO_REFERENCE); }
  void SetDirectionToSymmetric() { this->SetDirection(SYMMETRIC); }
  ///@}

  ///@{
  /**
   * Extra area-uniform samples on the faces of each sampled mesh: a total count per mesh, or
   * (when the count is 0) a density in samples per unit area. Default 0 and 0: vertices only.
   */
  vtkSetClampMacro(NumberOfFaceSamples, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(NumberOfFaceSamples, vtkIdType);
  vtkSetClampMacro(FaceSampleDensity, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(FaceSampleDensity, double);
  ///@}

  ///@{
  /**
   * Seed of the face samples: the same seed gives the same samples whatever the thread count.
   */
  vtkSetClampMacro(Seed, int, 0, VTK_INT_MAX);
  vtkGetMacro(Seed, int);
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
   * Compute the feature measures (crease, boundary and feature recall, feature-vertex error,
   * normal deviation). Default on.
   */
  vtkSetMacro(ComputeFeatureMeasures, vtkTypeBool);
  vtkGetMacro(ComputeFeatureMeasures, vtkTypeBool);
  vtkBooleanMacro(ComputeFeatureMeasures, vtkTypeBool);
  ///@}

  ///@{
  /**
   * The spacing s the feature measures' lengths are multiples of, in model units; 0 (default):
   * the reference's mean edge length.
   */
  vtkSetClampMacro(Spacing, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Spacing, double);
  ///@}

  ///@{
  /**
   * Crease thresholds in degrees: the reference's (default 30) and the compared surface's
   * (default 20, lower so that a kept crease that lost a few degrees still counts).
   */
  vtkSetClampMacro(ReferenceCreaseAngle, double, 0.0, 180.0);
  vtkGetMacro(ReferenceCreaseAngle, double);
  vtkSetClampMacro(ComparedCreaseAngle, double, 0.0, 180.0);
  vtkGetMacro(ComparedCreaseAngle, double);
  ///@}

  ///@{
  /**
   * Radius, in spacings, of the neighbourhood the crease angle is measured over (default 1: a
   * crease spread over two or three edges of a smooth reconstruction still reads as one, a
   * fillet of more than about three spacings does not).
   */
  vtkSetClampMacro(CreaseAngleRadius, double, 0.01, 100.0);
  vtkGetMacro(CreaseAngleRadius, double);
  ///@}

  ///@{
  /**
   * Distance, in spacings, within which a compared crease edge recalls a reference crease
   * sample (default 0.25; the Wide columns use twice this).
   */
  vtkSetClampMacro(RecallTolerance, double, 0.001, 100.0);
  vtkGetMacro(RecallTolerance, double);
  ///@}

  ///@{
  /**
   * Point array of the reference marking feature vertices (non-zero), default "IsFeature".
   * Without it the Feature* columns are NaN.
   */
  vtkSetStringMacro(FeatureArrayName);
  vtkGetStringMacro(FeatureArrayName);
  ///@}

  ///@{
  /**
   * Convenience: the reference (port 0) and compared (port 1) inputs.
   */
  void SetReferenceData(vtkDataObject* input) { this->SetInputData(0, input); }
  void SetComparedData(vtkDataObject* input) { this->SetInputData(1, input); }
  void SetReferenceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(0, output); }
  void SetComparedConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  ///@}

  ///@{
  /**
   * Results of the last update, also in the table of output port 2. -1 when not computed
   * (the feature figures also when ComputeFeatureMeasures is off; NaN when there was nothing
   * to measure, e.g. no crease in the reference).
   */
  vtkGetMacro(Hausdorff, double);
  vtkGetMacro(ReferenceToComparedMean, double);
  vtkGetMacro(ReferenceToComparedRMS, double);
  vtkGetMacro(ReferenceToComparedMax, double);
  vtkGetMacro(ComparedToReferenceMean, double);
  vtkGetMacro(ComparedToReferenceRMS, double);
  vtkGetMacro(ComparedToReferenceMax, double);
  vtkGetMacro(ReferenceDiagonal, double);
  vtkGetMacro(CompressionRatio, double);
  vtkGetMacro(CreaseRecall, double);
  vtkGetMacro(FeatureRecall, double);
  vtkGetMacro(FeatureErrorMean, double);
  vtkGetMacro(NormalDeviationMean, double);
  ///@}

protected:
  vtkHausdorffCompare();
  ~vtkHausdorffCompare() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Direction = SYMMETRIC;
  vtkIdType NumberOfFaceSamples = 0;
  double FaceSampleDensity = 0.0;
  int Seed = 1;
  int NumberOfThreads = 0;
  vtkTypeBool ComputeFeatureMeasures = 1;
  double Spacing = 0.0;
  double ReferenceCreaseAngle = 30.0;
  double ComparedCreaseAngle = 20.0;
  double CreaseAngleRadius = 1.0;
  double RecallTolerance = 0.25;
  char* FeatureArrayName = nullptr;

  double Hausdorff = -1;
  double ReferenceToComparedMean = -1;
  double ReferenceToComparedRMS = -1;
  double ReferenceToComparedMax = -1;
  double ComparedToReferenceMean = -1;
  double ComparedToReferenceRMS = -1;
  double ComparedToReferenceMax = -1;
  double ReferenceDiagonal = -1;
  double CompressionRatio = -1;
  double CreaseRecall = -1;
  double FeatureRecall = -1;
  double FeatureErrorMean = -1;
  double NormalDeviationMean = -1;

private:
  /// The crease analysis of the last reference, reused while the reference, its feature array
  /// and the options it depends on are unchanged (comparing many outputs with one input).
  struct ReferenceCache;
  std::unique_ptr<ReferenceCache> Cache;

  vtkHausdorffCompare(const vtkHausdorffCompare&) = delete;
  void operator=(const vtkHausdorffCompare&) = delete;
};

#endif
