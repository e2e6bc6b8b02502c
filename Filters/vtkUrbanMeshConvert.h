// Moves arrays between VTK data objects and the VTK-free core's plain types.
// Private to the module: not wrapped, not installed.
#ifndef vtkUrbanMeshConvert_h
#define vtkUrbanMeshConvert_h

#include "umTypes.h"

#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataArray;
class vtkPointSet;
class vtkPolyData;
class vtkPoints;

namespace vtkUrbanMeshConvert
{
/// Copies the points of `input`; false (with `error`, naming the first bad point) when there are
/// none or one is NaN/Inf. threads: worker threads of the copy (0: default).
bool ToPoints(
  vtkPointSet* input, std::vector<um::Vec3>& points, std::string& error, int threads = 0);

/// Triangle mesh from the polygons and strips of `input` (polygons with more than three corners
/// are triangulated by vtkTriangleFilter); vertices and lines are ignored. False (with `error`)
/// for no points, NaN/Inf coordinates or no polygon at all. threads: as for ToPoints().
bool ToTriangleMesh(
  vtkPolyData* input, um::TriangleMesh& mesh, std::string& error, int threads = 0);

/// vtkPoints of the given data type (VTK_FLOAT or VTK_DOUBLE) holding `points`.
vtkSmartPointer<vtkPoints> NewPoints(const std::vector<um::Vec3>& points, int dataType);

/// A polydata of triangles, points in the given data type.
vtkSmartPointer<vtkPolyData> NewPolyData(const um::TriangleMesh& mesh, int dataType);

/// The point data type of `input`, VTK_FLOAT when it has no points.
int PointDataType(vtkPointSet* input);

/// A progress callback forwarding to algorithm->UpdateProgress(begin + f * (end - begin)) and
/// returning false once the algorithm's AbortExecute flag is set. Calls from threads other than
/// the one that made it only read the abort flag: VTK observers are not thread-safe.
um::ProgressCallback Progress(vtkAlgorithm* algorithm, double begin = 0.0, double end = 1.0);

/// One byte per tuple of the first component: 1 where it is non-zero (NaN counts as zero).
std::vector<std::uint8_t> ToMask(vtkDataArray* array);
}

#endif
// VTK-HeaderTest-Exclude: vtkUrbanMeshConvert.h
