// Readers and writers of the urbanmesh tool, chosen by file extension, and the atomic write
// (temporary file in the output's directory, renamed on success, removed on failure).
//
// Read: .ply (vtkPLYReader, normals kept), .obj (vtkOBJReader), .off (ASCII OFF, own reader),
// .vtp (vtkXMLPolyDataReader), .vtk (legacy polydata, vtkPolyDataReader), .xyz (x y z [nx ny nz]),
// .txt/.pts (Semantic3D "x y z intensity r g b"; any text cloud is recognised by its column count:
// 3 xyz, 4 xyz+intensity, 6 xyz+normals, 7 Semantic3D).
// Write: .ply (binary, or ASCII), .obj, .vtp (binary appended, or ASCII), .vtk (legacy), .off and
// .xyz (text).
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

/// Removes the temporary file of a write in progress (from a signal handler too).
void removePendingTemporary();

/// True when `data` has polygons or triangle strips.
bool hasSurface(vtkPolyData* data);

/// Number of triangles after triangulating polygons and strips.
long long countTriangles(vtkPolyData* data);

/// Lower-case extension with the dot (".ply"), "" when none.
std::string extensionOf(const std::string& path);
} // namespace umCli
