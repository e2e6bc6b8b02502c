/**
 * @class   vtkFeaturePreservingLODChain
 * @brief   levels of detail of a mesh from one feature-preserving decimation run
 *
 * Decimates input 0 once, with every decimation property of vtkFeaturePreservingDecimate (it is
 * one: the same feature mask, penalty, cost, safeguards and threads, mapped by the same code),
 * and takes a snapshot of the collapse sequence at each level of Levels (fractions of the input
 * faces to keep, default 0.1 0.03 0.01). A coarser level is therefore always a further
 * decimation of every finer one, and the chain costs about one decimation to its smallest
 * level (um::decimateChain). TargetReduction and TargetNumberOfFaces are not used (Levels give
 * the budgets); MaximumError >= 0 bounds every level (a level stops early when the next collapse
 * costs more).
 *
 * The output is a vtkMultiBlockDataSet with one vtkPolyData block a level, in the order of
 * Levels, named "Level i (keep F)"; point data is interpolated as vtkFeaturePreservingDecimate
 * does. Each block's field data holds KeepFraction, NumberOfCollapses (since the input),
 * TargetNotReached (0/1) and, with ComputeErrors on (default), the distances to the input
 * measured by the Hausdorff core (exact point-to-triangle, vertices only, as
 * vtkHausdorffCompare's defaults): InputToLevelMean, InputToLevelRMS, InputToLevelMax (the input
 * vertices to the level's surface) and Hausdorff (the symmetric maximum, the level's vertices to
 * the input's surface included). With MinimumComponentFaces the input is the mesh without the
 * dropped pieces, and the keep fractions stay fractions of the whole input.
 *
 * The first level visited (the largest fraction) is exactly what vtkFeaturePreservingDecimate
 * gives with TargetReduction = 1 - fraction; the coarser levels follow the global queue from
 * there and are close to, not equal to, separate decimations to their budgets. Every level
 * has the decimator's guarantees (manifold, no flips, topology kept). The output is identical,
 * bit for bit, whatever NumberOfThreads.
 *
 * The Python GetOutput() of this class returns the multiblock (the superclass' vtkPolyData one
 * does not apply).
 *
 * @sa vtkFeaturePreservingDecimate vtkHausdorffCompare
 */
#ifndef vtkFeaturePreservingLODChain_h
#define vtkFeaturePreservingLODChain_h

#include "UrbanMeshFiltersModule.h" // for export macro
#include "vtkFeaturePreservingDecimate.h"

#include <vector> // for the levels

class vtkMultiBlockDataSet;

class URBANMESHFILTERS_EXPORT vtkFeaturePreservingLODChain : public vtkFeaturePreservingDecimate
{
public:
  static vtkFeaturePreservingLODChain* New();
  vtkTypeMacro(vtkFeaturePreservingLODChain, vtkFeaturePreservingDecimate);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The levels: fractions of the input faces to keep, each in (0, 1] (set values are clamped to
   * [1e-6, 1]), any order; the output blocks follow this order. Default 0.1 0.03 0.01.
   * SetNumberOfLevels() keeps the first values and fills new ones with 0.01.
   */
  void SetNumberOfLevels(int n);
  int GetNumberOfLevels() const { return static_cast<int>(this->Levels.size()); }
  void SetLevel(int i, double keepFraction);
  double GetLevel(int i) const;
  ///@}

  ///@{
  /**
   * Measure each level's distances to the input (field data, see the class description).
   * Default on. Off saves about the time of one distance query of the input's vertices a level.
   */
  vtkSetMacro(ComputeErrors, bool);
  vtkGetMacro(ComputeErrors, bool);
  vtkBooleanMacro(ComputeErrors, bool);
  ///@}

  /**
   * The output: one block a level.
   */
  vtkMultiBlockDataSet* GetOutput();

protected:
  vtkFeaturePreservingLODChain();
  ~vtkFeaturePreservingLODChain() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;

  std::vector<double> Levels;
  bool ComputeErrors = true;

private:
  vtkFeaturePreservingLODChain(const vtkFeaturePreservingLODChain&) = delete;
  void operator=(const vtkFeaturePreservingLODChain&) = delete;
};

#endif
