/**
 * @class   vtkFeaturePreservingDecimate
 * @brief   edge-collapse decimation that keeps creases and marked feature vertices
 *
 * Edge-collapse decimation with a choice of cost (CostFunction: Lindstrom-Turk with lazy updates
 * by default, exact Lindstrom-Turk, or Garland-Heckbert quadrics as in thesis chapter 4.4,
 * Algorithm 1) and of feature protection (FeaturePenalty). LINES (default) simplifies feature
 * lines as curves: their vertices slide along the lines and merge only with their neighbours on
 * them, junctions stay (line ends too with LockLineEnds), every other vertex is plain
 * decimation. The lines come from the optional second input (port 1, "FeatureLines": a
 * vtkPolyData of line or polyline cells whose point ids index input 0's points); without it they
 * are the mesh edges whose two ends are features and whose dihedral angle exceeds FeatureAngle,
 * and on an input without the default `IsFeature` array there are none (the plain cost: lines
 * from the dihedral angle alone followed the noise of Poisson surfaces).
 * ADDITIVE is the thesis' penalty (eq. 4.5): the cost of a collapse that moves or removes a
 * feature vertex is its cost plus PenaltyScale times the mean vertex cost of the mesh;
 * MULTIPLICATIVE multiplies it by FeatureWeight; LOCK never moves nor removes feature vertices;
 * NONE is plain decimation. The thesis' mode is GARLAND_HECKBERT with ADDITIVE. The feature mask
 * is the input array to process 0 (point data; default `IsFeature`, as written by
 * vtkStructureTensorFeatures); any non-zero value marks a feature. With ADDITIVE,
 * MULTIPLICATIVE or LOCK (or LINES with an array other than `IsFeature` selected), the array must
 * exist and be a single-component numeric array, otherwise the filter reports an error.
 *
 * Safeguards, on by default, each switchable: the link condition (no non-manifold output), a
 * maximum rotation of face normals (no flips), a minimum triangle quality (no needles or
 * degenerate triangles), boundary constraint planes (or locked boundaries) and topology
 * preservation (no holes). The output is a clean triangle mesh with no unused points; point data
 * of the input is interpolated onto the output vertices, cell data is not carried.
 *
 * The result is identical, bit for bit, whatever NumberOfThreads.
 *
 * @sa vtkStructureTensorFeatures vtkHausdorffCompare vtkQuadricDecimation
 */
#ifndef vtkFeaturePreservingDecimate_h
#define vtkFeaturePreservingDecimate_h

#include "UrbanMeshFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <cstddef> // for std::size_t

namespace um
{
struct TriangleMesh;
struct DecimateOptions;
struct DecimateResult;
}

