// LAS point clouds (ASPRS LAS 1.0-1.4, point data formats 0-10): the VTK-free core of
// vtkUrbanMeshLASReader and of the CLI's .las reader and writer. Plain C++17, no VTK.
//
// Reading streams: the header and the VLRs/EVLRs are read and checked first (every size and
// offset against the file size, so a lying header gives an error before any allocation), then the
// point records are read in chunks of `ReadOptions::chunkPoints`, decoded, filtered (classes,
// bounds) and only the kept points are stored. Memory is proportional to the kept points.
//
// Coordinates: X*scale+offset is computed in double precision and returned as DOUBLE absolute
// coordinates (PointCloud::xyz). Callers that store float32 (VTK points, PLY) should subtract an
// origin first: suggestedOrigin() gives one (the header bounds' centre rounded to whole units),
// which the VTK reader keeps as field data so that nothing is lost.
//
// LAZ (compressed LAS, recognised by the point format's compression bits) of point formats 0-3
// (LASzip 2.x items) and 6-8 (the layered LAS 1.4 compressor) is decoded chunk by chunk by our
// own implementation of the LAZ specification (umLaz*.h), and written for .laz paths.
//
// \bug LAZ of formats 4, 5, 9, 10 (waveforms) is refused with a message; layered item version 4
//      is decoded, not written. Waveform packets and extra bytes are
//      skipped, NIR (8, 10) is not returned. In formats 0-5 the classification is the low 5 bits
//      (the LAS 1.1+ reading; LAS 1.0 files using all 8 bits lose the top 3).
#pragma once

