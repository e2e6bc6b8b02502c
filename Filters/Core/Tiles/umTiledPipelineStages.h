// The tiled pipeline (umTiledPipeline.h) as separate stages, so that the tiles of one scene
// can run in different processes: plan (split + sizes, once) -> runTile() per tile, in any
// process and any order, its result written with writeTileRun() -> finishTiledPipeline() (seam
// pass and outputs, once, reading the results back window by window). runTiledPipeline() is these
// stages in one process; the MPI driver (vtkUrbanMeshTiledPipeline) spreads the tiles over ranks
// (assignTiles()) and reduces the face counts of the budget. Whatever process runs a tile, its
// result is the same bytes, and the seam pass reads them in a fixed window order: the output does
// not depend on how tiles were spread. VTK-free C++17.
#pragma once

#include "umTiledPipeline.h"

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace um
{
namespace tiles
{
/// What every process needs to run any tile: the split and the sizes derived from it.
struct TiledPlan
{
  SplitResult split;
  PoissonOptions poisson; ///< the options' Poisson, with the global lattice when aligned
  double cube = 0;        ///< Poisson cube edge of a tile
  double cellSize = 0, bandWidth = 0, weldTolerance = 0;
  bool latticeAligned = false;
};

/// The part of one tile that goes to the seam pass: its band faces and the ring of interior
/// faces at the band's rim (locked context), global coordinates, indices local to the part.
struct SeamPart
{
  TriangleMesh mesh;
  std::vector<std::uint8_t> locked, feature;
  std::vector<Tri> context; ///< ring faces (also in the tile's piece)
};

/// Result of runTile() on one tile.
struct TileRun
{
  enum Status : std::int32_t
  {
    Run = 0,
    SkippedFewPoints = 1, ///< empty, or fewer than minTilePoints with the margin
    SkippedNoFaces = 2    ///< reconstructed, but no face inside the core
  };
  std::int32_t status = SkippedFewPoints;
  std::int64_t croppedFaces = 0;  ///< Poisson faces in the core (the budget's base)
  std::int64_t tileFaces = 0;     ///< after the tile's decimation
  std::int64_t interiorFaces = 0; ///< of those, outside the band (written to the piece)
  std::string pieceFile;          ///< scratchDir/tile_<i>_<j>.piece, "" unless Run
  SeamPart seam;
  double secondsPoisson = 0, secondsFeatures = 0, secondsDecimate = 0, seconds = 0;
};

/// The checks runTiledPipeline() makes before reading the input.
/// @throws um::Error for a keep out of (0, 1] or a seam band that does not fit a tile
void checkTiledOptions(const TiledPipelineOptions& options);

/// The sizes of the run (lattice, band, weld tolerance) from a split; the same in every
/// process given the same split and options.
/// @throws um::Error when the band does not fit a tile
TiledPlan planTiles(const SplitResult& split, const TiledPipelineOptions& options,
  const std::function<void(const std::string&)>& log = {});

/// Runs tile k = j * nx + i: reads and removes its scratch file, Poisson on core + margin,
/// exact crop, features, decimation with seam vertices locked, band split; writes the
/// interior to the piece file. Depends only on (plan, k, options), never on other tiles.
/// @throws um::Error on a read or write failure
TileRun runTile(const TiledPlan& plan, int k, const TiledPipelineOptions& options);

/// Which process runs each tile: the largest tiles (points with the margin) first, each to the
/// process with the fewest points so far (ties: the lower tile id, the lower process), so the
/// rule depends only on the split and the process count, never on timing.
/// @return per tile, its process in [0, processes)
std::vector<int> assignTiles(const SplitResult& split, int processes);

/// One log line of a run tile (the serial driver's wording).
std::string describeTileRun(const TiledPlan& plan, int k, const TileRun& run);

/// Writes / reads a TileRun (status, counts, piece path, seam part; host byte order) for a
/// process that did not run the tile. Throws um::Error on failure.
void writeTileRun(const std::string& path, const TileRun& run);
TileRun readTileRun(const std::string& path);

/// A SplitResult as bytes and back (to send the split from the process that made it).
std::string serializeSplit(const SplitResult& split);
SplitResult deserializeSplit(const std::string& bytes);

/// Sums over all tiles: the global budget's inputs.
struct TileTotals
{
  std::int64_t croppedFaces = 0, tileFaces = 0, interiorFaces = 0;
  int tilesRun = 0, tilesSkipped = 0;
};

/// Seam pass and outputs, one window after another: a window is a tile shifted by half (the
/// square around one tile corner, (nx + 1) x (ny + 1) of them, in rows), read from the tile results
/// on disk (the bands of the 2 seamWindowReach x 2 seamWindowReach tiles around its corner), zipped
/// (zipSeams()), and its own faces (centroid inside it) decimated with every vertex it shares with
/// another window or a piece locked, to its share of the global budget (the faces still owed,
/// in proportion of its band faces before the zip among those not yet seen, so the last window
/// closes the budget); then written to the merged mesh and dropped. A tile's piece and per-tile
/// mesh are written after the last row of windows that reads it. Memory: one window (its tiles'
/// bands) at a time, the tile results that the current row of windows reads (2 reach rows of
/// tiles' bands, each read once), plus the names of the shared vertices and the per-tile seam
/// faces of the tiles whose windows are not all done (about reach + 1 rows of tiles).
/// Reads and removes the tile results and piece files. Fills the report's seam, budget and
/// output figures; its zip counts are sums over the windows, where each stretch of seam is
/// zipped by the two windows that hold it (seamBoundaryEdges: of the written faces, once).
/// @param runFiles  per tile, its writeTileRun() file ("" for a tile that did not run)
/// @throws um::Error when no tile ran, or on an internal error or a read or write failure
/// @param windowOwner     empty: this process prepares every window itself; else the
///                        assignSeamWindows() of the run: this process prepares the windows of
///                        process 0 and reads the others' from their prepareSeamWindows() files
///                        (removing them)
/// @param othersPrepared  called once before the first window of another process is read; it
///                        returns when every other process has prepared its windows (a barrier)
///                        or throws
void finishTiledPipeline(const TiledPlan& plan, const std::vector<std::string>& runFiles,
  const TileTotals& totals, const TiledPipelineOptions& options, TiledPipelineReport& report,
  const std::vector<int>& windowOwner = {}, const std::function<void()>& othersPrepared = {});

/// Which process prepares each seam window (read, zip, own faces and context: the seam pass
/// without its decimations, which need the budget of the windows before and stay in
/// finishTiledPipeline()), windows in row order ((nx + 1) x (ny + 1), or 1 for
/// seamWindowReach <= 0): runs of consecutive windows, cut where the cost so far (the points of
/// the tiles a window reads) passes a process's share, so each process reads each of its tiles
/// once. Depends only on its arguments (never on timing); any assignment gives the same output.
/// @param tileCost  per tile, the faces of its seam part (TileRun::seam); empty: its points
/// @return per window, its process in [0, processes)
std::vector<int> assignSeamWindows(const TiledPlan& plan, const TiledPipelineOptions& options,
  int processes, const std::vector<std::int64_t>& tileCost = {});

/// Prepares the windows that `owner` gives to `process` (not 0: finishTiledPipeline() prepares
/// those), in row order, each to
/// scratchDir/window_<w>.prep (written atomically). Reads each tile result once while the rows
/// of windows that read it are done (2 seamWindowReach rows of tile results at a time); leaves
/// the tile results in place for the other processes and finishTiledPipeline().
/// @throws um::Error on a read or write failure
void prepareSeamWindows(const TiledPlan& plan, const std::vector<std::string>& runFiles,
  const TiledPipelineOptions& options, const std::vector<int>& owner, int process);

/// Seconds since t (the stages' timings).
inline double secondsSince(std::chrono::steady_clock::time_point t)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The feature rule of one decimation: FeaturePenalty::Lines gets the mesh's own crease lines
/// (edges sharper than 30 degrees between marked vertices, as vtkFeaturePreservingDecimate
/// derives them) and keeps the mask for the final fit's feature weight; the other penalties
/// get the mask itself.
void setDecimateFeatures(
  DecimateOptions& d, const TriangleMesh& mesh, const std::vector<std::uint8_t>& mask);
} // namespace tiles
} // namespace um
