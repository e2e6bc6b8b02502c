/**
 * @class   vtkUrbanMeshTiledPipeline
 * @brief   The tiled, bounded-memory UrbanMesh pipeline over the processes of a
 *          vtkMultiProcessController (pvbatch under mpirun), file in, files out; as a
 *          source, its output is the merged mesh.
 *
 * Runs the core's tiled pipeline (Filters/Core/Tiles/umTiledPipelineStages.h) on a point file
 * (.ply, .xyz/.txt/.pts, .las): rank 0 splits the input into tiles; each tile runs on the rank
 * um::tiles::assignTiles() gives it (largest tiles first, to the least loaded rank by points: a
 * rule of the split, never of timing); each tile's seam part goes back to rank 0
 * through a file in the scratch folder; the face counts of the global budget are summed by
 * an AllReduce; rank 0 zips the seams, re-decimates the seam bands to the budget and writes
 * the merged mesh and the per-tile meshes. Every tile's result depends only on the tile, and
 * rank 0 assembles the seam parts in tile order, so the output is the same bytes for any N
 * (and the same as `urbanmesh pipeline --tile-size` with the same options).
 *
 * Call Execute() on every process (pvbatch --symmetric). With no controller, a dummy one or one
 * process, it runs everything in this process (GetParallelMode() says which).
 *
 * As a pipeline source (the ParaView proxy "Tiled Pipeline", pvserver under mpirun: every rank
 * executes it), RequestData() runs Execute() and reads the merged mesh back on process 0
 * (double points, triangles); the other processes output an empty mesh. Without an
 * OutputFileName the merged mesh goes to a temporary file in the scratch parent, which is
 * removed once read. Progress is reported per tile; an abort is honoured between tiles (on
 * every process at the next collective) and leaves no merged mesh.
 *
 * Options and their defaults are those of the CLI's tiled mode (um::tiles::TiledPipelineOptions).
 *
 * \bug The scratch folder must be visible to every process under the same path (one machine or
 *      a shared file system): the split's tile files and the tile results go through it.
 * \bug The split and the seam pass (process 0) report no progress and cannot be aborted; the
 *      merged mesh is read back whole on process 0 (no streaming of pieces to the ranks).
 */
#ifndef vtkUrbanMeshTiledPipeline_h
#define vtkUrbanMeshTiledPipeline_h

#include "UrbanMeshFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <string> // for the parallel mode

class vtkMultiProcessController;