#include "umScratchVector.h"
#include "umTypes.h"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace um
{
namespace las
{
/// Thrown for every bad file (one line naming the file and the problem).
class LasError : public Error
{
public:
  explicit LasError(const std::string& what)
    : Error(what)
  {
  }
};

/// What a point data format carries.
struct FormatTraits
{
  std::uint16_t minRecordLength; ///< bytes of the standard fields
  bool extended;                 ///< formats 6-10: 4-bit returns, 8-bit classes
  int gpsTimeOffset;             ///< byte offset of GPS time in the record, -1 if none
  int rgbOffset;                 ///< byte offset of red, green, blue (uint16 each), -1 if none
};

/// Traits of format 0-10; throws LasError for other values.
FormatTraits formatTraits(int pointFormat);

/// The public header block and what the VLRs said, as read (compression bits removed).
struct Header
{
  int versionMajor = 1;
  int versionMinor = 2;
  int pointFormat = 0;
  std::uint16_t recordLength = 0;
  std::uint16_t headerSize = 0;
  std::uint32_t offsetToPoints = 0;
  std::uint32_t vlrCount = 0;
  std::uint32_t evlrCount = 0;
  std::uint64_t evlrStart = 0;
  std::uint16_t globalEncoding = 0;
  std::uint64_t pointCount = 0; ///< the 64-bit count of LAS 1.4 when set, else the legacy one
  std::array<double, 3> scale{ { 0.001, 0.001, 0.001 } };
  std::array<double, 3> offset{ { 0, 0, 0 } };
  std::array<double, 3> min{ { 0, 0, 0 } };
  std::array<double, 3> max{ { 0, 0, 0 } };
  std::string systemId;
  std::string software;
  bool compressed = false; ///< LAZ
  /// The CRS: the OGC WKT of the WKT VLR (2112) if present, else from the GeoTIFF keys VLR
  /// (34735): "EPSG:<horizontal>[+<vertical>]" when the keys name EPSG codes, otherwise
  /// "GeoTIFF keys: id=value ..." so that nothing is silently dropped. Empty if none.
  std::string crs;
};

/// The arrays of a PointCloud: std::vectors whose resize() does not zero-fill and whose large
/// blocks are on huge pages (um::ScratchVec). Why: the first touch of the output memory, not
/// the decoding, was most of a read on this project's VM (a page fault per 4 KB).
template <class T>
using Array = ScratchVec<T>;

/// Per-point data; the attribute vectors are empty when the format lacks them.
struct PointCloud
{
  Array<double> xyz; ///< x0 y0 z0 x1 ..., absolute, scale and offset applied
  Array<std::uint8_t> classification;
  Array<std::uint16_t> intensity;
  Array<std::uint8_t> returnNumber;
  Array<std::uint8_t> numberOfReturns;
  Array<double> gpsTime;    ///< formats 1, 3-10
  Array<std::uint16_t> rgb; ///< r0 g0 b0 r1 ..., formats 2, 3, 5, 7, 8, 10
  std::size_t size() const { return xyz.size() / 3; }
};

/// Options of readLas().
struct ReadOptions
{
  /// Keep only points whose class is listed (empty: every class). E.g. {6} buildings, {2, 6}.
  std::vector<int> classes;
  /// Keep only points inside [boundsMin, boundsMax] (inclusive, absolute coordinates).
  bool useBounds = false;
  std::array<double, 3> boundsMin{ { 0, 0, 0 } };
  std::array<double, 3> boundsMax{ { 0, 0, 0 } };
  /// Records read and decoded per chunk.
  std::size_t chunkPoints = 1 << 16;
  /// Progress in [0,1] between chunks; returning false throws um::Aborted.
  ProgressCallback progress;
};

/// A file read by readLas().
struct LasFile
{
  Header header;
  PointCloud points;
};

/// Reads and checks the header and the (E)VLRs only.
///
/// @param[in] path  the file
/// @return the header, its CRS filled in
/// @throws LasError for a missing, truncated or inconsistent file, or LAZ this reader cannot decode
Header readLasHeader(const std::string& path);

/// Reads a LAS file, streaming, keeping the points that pass the filters.
///
/// @param[in] path     the file (LAS or LAZ, whatever its extension)
/// @param[in] options  class and bounds filters, chunk size, progress
/// @return header and kept points
/// @throws LasError for bad input, Aborted if progress asked to stop
LasFile readLas(const std::string& path, const ReadOptions& options = ReadOptions());

/// Receives the kept points of one chunk (at most ReadOptions::chunkPoints; never empty). The
/// cloud is reused for the next chunk: copy what must outlive the call.
using ChunkSink = std::function<void(const PointCloud& chunk)>;

/// Streams a LAS file chunk by chunk through `sink` without storing it: for files larger than
/// memory, or for a consumer that reduces (counts, grids, writes elsewhere). Memory is one chunk.
///
/// @param[in] path     the file
/// @param[in] options  class and bounds filters, chunk size, progress
/// @param[in] sink     called once per chunk that kept points, in file order
/// @return the header
/// @throws LasError for bad input (possibly after some chunks were delivered, if the file
///         changes while it is read), Aborted if progress asked to stop
Header streamLas(const std::string& path, const ReadOptions& options, const ChunkSink& sink);

/// Receives `count` raw point records of `recordLength` bytes each (as stored in LAS, as decoded
/// from LAZ): every field, also those PointCloud does not carry (scan angle, user data, point
/// source id, extra bytes). The buffer is reused for the next call.
using RecordSink =
  std::function<void(const unsigned char* records, std::size_t count, std::size_t recordLength)>;

/// Streams the raw point records of a LAS or LAZ file, in file order, `chunkPoints` at a time
/// (no filters): for tools that convert or compare records.
/// @throws LasError as readLas()
Header streamRecords(const std::string& path, std::size_t chunkPoints, const RecordSink& sink);

/// An origin to subtract before storing float32 coordinates: the centre of the header bounds
/// rounded to whole units (so that origin + float keeps the scale step for extents up to ~100 km
/// at 1 mm).
std::array<double, 3> suggestedOrigin(const Header& header);

/// The message for LAZ input this reader cannot decode (names the file and how to convert it).
std::string lazNotSupportedMessage(const std::string& path);

/// Options of writeLas().
struct WriteOptions
{
  /// Point data format 0-3 (written as LAS 1.2) or 6-8 (LAS 1.4); -1 chooses from the data:
  /// the smallest of 0-3 holding the attributes present, or 6/7 when a class > 31 or a return
  /// number/count > 7 needs the extended fields.
  int pointFormat = -1;
  /// Quantisation step per axis (must be > 0).
  std::array<double, 3> scale{ { 0.001, 0.001, 0.001 } };
  /// The offset per axis; when `autoOffset`, the data's minimum rounded down to whole units.
  bool autoOffset = true;
  std::array<double, 3> offset{ { 0, 0, 0 } };
  /// Written as a WKT VLR, or as a GeoTIFF keys VLR when it is "EPSG:<n>" (empty: none).
  std::string crs;
  std::string software = "UrbanMesh";
  /// LAZ (compressed: formats 0-3 as LASzip 2.x, 6-8 with the layered compressor) or plain LAS.
  enum class Compression
  {
    ByExtension, ///< LAZ when the path ends in ".laz" (any case)
    None,
    Laz
  };
  Compression compression = Compression::ByExtension;
  /// Points per LAZ chunk (LASzip's default): readers decode, and can seek to, one at a time.
  std::uint32_t lazChunkPoints = 50000;
};

/// Writes a LAS or LAZ file (to `path`.part, renamed on success: no half output).
/// Missing attributes are written as 0 (returns as 1 of 1).
///
/// @param[in] path     the output
/// @param[in] points   the cloud; attribute vectors empty or of the cloud's size
/// @param[in] options  format, scale, offset, CRS
/// @return the point format written
/// @throws LasError if a coordinate does not fit the int32 grid of scale/offset, a value does
///         not fit the format (class > 31 in 0-3...), sizes disagree, or the file cannot be
///         written
int writeLas(
  const std::string& path, const PointCloud& points, const WriteOptions& options = WriteOptions());
} // namespace las
} // namespace um
