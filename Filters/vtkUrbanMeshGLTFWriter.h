/**
 * @class   vtkUrbanMeshGLTFWriter
 * @brief   writes a vtkPolyData as glTF 2.0 binary (.glb), optionally Draco-compressed
 *
 * Writes the triangles of the input (polygons with more than three corners and strips are
 * triangulated; vertices and lines are ignored) with, optionally, the point normals and vertex
 * colours, through the VTK-free core (Filters/Core/Web/umGlb.h):
 * - positions are float32 relative to the centre of the bounding box, kept in the glTF node's
 *   translation, so UTM/RD coordinates keep millimetres; a field-data array `Offset` (3 values,
 *   as vtkUrbanMeshLASReader writes when it recentres) is added back first, so the file is at
 *   the real coordinates;
 * - glTF is y-up: the input's z goes to glTF's y (3D Tiles viewers turn it back);
 * - Draco (KHR_draco_mesh_compression) with a position error bound of PositionTolerance, or
 *   KHR_mesh_quantization (uint16 positions, int8 normals) when Quantize is on;
 * - ColorArrayName: a 3/4-component unsigned char point array is written as COLOR_0; any other
 *   point array is mapped (component 0) to a blue-white-red map over ColorRange (or its range
 *   when ColorRange is empty, min >= max); empty name: no colours.
 *
 * Bad input (no triangles, NaN/Inf coordinates) or an unwritable file gives one vtkErrorMacro
 * and no file (the writer writes a temporary and renames it).
 *
 * \bug One mesh and one primitive per file, no textures, no cell colours; vtkPolyData only.
 */
#ifndef vtkUrbanMeshGLTFWriter_h
#define vtkUrbanMeshGLTFWriter_h

#include "UrbanMeshFiltersModule.h" // for export macro
#include "vtkWriter.h"

class URBANMESHFILTERS_EXPORT vtkUrbanMeshGLTFWriter : public vtkWriter
{
public:
  static vtkUrbanMeshGLTFWriter* New();
  vtkTypeMacro(vtkUrbanMeshGLTFWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .glb file to write.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// Draco mesh compression (default on; an error when this build has no Draco). Off: float32.
  vtkSetMacro(Draco, bool);
  vtkGetMacro(Draco, bool);
  vtkBooleanMacro(Draco, bool);
  ///@}

  ///@{
  /// Largest position error Draco may make, in the units of the points (default 0.001: 1 mm in
  /// metres, the same as `urbanmesh export`).
  vtkSetClampMacro(PositionTolerance, double, 1e-9, 1e9);
  vtkGetMacro(PositionTolerance, double);
  ///@}

  ///@{
  /// KHR_mesh_quantization without Draco: uint16 positions (step: largest extent / 65535),
  /// int8 normals. Ignored with Draco. Default off.
  vtkSetMacro(Quantize, bool);
  vtkGetMacro(Quantize, bool);
  vtkBooleanMacro(Quantize, bool);
  ///@}

  ///@{
  /// Write the point normals (the active normals, else an array named "Normals"). Default on.
  vtkSetMacro(WriteNormals, bool);
  vtkGetMacro(WriteNormals, bool);
  vtkBooleanMacro(WriteNormals, bool);
  ///@}

  ///@{
  /// Point array written as vertex colours (see the class description); empty: none.
  vtkSetStringMacro(ColorArrayName);
  vtkGetStringMacro(ColorArrayName);
  ///@}

  ///@{
  /// Range of a scalar colour array mapped to colours; min >= max (default 0 0): its range.
  vtkSetVector2Macro(ColorRange, double);
  vtkGetVector2Macro(ColorRange, double);
  ///@}

  /// The offset of the last file written (bbox centre, real coordinates).
  vtkGetVector3Macro(Origin, double);

protected:
  vtkUrbanMeshGLTFWriter();
  ~vtkUrbanMeshGLTFWriter() override;

  void WriteData() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  char* FileName = nullptr;
  bool Draco = true;
  double PositionTolerance = 0.001;
  bool Quantize = false;
  bool WriteNormals = true;
  char* ColorArrayName = nullptr;
  double ColorRange[2] = { 0, 0 };
  double Origin[3] = { 0, 0, 0 };

private:
  vtkUrbanMeshGLTFWriter(const vtkUrbanMeshGLTFWriter&) = delete;
  void operator=(const vtkUrbanMeshGLTFWriter&) = delete;
};

#endif
