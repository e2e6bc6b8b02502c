// The tiled, bounded-memory pipeline: split -> per tile (Poisson on core +
// margin, exact crop at the core, features, decimation with the seam vertices
// locked) -> seam pass (zip the seams, re-decimate a band around them to the
// global budget; decimateBandOnce: the tiles leave the band whole) -> per-tile meshes and one merged mesh streamed to disk.
// VTK-free; `urbanmesh pipeline --tile-size` and um_tiles_pipeline drive it.
// How to run it and what it measured: Documentation/TiledPipeline.md.
#pragma once

#include "umDecimate.h"
#include "umNormalEstimation.h"
#include "umScreenedPoisson.h"
#include "umStructureTensorFeatures.h"
#include "umTileSeam.h"
#include "umTileSplit.h"

#include <functional>
#include <string>

namespace um
{
namespace tiles
{
/// Options of runTiledPipeline(). Stage options are the core modules' (their
/// defaults are the VTK filters'); the budget fields of `decimate` are ignored
/// (see keep / targetFaces).
struct TiledPipelineOptions
{
  TilingOptions tiling;
  std::string scratchDir; ///< existing folder for the split and the pieces
                          ///< (caller removes it)
  std::string tileDir;    ///< "": no per-tile meshes; else tile_<i>_<j>.ply written there
  std::string merged;     ///< "": no merged mesh; else its path (binary PLY, doubles)

  bool useInputNormals = true; ///< use the file's normals when it has them
  bool repairNormals = true;   ///< orientNormals() on given normals (as vtkPoissonSurface)
  NormalOptions normals;
  PoissonOptions poisson;
  double trimDistance = 0; ///< > 0: trimBySampleDistance() before the crop
  bool features = true;    ///< structure-tensor features -> DecimateOptions::featureMask
  FeatureOptions featureOptions;
  DecimateOptions decimate;

  /// The one global budget over the scene: keep this fraction of the cropped
  /// Poisson faces (targetFaces < 0), or this many faces.
  double keep = 0.1;
  std::int64_t targetFaces = -1;
  /// Seam band half-width (input units); < 0: max(4 cells, 3 cells /
  /// sqrt(keep)), with the finest Poisson cell of a tile (tile + 2 margins) *
  /// scale / 2^depth.
  double bandWidth = -1;
  /// Lock the band's vertices in the per-tile decimation, so the band is decimated once, in the
  /// seam pass, with both sides of each seam present. false (default): the tiles decimate the
  /// band too, around their locked seam vertices; the seams then stay several times denser than
  /// the rest (17.7% of the output's vertices on a seam plane on 40 m tiles at keep 0.1; 2.3%
  /// with true) and the interiors are decimated further to pay for them.
  /// \bug true is not the default yet: on a 3M-point district (136 m tiles) the zip left 5 seam
  ///      boundary edges (0 with false) and the run took 18.5% more CPU (the seam pass decimates
  ///      the band from full resolution; windows read 4.6x the faces).
  bool decimateBandOnce = false;
  /// Tiles read by a seam window on each side of its corner (finishTiledPipeline()): it zips
  /// the seams of those 2 reach x 2 reach tiles and keeps its own faces, so two windows agree
  /// on a gap loop across their border when the loop stays within reach - 1/2 tiles of it.
  /// Memory of the seam pass grows with reach^2 (tiles' bands), never with the scene.
  int seamWindowReach = 2;
  /// Weld tolerance of the zip; < 0: half a finest cell.
  double weldTolerance = -1;
  /// Put every tile's Poisson octree on one global lattice whose planes include the cut planes
  /// (PoissonOptions::cubeSize/cubeCentre; the cell is tile / k for an even k, as close to
  /// (tile + 2 margins) * scale / 2^depth as allowed): both sides of a seam then sample the
  /// implicit function at the same nodes and cut on lattice faces, so their polylines nearly
  /// coincide. Falls back to per-tile cubes when the scene is taller than the cube.
  bool alignLattice = true;
  /// Tiles whose core + margin holds fewer points are skipped (with a log
  /// line).
  std::int64_t minTilePoints = 50;
  std::function<void(const std::string&)> log;
  /// Called once after the last tile, before the seam pass, while the tile results are in
  /// scratchDir (um_tiles_pipeline --save-tiles copies them there to time the seam pass alone).
  std::function<void()> afterTiles;
};

/// Figures of one run.
struct TiledPipelineReport
{
  SplitResult split;
  int tilesRun = 0, tilesSkipped = 0;
  double cellSize = 0, bandWidth = 0, weldTolerance = 0;
  bool latticeAligned = false;
  std::int64_t croppedFaces = 0;       ///< Poisson faces inside the cores (the budget's base)
  std::int64_t targetFaces = 0;        ///< global target
  std::int64_t tileFaces = 0;          ///< after the per-tile decimations
  std::int64_t interiorFaces = 0;      ///< of those, outside the seam bands
  int seamWindows = 0;                 ///< windows of the seam pass, (nx + 1) * (ny + 1)
  std::int64_t largestWindowFaces = 0; ///< faces read by the largest window (its working set)
  std::int64_t bandFacesBefore = 0;    ///< in the bands after the zip
  std::int64_t bandFacesAfter = 0;     ///< after the seam pass
  std::int64_t finalFaces = 0, finalVertices = 0;
  ZipReport zip;
  double secondsSplit = 0, secondsTiles = 0, secondsSeams = 0, secondsWrite = 0;
  double secondsPoisson = 0, secondsFeatures = 0, secondsDecimate = 0;
  /// CPU seconds of this process (all its threads) in the split, the tiles and the seam pass,
  /// and of the seam pass's parts: reading the tile results, zipping, decimating the windows.
  double cpuSplit = 0, cpuTiles = 0, cpuSeams = 0;
  double cpuSeamRead = 0, cpuSeamZip = 0, cpuSeamDecimate = 0;
  std::int64_t largestTilePoints = 0;
  double peakTilesMiB = 0;    ///< peak resident memory (VmHWM) when the last tile was done
  double seamResidentMiB = 0; ///< largest resident memory (VmRSS) seen at the end of a window
};

/// Runs the tiled pipeline on a point file. Memory: one tile's stages at a time, then one
/// seam window (the bands of 2 seamWindowReach x 2 seamWindowReach tiles, finishTiledPipeline())
/// at a time; the scene is never held.
///
/// @throws um::Error on bad input (nothing is written to `merged` then;
/// per-tile meshes are
///         written atomically, one by one)
/// \bug The names of the vertices shared across windows and the per-tile seam faces are kept
///      for the tiles whose windows are not all done, about seamWindowReach + 1 rows of tiles
///      (small: the window rims and those rows' band faces), so that part grows with the
///      scene's width.
/// \bug A gap loop of the zip longer than the window reach is closed differently by two
///      windows and leaves a crack at their border (measured on 3.5 m tiles of a coarse
///      building, not on 60 m district tiles); seamWindowReach = 0 (one window) has none.
/// \bug A seam next to a skipped tile, or where one tile trimmed a surface its
/// neighbour kept,
///      stays open (counted in ZipReport::seamBoundaryEdges).
TiledPipelineReport runTiledPipeline(const std::string& input, const TiledPipelineOptions& options);

/// Peak resident memory of this process (VmHWM), MiB; 0 where /proc is missing.
double peakResidentMiB();
/// Resident memory of this process now (VmRSS), MiB; 0 where /proc is missing.
double residentMiB();
/// CPU time (user + system) of this process so far, all threads, seconds.
double cpuSeconds();
} // namespace tiles
} // namespace um
