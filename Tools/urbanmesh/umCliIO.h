// Reading and writing the urbanmesh tool's inputs and outputs. The format is chosen by the
// file's extension through the one table of umCliFormats.h; outputs are written atomically
// (umCliAtomicWrite.h). This file holds the policies shared by every format: an input must exist,
// not be empty and have points; a point cloud loses its non-finite points (with a warning), a mesh
// with one is refused; an output's extension and directory are checked before any work.
#pragma once

#include "vtkSmartPointer.h"

#include <string>

class vtkPolyData;

namespace umCli
{
/// Reads `path`; throws RunError (one-line message) when it is missing, unreadable, of an
/// unsupported extension, malformed or has no points. Non-finite points of a point cloud are
/// dropped (with a warning); a mesh with non-finite coordinates is refused.
vtkSmartPointer<vtkPolyData> readPolyData(const std::string& path);

/// Throws RunError unless `path` has an extension this tool writes and its directory exists
/// (created first when `createDirectory`). Call before the work, so bad outputs fail fast.
void checkOutputPath(const std::string& path, bool createDirectory = false);

/// Writes `data` to `path` atomically; throws RunError on failure (nothing is left behind).
void writePolyData(vtkPolyData* data, const std::string& path, bool ascii);

/// True when `data` has polygons or triangle strips.
bool hasSurface(vtkPolyData* data);

/// Number of triangles after triangulating polygons and strips.
long long countTriangles(vtkPolyData* data);

/// Lower-case extension with the dot (".ply"), "" when none.
std::string extensionOf(const std::string& path);
} // namespace umCli
