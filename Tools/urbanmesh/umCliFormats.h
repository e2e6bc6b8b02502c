// The file formats of the urbanmesh tool: ONE table from extension to reader and writer.
// Reading and writing dispatch through it, and the help text, the lists in error messages and
// the "does this format keep the feature arrays" checks are made from it, so that a format
// added here is read, written, listed and checked everywhere at once.
//
// To add a format: write its read and/or write function (a file per format, declared below) and
// add one row to the table in umCliFormats.cxx; umCliFormatsTest then checks it round-trips and
// is listed in --help.
#pragma once

#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkPolyData;

namespace umCli
{
/// Reads `path` (known to exist and not to be empty); throws RunError with one line.
using ReadFunction = vtkSmartPointer<vtkPolyData> (*)(const std::string& path);
/// Writes `data` to `file` (a temporary; messages name `shownPath`); throws RunError.
using WriteFunction = void (*)(
  vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);

/// One row of the table.
struct Format
{
  const char* extension; ///< lower case with the dot, ".ply"
  const char* summary;   ///< one line for the help and the README
  ReadFunction read;     ///< nullptr: not read
  WriteFunction write;   ///< nullptr: not written
  bool writesFaces;      ///< the writer keeps polygons (otherwise points only)
  bool writesAllArrays;  ///< the writer keeps every point array (IsFeature, FeatureClass...)
};

/// The table, in the order it is listed.
const std::vector<Format>& formats();

/// The row of `extension` (lower case, with the dot), or nullptr.
const Format* findFormat(const std::string& extension);

/// Kinds of extension lists.
enum class Listed
{
  Readable,
  Writable,
  WritableMesh,     ///< writers that keep faces
  WritableAllArrays ///< writers that keep every point array
};

/// ".ply .obj .off ..." (space separated, table order).
std::string extensionList(Listed which);

/// The formats block of `urbanmesh --help`: one line per extension with read/write and summary.
std::string formatsHelp();

// The readers and writers the table names, one file per family.
// umCliPly.cxx: vtkPLYReader after a header-against-size check; own writer (vtkPLYWriter of
// VTK 9.1 drops normals).
vtkSmartPointer<vtkPolyData> readPly(const std::string& path);
void writePly(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);
// umCliOff.cxx: ASCII OFF, own reader and writer.
vtkSmartPointer<vtkPolyData> readOff(const std::string& path);
void writeOff(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);
// umCliTextFormats.cxx: text point clouds (XYZ, Semantic3D, PTS...), by column count.
vtkSmartPointer<vtkPolyData> readTextCloud(const std::string& path);
void writeXyz(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);
// umCliVtkFormats.cxx: VTK's own readers and writers.
vtkSmartPointer<vtkPolyData> readObj(const std::string& path);
void writeObj(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);
vtkSmartPointer<vtkPolyData> readVtp(const std::string& path);
void writeVtp(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);
vtkSmartPointer<vtkPolyData> readLegacyVtk(const std::string& path);
void writeLegacyVtk(
  vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);

// umCliLas.cxx: LAS and LAZ through vtkUrbanMeshLASReader (absolute double coordinates) and the
// um_las writer (LAZ of point formats 0-3 and 6-8; others get the "convert with ..." message).
vtkSmartPointer<vtkPolyData> readLas(const std::string& path);
void writeLas(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);
// umCliGlb.cxx: glTF binary through vtkUrbanMeshGLTFWriter (Draco when built in).
void writeGlbFile(
  vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);
void writeLaz(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii);
class Options;
/// --classes and --bounds of convert and pipeline: the classes and the box (file coordinates,
/// inclusive) readLas() keeps from now on (none given: all). Throws UsageError for a bad list
/// or an input that is not .las/.laz.
void setLasClasses(const Options& options, const std::string& input);

/// The horizontal EPSG code of the field data `CRS` the LAS reader sets ("EPSG:28992+5709",
/// or the WKT of a projected CRS with an EPSG identifier); 0 when there is none.
int epsgOfCrs(vtkPolyData* data);

/// "'path'": how messages name files.
inline std::string inQuotes(const std::string& path)
{
  return "'" + path + "'";
}
} // namespace umCli