class URBANMESHFILTERS_EXPORT vtkUrbanMeshTiledPipeline : public vtkPolyDataAlgorithm
{
public:
  static vtkUrbanMeshTiledPipeline* New();
  vtkTypeMacro(vtkUrbanMeshTiledPipeline, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Input point file (.ply, .xyz, .txt, .pts, .las). Required.
  vtkSetStringMacro(InputFileName);
  vtkGetStringMacro(InputFileName);
  ///@}

  ///@{
  /// Merged mesh (binary PLY, doubles); nullptr or "": not written. Default: none.
  vtkSetStringMacro(OutputFileName);
  vtkGetStringMacro(OutputFileName);
  ///@}

  ///@{
  /// Folder of the per-tile meshes tile_<i>_<j>.ply (created); nullptr or "": none. Default none.
  vtkSetStringMacro(TileDirectory);
  vtkGetStringMacro(TileDirectory);
  ///@}

  ///@{
  /// Parent of the scratch folder (a fresh subfolder is made and removed there); must be seen by
  /// every process. nullptr or "": the folder of OutputFileName, else of TileDirectory.
  vtkSetStringMacro(ScratchDirectory);
  vtkGetStringMacro(ScratchDirectory);
  ///@}

  ///@{
  /// Tile edge (input units); 0: chosen from TilePoints. Default 0.
  vtkSetClampMacro(TileSize, double, 0.0, 1e7);
  vtkGetMacro(TileSize, double);
  ///@}

  ///@{
  /// Points per tile core when TileSize is 0. Default 0 (one of the two must be set).
  vtkSetClampMacro(TilePoints, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(TilePoints, vtkIdType);
  ///@}

  ///@{
  /// Overlap reconstructed around each tile; < 0: 10% of the tile, at most 4 (input units;
  /// um::tiles::defaultMargin()). Default -1.
  vtkSetClampMacro(TileMargin, double, -1.0, 1e7);
  vtkGetMacro(TileMargin, double);
  ///@}

  ///@{
  /// The seam pass reads the 2R x 2R tiles around each tile corner at a time, so its memory is
  /// set by the tiles, not the scene; 0: all seams at once (memory grows with the scene, but no
  /// window can leave a seam open). Tiles very small for the scene (a few metres) may leave
  /// seams open with the windows: the filter warns, then raise R or set 0. Default 2
  /// (um::tiles::TiledPipelineOptions::seamWindowReach).
  vtkSetClampMacro(SeamWindowReach, int, 0, 1000);
  vtkGetMacro(SeamWindowReach, int);
  ///@}

  ///@{
  /// Poisson octree depth of a tile (its cube is the tile with margins). Default 8.
  vtkSetClampMacro(Depth, int, 1, 12);
  vtkGetMacro(Depth, int);
  ///@}

  ///@{
  /// The global budget: keep this fraction of the cropped Poisson faces. Default 0.1.
  vtkSetClampMacro(Keep, double, 1e-6, 1.0);
  vtkGetMacro(Keep, double);
  ///@}

  ///@{
  /// The global budget as a face count; < 0: use Keep. Default -1.
  vtkSetClampMacro(TargetFaces, vtkIdType, -1, VTK_ID_MAX);
  vtkGetMacro(TargetFaces, vtkIdType);
  ///@}

  ///@{
  /// > 0: Poisson faces farther than this from every sample are removed. Default 0.
  vtkSetClampMacro(TrimDistance, double, 0.0, 1e300);
  vtkGetMacro(TrimDistance, double);
  ///@}

  ///@{
  /// Structure-tensor features protect the decimation. Default on.
  vtkSetMacro(Features, bool);
  vtkGetMacro(Features, bool);
  vtkBooleanMacro(Features, bool);
  ///@}

  ///@{
  /// Worker threads of each process; 0: all cores. Results do not depend on it. Default 0.
  vtkSetClampMacro(Threads, int, 0, 1024);
  vtkGetMacro(Threads, int);
  ///@}

  ///@{
  /// One line per stage and tile on stdout, prefixed by the rank. Default off.
  vtkSetMacro(Verbose, bool);
  vtkGetMacro(Verbose, bool);
  vtkBooleanMacro(Verbose, bool);
  ///@}

  ///@{
  /// The processes to spread tiles over; default the global controller (may be nullptr).
  void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  /// Runs the pipeline; call it on every process of the controller.
  /// @return 1 on success, 0 on failure: the same on every process
  int Execute();

  ///@{
  /// Figures of the last Execute() (the same on every process, except TilesRunHere).
  vtkGetMacro(NumberOfProcesses, int);
  vtkGetMacro(TilesRun, int);
  vtkGetMacro(TilesRunHere, int);
  vtkGetMacro(TilesSkipped, int);
  vtkGetMacro(CroppedFaces, vtkIdType);
  vtkGetMacro(GlobalTargetFaces, vtkIdType);
  vtkGetMacro(FinalFaces, vtkIdType);
  vtkGetMacro(FinalVertices, vtkIdType);
  vtkGetMacro(SeamBoundaryEdges, vtkIdType);
  vtkGetMacro(TilesX, int);
  vtkGetMacro(TilesY, int);
  vtkGetMacro(OriginX, double);
  vtkGetMacro(OriginY, double);
  vtkGetMacro(TileEdge, double);
  ///@}

  /// "mpi (N processes)", or "single process (...)" and why.
  std::string GetParallelMode() const { return this->ParallelMode; }

protected:
  vtkUrbanMeshTiledPipeline();
  ~vtkUrbanMeshTiledPipeline() override;

  /// The pipeline source: Execute(), then the merged mesh as the output of process 0.
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Every process executes (CAN_HANDLE_PIECE_REQUEST), as Execute() needs.
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* InputFileName = nullptr;
  char* OutputFileName = nullptr;
  char* TileDirectory = nullptr;
  char* ScratchDirectory = nullptr;
  double TileSize = 0;
  vtkIdType TilePoints = 0;
  double TileMargin = -1;
  int SeamWindowReach = 2;
  int Depth;
  double Keep;
  vtkIdType TargetFaces;
  double TrimDistance;
  bool Features;
  int Threads = 0;
  bool Verbose = false;
  vtkMultiProcessController* Controller = nullptr;

  int NumberOfProcesses = 1;
  int TilesRun = 0, TilesRunHere = 0, TilesSkipped = 0;
  vtkIdType CroppedFaces = 0, GlobalTargetFaces = 0, FinalFaces = 0, FinalVertices = 0;
  vtkIdType SeamBoundaryEdges = 0;
  int TilesX = 0, TilesY = 0;
  double OriginX = 0, OriginY = 0, TileEdge = 0;
  std::string ParallelMode;

private:
  /// Execute() writing the merged mesh to `merged` ("" for none).
  int ExecuteTo(const std::string& merged);

  vtkUrbanMeshTiledPipeline(const vtkUrbanMeshTiledPipeline&) = delete;
  void operator=(const vtkUrbanMeshTiledPipeline&) = delete;
};

#endif
