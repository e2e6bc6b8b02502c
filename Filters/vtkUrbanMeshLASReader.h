/**
 * @class   vtkUrbanMeshLASReader
 * @brief   reads LiDAR point clouds from LAS 1.0-1.4 files (point formats 0-10) and LAZ (0-3, 6-8)
 *
 * A reader (a source) on the VTK-free um::las core: the records are streamed in chunks and the
 * class and bounds filters are applied while reading, so memory follows the kept points. The
 * output is a vtkPolyData of points with one vertex cell each and the point arrays
 * `Classification`, `Intensity`, `ReturnNumber`, `NumberOfReturns` (unsigned char / short), and
 * `GpsTime` (double) and `RGB` (3 x unsigned short, as stored) where the point format has them.
 *
 * Coordinates: scale and offset are applied in double precision. With Recentre on (default) the
 * points are float32 relative to an origin (the header bounds' centre rounded to whole units), so
 * that national grid coordinates such as (85000, 446000) keep the scale step; the absolute
 * coordinate is point + origin. With Recentre off the points are absolute doubles.
 * Field data: `Offset` (3 doubles, the origin subtracted; zeros without Recentre) and `CRS`
 * (one string: the WKT of the file, or "EPSG:<code>[+<vertical>]" from its GeoTIFF keys; empty
 * when the file has none).
 *
 * A missing or bad file (wrong signature, truncated, a point count larger than the file, a record
 * shorter than its format, an unknown format, zero scale...) gives one vtkErrorMacro and an empty
 * output. LAZ (compressed) files of point formats 0-3 and 6-8 are decoded chunk by chunk with
 * the same filters; other LAZ gives one error saying how to convert it.
 *
 * \bug LAZ of point formats 4, 5, 9, 10 is not decoded; waveform packets, extra bytes and NIR
 *      are not read.
 */
#ifndef vtkUrbanMeshLASReader_h
#define vtkUrbanMeshLASReader_h

#include "UrbanMeshFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <string> // for the CRS

class URBANMESHFILTERS_EXPORT vtkUrbanMeshLASReader : public vtkPolyDataAlgorithm
{
public:
  static vtkUrbanMeshLASReader* New();
  vtkTypeMacro(vtkUrbanMeshLASReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The .las file to read.
   */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /**
   * Classes to keep, as a list of numbers separated by commas or spaces ("6" buildings, "2,6"
   * ground and buildings). Empty (default): every class. A value outside 0-255 is an error.
   */
  vtkSetStringMacro(Classes);
  vtkGetStringMacro(Classes);
  ///@}

  ///@{
  /**
   * Keep only points inside Bounds (xmin xmax ymin ymax zmin zmax, absolute file coordinates,
   * inclusive). Default off.
   */
  vtkSetMacro(UseBounds, bool);
  vtkGetMacro(UseBounds, bool);
  vtkBooleanMacro(UseBounds, bool);
  vtkSetVector6Macro(Bounds, double);
  vtkGetVector6Macro(Bounds, double);
  ///@}

  ///@{
  /**
   * Store float32 points relative to an origin kept in field data `Offset` (default on), or
   * absolute double points (off).
   */
  vtkSetMacro(Recentre, bool);
  vtkGetMacro(Recentre, bool);
  vtkBooleanMacro(Recentre, bool);
  ///@}

  ///@{
  /**
   * After an update: the origin subtracted from the points, the CRS, and the point count and
   * point data format the header declares.
   */
  vtkGetVector3Macro(Offset, double);
  const char* GetCRS() const { return this->CRS.c_str(); }
  vtkGetMacro(HeaderPointCount, vtkIdType);
  vtkGetMacro(PointFormat, int);
  ///@}

  /**
   * True if the file starts with the LAS signature (compressed or not).
   */
  static bool CanReadFile(const char* fileName);

protected:
  vtkUrbanMeshLASReader();
  ~vtkUrbanMeshLASReader() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  char* Classes = nullptr;
  bool UseBounds = false;
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
  bool Recentre = true;

  double Offset[3] = { 0, 0, 0 };
  std::string CRS;
  vtkIdType HeaderPointCount = 0;
  int PointFormat = -1;

private:
  vtkUrbanMeshLASReader(const vtkUrbanMeshLASReader&) = delete;
  void operator=(const vtkUrbanMeshLASReader&) = delete;
};

#endif
