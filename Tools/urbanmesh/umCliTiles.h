// `urbanmesh pipeline --tile-size M` (or --tile-points N): the tiled,
// bounded-memory pipeline of Filters/Core/Tiles for scenes larger than memory.
// Declared here, hooked into umCliPipeline.
#pragma once

#include "umCliOptions.h"

namespace umCli
{
/// Declares --tile-size, --tile-points, --tile-margin, --tile-dir, --merged.
void addTilesOptions(Options& options);
/// True when the user asked for tiles.
bool tilesRequested(const Options& options);
/// Runs the tiled pipeline with the pipeline's options; returns the exit code.
int runTiledPipeline(const Options& options);
} // namespace umCli