class URBANMESHFILTERS_EXPORT vtkFeaturePreservingDecimate : public vtkPolyDataAlgorithm
{
public:
  static vtkFeaturePreservingDecimate* New();
  vtkTypeMacro(vtkFeaturePreservingDecimate, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum PenaltyType
  {
    NONE = 0,
    ADDITIVE = 1,
    MULTIPLICATIVE = 2,
    LOCK = 3,
    LINES = 4
  };

  ///@{
  /**
   * Fraction of the faces to remove, in [0, 1). Default 0.9 (keep 10%).
   */
  vtkSetClampMacro(TargetReduction, double, 0.0, 0.999999);
  vtkGetMacro(TargetReduction, double);
  ///@}

  ///@{
  /**
   * When >= 0, the number of faces to reach instead of TargetReduction. Default -1.
   */
  vtkSetClampMacro(TargetNumberOfFaces, vtkIdType, -1, VTK_ID_MAX);
  vtkGetMacro(TargetNumberOfFaces, vtkIdType);
  ///@}

  ///@{
  /**
   * When >= 0, also stop once the cheapest remaining collapse costs more than this (a squared
   * distance, in squared input units). Default -1 (off).
   */
  vtkSetMacro(MaximumError, double);
  vtkGetMacro(MaximumError, double);
  ///@}

  ///@{
  /**
   * How features are protected. Default LINES (crease lines simplified as curves); ADDITIVE
   * is the thesis' penalty (eq. 4.5).
   */
  vtkSetClampMacro(FeaturePenalty, int, NONE, LINES);
  vtkGetMacro(FeaturePenalty, int);
  void SetFeaturePenaltyToNone() { this->SetFeaturePenalty(NONE); }
  void SetFeaturePenaltyToAdditive() { this->SetFeaturePenalty(ADDITIVE); }
  void SetFeaturePenaltyToMultiplicative() { this->SetFeaturePenalty(MULTIPLICATIVE); }
  void SetFeaturePenaltyToLock() { this->SetFeaturePenalty(LOCK); }
  void SetFeaturePenaltyToLines() { this->SetFeaturePenalty(LINES); }
  ///@}

  ///@{
  /**
   * LINES: the feature lines, a vtkPolyData of line/polyline cells whose point ids index the
   * points of input 0 (optional input port 1). Without it, see FeatureAngle.
   */
  void SetFeatureLinesConnection(vtkAlgorithmOutput* port) { this->SetInputConnection(1, port); }
  void SetFeatureLinesData(vtkDataObject* lines) { this->SetInputData(1, lines); }
  ///@}

  ///@{
  /**
   * LINES without a FeatureLines input: a mesh edge whose two ends are feature vertices (the
   * feature mask) is a feature edge when the normals of its two faces differ by more than this
   * many degrees. Default 30.
   */
  vtkSetClampMacro(FeatureAngle, double, 0.0, 180.0);
  vtkGetMacro(FeatureAngle, double);
  ///@}

  ///@{
  /**
   * LINES without a FeatureLines input: connected pieces of fewer feature edges than this are
   * dropped (specks: their ends would be corners, which never move). Default 5.
   */
  vtkSetClampMacro(MinimumLineEdges, int, 1, VTK_INT_MAX);
  vtkGetMacro(MinimumLineEdges, int);
  ///@}

  enum FeatureEdgeMaskType
  {
    FEATURE_EDGES_BOTH_ENDS = 0,
    FEATURE_EDGES_ONE_END = 1,
    FEATURE_EDGES_ALL_SHARP = 2
  };
  ///@{
  /**
   * LINES without a FeatureLines input: which ends of an edge sharper than FeatureAngle the
   * feature mask must mark for it to be a feature edge: BOTH_ENDS (default), ONE_END, or
   * ALL_SHARP (the mask is not read and need not exist: every sharp edge; more crease recall
   * for more mean distance, see um::dihedralFeatureEdges).
   */
  vtkSetClampMacro(FeatureEdgeMask, int, FEATURE_EDGES_BOTH_ENDS, FEATURE_EDGES_ALL_SHARP);
  vtkGetMacro(FeatureEdgeMask, int);
  void SetFeatureEdgeMaskToBothEnds() { this->SetFeatureEdgeMask(FEATURE_EDGES_BOTH_ENDS); }
  void SetFeatureEdgeMaskToOneEnd() { this->SetFeatureEdgeMask(FEATURE_EDGES_ONE_END); }
  void SetFeatureEdgeMaskToAllSharp() { this->SetFeatureEdgeMask(FEATURE_EDGES_ALL_SHARP); }
  ///@}

  ///@{
  /**
   * LINES without a FeatureLines input: > 0 keeps at most this many feature edges per face of
   * the target (the sharpest ones, um::FeatureEdgeOptions::maxEdges), so that the lines do not
   * hold most of a small budget. Default 0 (no cap).
   */
  vtkSetClampMacro(LineEdgeBudget, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(LineEdgeBudget, double);
  ///@}

  ///@{
  /**
   * LINES: a line end (a vertex with one feature edge) never moves (on), or may slide into its
   * neighbour on the line so that lines shorten from their ends (off, default: locked ends cost
   * mean distance at small budgets); junctions always stay.
   */
  vtkSetMacro(LockLineEnds, bool);
  vtkGetMacro(LockLineEnds, bool);
  vtkBooleanMacro(LockLineEnds, bool);
  ///@}

  ///@{
  /**
   * LINES: > 0 moves every line vertex, before decimating, onto the intersection of the two
   * side planes of its crease fit from the faces up to this many mean edge lengths away
   * (um::DecimateOptions::lineApexRadius), so that a crease the reconstruction rounded comes out
   * sharp. Default 0 (line vertices keep their positions).
   */
  vtkSetClampMacro(LineApexRadius, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(LineApexRadius, double);
  ///@}

  ///@{
  /**
   * > 0: after the collapses, this many rounds of a fitting pass move the output points (the
   * triangles stay) closer to the input's points: a least-squares point-to-plane step per point
   * (um::DecimateOptions::fitIterations, umDecimateFit.h). Locked points and line vertices do not
   * move; a move that would flip or degenerate a face is refused. Default 3; 0 turns it off.
   */
  vtkSetClampMacro(FitIterations, int, 0, 100);
  vtkGetMacro(FitIterations, int);
  ///@}

  ///@{
  /**
   * Weight in the final fit of an input point the feature mask marks, against 1 for the others
   * (um::DecimateOptions::fitFeatureWeight): the output follows the feature vertices more
   * closely, at some cost of mean distance. Default 4; 1 weights every point the same.
   */
  vtkSetClampMacro(FitFeatureWeight, double, 0.0, 100.0);
  vtkGetMacro(FitFeatureWeight, double);
  ///@}

  ///@{
  /**
   * > 0: the final fit also turns each output face toward the mean normal of the input points
   * nearest it, with this weight against their distance (um::DecimateOptions::fitNormalWeight):
   * sharper creases (higher crease recall, lower normal deviation) for a higher mean distance.
   * Default 0.05; 0 turns it off.
   */
  vtkSetClampMacro(FitNormalWeight, double, 0.0, 100.0);
  vtkGetMacro(FitNormalWeight, double);
  ///@}

  ///@{
  /**
   * LINES: weight of the constraint planes of the feature edges (through the edge,
   * perpendicular to each face at it), as BoundaryWeight for boundaries. Default 10.
   */
  vtkSetClampMacro(FeatureEdgeWeight, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(FeatureEdgeWeight, double);
  ///@}

  ///@{
  /**
   * ADDITIVE: the mean vertex cost is multiplied by this before it is added. Default 1 (thesis).
   */
  vtkSetClampMacro(PenaltyScale, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(PenaltyScale, double);
  ///@}

  ///@{
  /**
   * A collapse of a feature vertex with a non-feature one moves the latter onto the former, so
   * feature points keep their exact input position (default on). Off: the usual optimal quadric
   * placement, only the cost is penalised (the thesis' "placement is not changed").
   */
  vtkSetMacro(FeatureSnap, bool);
  vtkGetMacro(FeatureSnap, bool);
  vtkBooleanMacro(FeatureSnap, bool);
  ///@}

  enum CostFunctionType
  {
    GARLAND_HECKBERT = 0,
    LINDSTROM_TURK = 1,
    LINDSTROM_TURK_LAZY = 2
  };

  ///@{
  /**
   * Cost and placement of a collapse. GARLAND_HECKBERT: quadrics of the input planes
   * accumulated in the vertices (the thesis; fastest). LINDSTROM_TURK: memoryless, from the
   * current faces around the edge (volume and boundary terms, CGAL's default weights), LT's
   * volume-preserving placement; lower mean distance at small budgets, 10-20x slower (serial;
   * the parallel phase is off). LINDSTROM_TURK_LAZY (default): the same costs, but after a
   * collapse only the survivor's pairs are re-costed, others when they reach the top of the
   * queue (a pair that became cheaper is found late); parallel, about 3x GH's time. MaximumError
   * is then in LT's units (a squared volume). Both work with every FeaturePenalty, LINES
   * included.
   */
  vtkSetClampMacro(CostFunction, int, GARLAND_HECKBERT, LINDSTROM_TURK_LAZY);
  vtkGetMacro(CostFunction, int);
  void SetCostFunctionToGarlandHeckbert() { this->SetCostFunction(GARLAND_HECKBERT); }
  void SetCostFunctionToLindstromTurk() { this->SetCostFunction(LINDSTROM_TURK); }
  void SetCostFunctionToLindstromTurkLazy() { this->SetCostFunction(LINDSTROM_TURK_LAZY); }
  ///@}

  enum PenaltyReferenceType
  {
    INPUT_COST = 0,
    CURRENT_COST = 1
  };

  ///@{
  /**
   * ADDITIVE: which mean vertex cost the penalty is a multiple of. INPUT_COST is the thesis read
   * literally (the mean over the input's vertices, computed once); since quadric costs grow by
   * orders of magnitude while the mesh is decimated, that penalty soon stops mattering.
   * CURRENT_COST (default) follows the cost of the collapses being done now (a moving average,
   * never decreasing), so features stay protected down to small budgets.
   */
  vtkSetClampMacro(PenaltyReference, int, INPUT_COST, CURRENT_COST);
  vtkGetMacro(PenaltyReference, int);
  ///@}

  ///@{
  /**
   * MULTIPLICATIVE: the factor on a feature vertex's cost. Default 10.
   */
  vtkSetClampMacro(FeatureWeight, double, 1.0, VTK_DOUBLE_MAX);
  vtkGetMacro(FeatureWeight, double);
  ///@}

  ///@{
  /**
   * Name of an optional point array whose non-zero values lock vertices (they keep their
   * position and survive), independent of the feature penalty. Default empty: none.
   */
  vtkSetStringMacro(LockedArrayName);
  vtkGetStringMacro(LockedArrayName);
  ///@}

  ///@{
  /**
   * Garland-Heckbert virtual pairs: vertices closer than this (input positions) are also
   * collapse candidates even when no edge joins them; contracting such a pair merges them and
   * joins separate parts of the mesh. Default 0 (edges only). A value > 0 needs
   * PreventNonManifoldOff(), PreserveTopologyOff() and a FeaturePenalty other than LINES (the
   * default) (otherwise RequestData reports an error);
   * the output may then be non-manifold. It also makes the decimation serial after the initial
   * costs, and is refused when it gives more than 16 candidate pairs per vertex on average
   * (about 512 bytes per vertex).
   */
  vtkSetClampMacro(VirtualPairDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(VirtualPairDistance, double);
  ///@}

  ///@{
  /**
   * Weight of each face plane's quadric: AreaWeighting * face area + (1 - AreaWeighting) *
   * mean face area of the input, in [0,1]. 1: pure area weighting (Garland-Heckbert; thin
   * small-area parts are cheap to remove), 0: every face alike. Default 0.5, which gave lower
   * mean and maximum distances than both ends on the benchmark's Poisson meshes.
   */
  vtkSetClampMacro(AreaWeighting, double, 0.0, 1.0);
  vtkGetMacro(AreaWeighting, double);
  ///@}

  ///@{
  /**
   * Refuse collapses that would make the mesh non-manifold (link condition). Default on.
   */
  vtkSetMacro(PreventNonManifold, bool);
  vtkGetMacro(PreventNonManifold, bool);
  vtkBooleanMacro(PreventNonManifold, bool);
  ///@}

  ///@{
  /**
   * With PreventNonManifold: when a collapse (a,b) is refused because a and b share a neighbour
   * c with no face abc (a 3-edge loop around a handle or a neck), cut the surface along the
   * loop and close both sides with a triangle, so the handle opens (the genus drops) or the
   * neck splits into two closed pieces, and the output stays manifold. The output then has
   * copies of the loop's points (same position and point data). Default off (the topology is
   * kept). NumberOfHandleCuts says how many loops were cut.
   */
  vtkSetMacro(CutHandles, bool);
  vtkGetMacro(CutHandles, bool);
  vtkBooleanMacro(CutHandles, bool);
  vtkGetMacro(NumberOfHandleCuts, vtkIdType);
  ///@}

  ///@{
  /**
   * Refuse collapses that rotate a face normal by more than this many degrees (0: off).
   * Default 60.
   */
  vtkSetClampMacro(MaximumNormalDeviation, double, 0.0, 180.0);
  vtkGetMacro(MaximumNormalDeviation, double);
  ///@}

  ///@{
  /**
   * Refuse collapses that create a triangle of quality below this, quality being
   * 4 sqrt(3) area / (sum of squared edge lengths): 1 for equilateral, 0 for degenerate
   * (0: off). Default 0.05.
   */
  vtkSetClampMacro(MinimumTriangleQuality, double, 0.0, 1.0);
  vtkGetMacro(MinimumTriangleQuality, double);
  ///@}

  ///@{
  /**
   * Refuse collapses after which the merged vertex would have more than this many faces
   * (0: no limit). A guard against degenerate input (many points at one position), where one
   * vertex would otherwise swallow all the others and the decimation take quadratic time.
   * Default 64; building meshes do not reach it.
   */
  vtkSetClampMacro(MaximumValence, int, 0, VTK_INT_MAX);
  vtkGetMacro(MaximumValence, int);
  ///@}

  ///@{
  /**
   * Add constraint planes along boundary edges (weight BoundaryWeight) so that boundaries keep
   * their shape. Default on, weight 1 (the plane's weight is BoundaryWeight times the squared
   * edge length, about 2.3 times the weight of an equilateral face on that edge).
   */
  vtkSetMacro(BoundaryConstraints, bool);
  vtkGetMacro(BoundaryConstraints, bool);
  vtkBooleanMacro(BoundaryConstraints, bool);
  vtkSetClampMacro(BoundaryWeight, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(BoundaryWeight, double);
  ///@}

  ///@{
  /**
   * Never move nor remove boundary vertices. Default off.
   */
  vtkSetMacro(LockBoundary, bool);
  vtkGetMacro(LockBoundary, bool);
  vtkBooleanMacro(LockBoundary, bool);
  ///@}

  ///@{
  /**
   * Keep the topology (genus, boundaries): no holes appear, none is closed. Default on.
   */
  vtkSetMacro(PreserveTopology, bool);
  vtkGetMacro(PreserveTopology, bool);
  vtkBooleanMacro(PreserveTopology, bool);
  ///@}

  ///@{
  /**
   * Remove, before decimating, every connected piece of the input with fewer faces than this
   * (0, default: off). With PreserveTopology a closed piece keeps at least 4 faces, so many small
   * blobs (vegetation on Poisson surfaces) take a share of a small budget. A TargetReduction
   * stays relative to the whole input. NumberOfDroppedComponents says how many were removed.
   */
  vtkSetClampMacro(MinimumComponentFaces, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(MinimumComponentFaces, vtkIdType);
  vtkGetMacro(NumberOfDroppedComponents, vtkIdType);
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
   * After an update: the collapses done and the mean vertex cost used by the penalty.
   */
  vtkGetMacro(NumberOfCollapses, vtkIdType);
  vtkGetMacro(MeanVertexCost, double);
  ///@}

  ///@{
  /**
   * After an update with VirtualPairDistance > 0: the candidate virtual pairs found on the input
   * and the contractions of a pair that was not an edge (parts joined or closed up); 0 otherwise.
   */
  vtkGetMacro(NumberOfVirtualPairs, vtkIdType);
  vtkGetMacro(NumberOfVirtualCollapses, vtkIdType);
  ///@}

  ///@{
  /**
   * After an update: whether the face target was missed (no valid collapse left, or
   * MaximumError), and then the output's topology that the safety checks keep (0 when the
   * target was reached): its connected components, the closed ones, the handles (summed genus)
   * and an estimate of the fewest faces a surface with that topology can have
   * (um::surfaceTopology). A target below that estimate needs PreventNonManifold off (handles may
   * then close) or fewer pieces in the input; a warning says so.
   */
  vtkGetMacro(TargetNotReached, bool);
  vtkGetMacro(NumberOfComponentsAtStop, vtkIdType);
  vtkGetMacro(NumberOfClosedComponentsAtStop, vtkIdType);
  vtkGetMacro(NumberOfHandlesAtStop, vtkIdType);
  vtkGetMacro(TopologyFaceFloor, vtkIdType);
  ///@}

  ///@{
  /**
   * After an update with LINES: the feature edges found in the mesh, and the corners (line
   * ends and junctions, which stay) among their vertices.
   */
  vtkGetMacro(NumberOfFeatureEdges, vtkIdType);
  vtkGetMacro(NumberOfLineCorners, vtkIdType);
  /// LINES with LineApexRadius > 0: line vertices moved onto their crease's apex.
  vtkGetMacro(NumberOfLineVerticesMoved, vtkIdType);
  /// FitIterations > 0: output points moved by the last round of the fit.
  vtkGetMacro(NumberOfFitMoved, vtkIdType);
  ///@}

protected:
  vtkFeaturePreservingDecimate();
  ~vtkFeaturePreservingDecimate() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  // Shared with vtkFeaturePreservingLODChain (one option mapping): input 0 as a core mesh (small
  // pieces dropped, MinimumComponentFaces), every property as core options, the feature mask,
  // lines and locks checked; inputFaces: the faces before dropping. 0 after a vtkErrorMacro.
  int PrepareDecimation(vtkInformationVector** inputVector, um::TriangleMesh& mesh,
    um::DecimateOptions& options, std::size_t& inputFaces);
  // A core result as `output`, input 0's point data interpolated onto its vertices.
  static void FillOutput(vtkPolyData* input, const um::DecimateResult& result, vtkPolyData* output);

  double TargetReduction = 0.9;
  vtkIdType TargetNumberOfFaces = -1;
  double MaximumError = -1;
  int FeaturePenalty = LINES;
  double PenaltyScale = 1.0;
  int PenaltyReference = CURRENT_COST;
  int CostFunction = LINDSTROM_TURK_LAZY;
  bool FeatureSnap = true;
  double FeatureWeight = 10.0;
  char* LockedArrayName = nullptr;
  double VirtualPairDistance = 0.0;
  double AreaWeighting = 0.5;
  bool PreventNonManifold = true;
  bool CutHandles = false;
  vtkIdType NumberOfHandleCuts = 0;
  double MaximumNormalDeviation = 60.0;
  double MinimumTriangleQuality = 0.05;
  int MaximumValence = 64;
  bool BoundaryConstraints = true;
  double BoundaryWeight = 1.0;
  bool LockBoundary = false;
  bool PreserveTopology = true;
  int NumberOfThreads = 0;
  double FeatureAngle = 30.0;
  int MinimumLineEdges = 5;
  bool LockLineEnds = false;
  double LineApexRadius = 0;
  int FitIterations = 3;
  double FitFeatureWeight = 4.0;
  double FitNormalWeight = 0.05;
  int FeatureEdgeMask = FEATURE_EDGES_BOTH_ENDS;
  double LineEdgeBudget = 0;
  double FeatureEdgeWeight = 10.0;

  vtkIdType NumberOfCollapses = 0;
  double MeanVertexCost = 0.0;
  vtkIdType NumberOfVirtualPairs = 0;
  vtkIdType NumberOfVirtualCollapses = 0;
  bool TargetNotReached = false;
  vtkIdType MinimumComponentFaces = 0;
  vtkIdType NumberOfDroppedComponents = 0;
  vtkIdType NumberOfComponentsAtStop = 0;
  vtkIdType NumberOfClosedComponentsAtStop = 0;
  vtkIdType NumberOfHandlesAtStop = 0;
  vtkIdType TopologyFaceFloor = 0;
  vtkIdType NumberOfFeatureEdges = 0;
  vtkIdType NumberOfLineCorners = 0;
  vtkIdType NumberOfLineVerticesMoved = 0;
  vtkIdType NumberOfFitMoved = 0;

private:
  vtkFeaturePreservingDecimate(const vtkFeaturePreservingDecimate&) = delete;
  void operator=(const vtkFeaturePreservingDecimate&) = delete;
};

#endif
