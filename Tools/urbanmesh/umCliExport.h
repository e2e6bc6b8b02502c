// urbanmesh export: levels of detail of a mesh as .glb files and a 3D Tiles 1.1 tileset.json.
#pragma once

#include "umDecimate.h"

#include <vector>

namespace umCli
{
/// The levels of detail of `input`, one per fraction of faces kept, in the order of `keep`.
/// For now one um::decimate per level from the input; the LOD chain (um::decimateChain, one
/// pass for all levels) replaces this body at merge. A fraction of 1 is the input itself.
/// @param input    triangle mesh
/// @param keep     fractions of the faces to keep, each in (0, 1]
/// @param options  decimation options; targetReduction is set per level
/// @throws um::Error from the decimator
std::vector<um::TriangleMesh> makeLevels(
  const um::TriangleMesh& input, const std::vector<double>& keep, const um::DecimateOptions& options);

/// The options `urbanmesh decimate` uses by default (vtkFeaturePreservingDecimate's defaults)
/// for a mesh without feature marks: no feature penalty.
um::DecimateOptions defaultExportDecimateOptions(int threads);
} // namespace umCli
