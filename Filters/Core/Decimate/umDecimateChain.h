// A level-of-detail chain from one decimation run: snapshots of one collapse sequence.
// VTK-free core of vtkFeaturePreservingLODChain and `urbanmesh lod`.
#pragma once

#include "umDecimate.h"

#include <vector>

namespace um
{
/// One level of decimateChain().
struct LodLevel
{
  /// Fraction of the input faces to keep, in (0,1]: the level's face target is
  /// ceil(inputFaces * (1 - (1 - keepFraction))), the target decimate() sets for
  /// targetReduction = 1 - keepFraction.
  double keepFraction = 0.1;
  /// >= 0: the level is also reached as soon as the cheapest remaining collapse has a queue key
  /// above this (as DecimateOptions::maxError). < 0: by its face target only.
  double maxError = -1;
};

/// Decimates `input` once, through every level, and returns each level as it stood when the
/// run reached it: the levels are snapshots of ONE collapse sequence, so a coarser level is
/// always a further decimation of every finer one, and a chain costs about one decimate() to
/// its smallest keepFraction (plus one output copy a level).
///
/// Why: a viewer that switches levels wants them consistent (a coarser level only removes
/// what the finer one had), and three separate decimations of a large scan cost three runs.
///
/// Order: the run visits the levels by decreasing keepFraction (ties keep their given order); a
/// level is reached when the face count is at or below its target or the next queue key is
/// above its maxError (whichever comes first), at or after the level before it; the result
/// vector is in the order the levels were GIVEN (result i is levels[i]).
///
/// What holds: every level satisfies the guarantees of decimate() with the same options
/// (manifold, no flips beyond maxNormalDeviationDeg, quality, topology, locks, feature rules),
/// since it is a state of the same collapse loop. The parallel phase (DecimateOptions::
/// partitions) aims at the FIRST level visited (the largest keepFraction), never past it; the
/// global queue then runs through the other levels. Hence the first level visited is identical,
/// bit for bit, to decimate() with targetReduction = 1 - keepFraction (and that level's
/// maxError); the coarser levels are not identical to independent decimate() runs to their
/// targets (those run their parallel phase to their own target), they follow the global
/// cheapest-first order from the first level on. Each result's counters (collapses, rejected*,
/// refreshPasses, additivePenalty, targetNotReached) are those of the run when the level was
/// taken. Identical for any DecimateOptions::threads (the project rule).
///
/// @param input   triangle mesh, as for decimate()
/// @param levels  one entry a level, any order; duplicates give equal levels
/// @param options as for decimate(); targetReduction and targetFaces are ignored (the levels
///                give the targets); options.maxError >= 0 applies to every level (the smaller
///                of it and the level's own); progress runs once over the whole chain
/// @return one DecimateResult a level, in the order of `levels`
/// @throws um::Error on an empty `levels`, a keepFraction outside (0,1] or not finite, and
///         whatever decimate() throws; um::Aborted when the progress callback asks to stop
///
/// \bug The levels after the first visited are not what decimate() alone gives at their target
///      (see above): on the benchmark scans their mean distance was within 1% of an independent
///      run's, their maximum up to 27% higher (Testing/Benchmarks/results/2026-12-20_lod_chain.md).
/// \bug The parallel phase runs once, to the first level: the rest is the serial global queue
///      (a chain 0.1/0.03/0.01 took 1.02-1.16x one decimate() to 0.01 on 1.5M faces, 2 threads).
/// \bug Memory: the peak holds the decimator's working state and every level already taken.
std::vector<DecimateResult> decimateChain(
  const TriangleMesh& input, const std::vector<LodLevel>& levels, const DecimateOptions& options);

/// Same, one level a keep fraction (no maxError but options.maxError); results in the order of
/// `keepFractions`.
std::vector<DecimateResult> decimateChain(const TriangleMesh& input,
  const std::vector<double>& keepFractions, const DecimateOptions& options);
} // namespace um
