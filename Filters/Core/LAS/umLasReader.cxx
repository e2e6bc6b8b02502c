// LAS reading: header and (E)VLR checks, the CRS, then the point records in chunks.
// Layouts from the ASPRS LAS 1.0-1.4 specifications (all little endian).
#include "umLas.h"
#include "umLasIO.h"
#include "umLaz.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

namespace um
{
namespace las
{
FormatTraits formatTraits(int f)
{
  // minRecordLength, extended, gpsTimeOffset, rgbOffset
  switch (f)
  {
    case 0:
      return { 20, false, -1, -1 };
    case 1:
      return { 28, false, 20, -1 };
    case 2:
      return { 26, false, -1, 20 };
    case 3:
      return { 34, false, 20, 28 };
    case 4:
      return { 57, false, 20, -1 };
    case 5:
      return { 63, false, 20, 28 };
    case 6:
      return { 30, true, 22, -1 };
    case 7:
      return { 36, true, 22, 30 };
    case 8:
      return { 38, true, 22, 30 };
    case 9:
      return { 59, true, 22, -1 };
    case 10:
      return { 67, true, 22, 30 };
    default:
      throw LasError("unknown point data format " + std::to_string(f) + " (LAS knows 0-10)");
  }
}

std::string lazNotSupportedMessage(const std::string& path)
{
  return laz::unsupportedMessage(path, "a compressor this reader does not know");
}

namespace
{
std::string trimmed(const char* p, std::size_t n)
{
  std::size_t len = 0;
  while (len < n && p[len] != '\0')
  {
    ++len;
  }
  while (len > 0 && p[len - 1] == ' ')
  {
    --len;
  }
  return std::string(p, len);
}

// "EPSG:28992+5709" when the keys name EPSG codes directly, else every key listed.
std::string crsFromGeoKeys(const std::vector<unsigned char>& data)
{
  const std::size_t shorts = data.size() / 2;
  if (shorts < 4)
  {
    return std::string();
  }
  auto at = [&](std::size_t i) { return io::get<std::uint16_t>(data.data() + 2 * i); };
  const std::size_t keys = std::min<std::size_t>(at(3), (shorts - 4) / 4);
  int horizontal = 0;
  int vertical = 0;
  std::string all;
  for (std::size_t k = 0; k < keys; ++k)
  {
    const std::uint16_t id = at(4 + 4 * k);
    const std::uint16_t location = at(5 + 4 * k);
    const std::uint16_t value = at(7 + 4 * k);
    all += " " + std::to_string(id) + "=" +
      (location == 0 ? std::to_string(value) : "tag" + std::to_string(location));
    const bool code = location == 0 && value > 0 && value < 32767;
    if (code && id == 3072) // ProjectedCSTypeGeoKey
    {
      horizontal = value;
    }
    else if (code && id == 2048 && horizontal == 0) // GeographicTypeGeoKey
    {
      horizontal = value;
    }
    else if (code && id == 4096) // VerticalCSTypeGeoKey
    {
      vertical = value;
    }
  }
  if (horizontal != 0)
  {
    return "EPSG:" + std::to_string(horizontal) +
      (vertical != 0 ? "+" + std::to_string(vertical) : std::string());
  }
  return all.empty() ? std::string() : "GeoTIFF keys:" + all;
}

// A (E)VLR of interest: LASF_Projection (GeoTIFF keys, WKT) and laszip's.
struct VlrScan
{
  std::string wkt;
  std::string geoKeys;
  bool laszip = false;
  std::vector<unsigned char> laszipPayload;

  void look(io::File& file, const char* userId, std::uint16_t recordId, std::uint64_t payloadAt,
    std::uint64_t payloadSize)
  {
    const std::string user = trimmed(userId, 16);
    if (user == "laszip encoded" && recordId == 22204)
    {
      laszip = true;
      // a real one has 34 + 6 per item bytes (a handful of items)
      if (payloadSize <= 65535)
      {
        laszipPayload.resize(static_cast<std::size_t>(payloadSize));
        file.readAt(payloadAt, laszipPayload.data(), laszipPayload.size(), "the LASzip VLR");
      }
      return;
    }
    if (user != "LASF_Projection" || (recordId != 34735 && recordId != 2112))
    {
      return;
    }
    // The sizes were checked against the file; a CRS larger than 16 MB is not one.
    if (payloadSize > (std::uint64_t(16) << 20))
    {
      return;
    }
    std::vector<unsigned char> data(static_cast<std::size_t>(payloadSize));
    file.readAt(payloadAt, data.data(), data.size(), "a VLR");
    if (recordId == 2112)
    {
      wkt = trimmed(reinterpret_cast<const char*>(data.data()), data.size());
    }
    else
    {
      geoKeys = crsFromGeoKeys(data);
    }
  }
};

void check(bool ok, const std::string& path, const std::string& what)
{
  if (!ok)
  {
    throw LasError("'" + path + "': " + what);
  }
}

// What a LAZ file adds to the header: where its chunks are and how they are coded.
struct LazLayout
{
  laz::Vlr vlr;
  laz::Chunks chunks;
};

Header parseHeader(io::File& file, LazLayout* lazOut = nullptr)
{
  const std::string& path = file.path();
  const std::uint64_t size = file.size();
  unsigned char h[375] = {};
  const std::size_t have = static_cast<std::size_t>(std::min<std::uint64_t>(size, sizeof(h)));
  file.readAt(0, h, have, "the header");
  check(have >= 4 && std::memcmp(h, "LASF", 4) == 0, path,
    "not a LAS file (no 'LASF' signature at its start)");
  check(have >= 227, path, "truncated: the file ends inside the LAS header");

  Header hd;
  hd.versionMajor = h[24];
  hd.versionMinor = h[25];
  check(hd.versionMajor == 1 && hd.versionMinor <= 4, path,
    "LAS version " + std::to_string(hd.versionMajor) + "." + std::to_string(hd.versionMinor) +
      " is not supported (1.0-1.4)");
  hd.globalEncoding = hd.versionMinor >= 2 ? io::get<std::uint16_t>(h + 6) : 0;
  hd.systemId = trimmed(reinterpret_cast<const char*>(h + 26), 32);
  hd.software = trimmed(reinterpret_cast<const char*>(h + 58), 32);
  hd.headerSize = io::get<std::uint16_t>(h + 94);
  hd.offsetToPoints = io::get<std::uint32_t>(h + 96);
  hd.vlrCount = io::get<std::uint32_t>(h + 100);
  const std::uint8_t rawFormat = h[104];
  hd.recordLength = io::get<std::uint16_t>(h + 105);
  hd.pointCount = io::get<std::uint32_t>(h + 107);
  for (int a = 0; a < 3; ++a)
  {
    hd.scale[a] = io::get<double>(h + 131 + 8 * a);
    hd.offset[a] = io::get<double>(h + 155 + 8 * a);
    hd.max[a] = io::get<double>(h + 179 + 16 * a);
    hd.min[a] = io::get<double>(h + 187 + 16 * a);
  }
  const std::uint16_t needHeader = hd.versionMinor >= 4 ? 375 : hd.versionMinor == 3 ? 235 : 227;
  check(hd.headerSize >= needHeader, path,
    "header size " + std::to_string(hd.headerSize) + " is smaller than LAS 1." +
      std::to_string(hd.versionMinor) + " needs (" + std::to_string(needHeader) + ")");
  check(hd.headerSize <= size, path, "truncated: the file ends inside the LAS header");
  if (hd.versionMinor >= 4)
  {
    hd.evlrStart = io::get<std::uint64_t>(h + 235);
    hd.evlrCount = io::get<std::uint32_t>(h + 243);
    const std::uint64_t count64 = io::get<std::uint64_t>(h + 247);
    if (count64 != 0)
    {
      hd.pointCount = count64;
    }
  }
  else if (hd.versionMinor == 3)
  {
    // LAS 1.3 has one EVLR-like block: the waveform data packets (start at 227, no count).
    hd.evlrCount = 0;
  }
  // Bit 7 of the format byte marks LAZ (bit 6 alone: an older convention; the format is the low
  // bits). Both set was an experimental LASzip compression that nothing writes any more.
  hd.compressed = (rawFormat & 0xC0) != 0;
  check((rawFormat & 0xC0) != 0xC0, path,
    "the point format byte has both compression bits set (an old, unsupported LAZ variant)");
  hd.pointFormat = rawFormat & 0x3F;

  // VLRs lie between the header and the point data.
  check(hd.offsetToPoints >= hd.headerSize, path,
    "the point data offset (" + std::to_string(hd.offsetToPoints) + ") lies inside the header");
  check(hd.offsetToPoints <= size, path,
    "truncated: the point data offset (" + std::to_string(hd.offsetToPoints) +
      ") lies past the end of the file (" + std::to_string(size) + " bytes)");
  VlrScan scan;
  std::uint64_t at = hd.headerSize;
  for (std::uint32_t i = 0; i < hd.vlrCount; ++i)
  {
    unsigned char v[54];
    check(at + 54 <= hd.offsetToPoints, path,
      "VLR " + std::to_string(i + 1) + " of " + std::to_string(hd.vlrCount) +
        " runs past the start of the point data");
    file.readAt(at, v, sizeof(v), "a VLR header");
    const std::uint64_t len = io::get<std::uint16_t>(v + 20);
    check(at + 54 + len <= hd.offsetToPoints, path,
      "VLR " + std::to_string(i + 1) + " of " + std::to_string(hd.vlrCount) +
        " runs past the start of the point data");
    scan.look(
      file, reinterpret_cast<const char*>(v + 2), io::get<std::uint16_t>(v + 18), at + 54, len);
    at += 54 + len;
  }
  if (hd.evlrCount > 0)
  {
    at = hd.evlrStart;
    for (std::uint32_t i = 0; i < hd.evlrCount; ++i)
    {
      unsigned char v[60];
      const std::string which =
        "EVLR " + std::to_string(i + 1) + " of " + std::to_string(hd.evlrCount);
      check(at >= hd.offsetToPoints && at + 60 <= size, path, which + " lies outside the file");
      file.readAt(at, v, sizeof(v), "an EVLR header");
      const std::uint64_t len = io::get<std::uint64_t>(v + 20);
      check(len <= size - at - 60, path, which + " runs past the end of the file");
      scan.look(
        file, reinterpret_cast<const char*>(v + 2), io::get<std::uint16_t>(v + 18), at + 60, len);
      at += 60 + len;
    }
  }
  hd.compressed = hd.compressed || scan.laszip;
  hd.crs = !scan.wkt.empty() ? scan.wkt : scan.geoKeys;
  if (hd.compressed)
  {
    check(scan.laszip, path,
      "the point format says LAZ (compressed) but the file has no LASzip VLR "
      "(user id 'laszip encoded', record 22204)");
    check(!scan.laszipPayload.empty(), path, "the LASzip VLR is empty or too large");
  }

  const FormatTraits traits = formatTraits(hd.pointFormat); // throws for an unknown format
  check(hd.recordLength >= traits.minRecordLength, path,
    "point record length " + std::to_string(hd.recordLength) + " is shorter than point format " +
      std::to_string(hd.pointFormat) + " needs (" + std::to_string(traits.minRecordLength) +
      " bytes)");
  const std::uint64_t available = size - hd.offsetToPoints;
  check(hd.compressed || hd.pointCount <= available / hd.recordLength, path,
    "truncated: the header says " + std::to_string(hd.pointCount) + " points of " +
      std::to_string(hd.recordLength) + " bytes but only " + std::to_string(available) +
      " bytes of point data follow");
  for (int a = 0; a < 3; ++a)
  {
    const char* axis = a == 0 ? "x" : a == 1 ? "y" : "z";
    check(std::isfinite(hd.scale[a]) && hd.scale[a] != 0, path,
      std::string("the ") + axis + " scale is zero or not finite");
    check(std::isfinite(hd.offset[a]), path, std::string("the ") + axis + " offset is not finite");
    // Every int32 times the scale plus the offset must be finite.
    check(std::isfinite(std::abs(hd.scale[a]) * 2147483648.0 + std::abs(hd.offset[a])), path,
      std::string("the ") + axis + " scale and offset give non-finite coordinates");
  }
  if (hd.compressed)
  {
    LazLayout layout;
    layout.vlr = laz::parseVlr(scan.laszipPayload, path);
    layout.chunks = laz::readChunks(file, hd, layout.vlr);
    if (lazOut)
    {
      *lazOut = std::move(layout);
    }
  }
  return hd;
}

// The point records in file order, `n` at a time: read as they are (LAS) or decoded chunk by
// chunk (LAZ; one chunk's compressed bytes in memory at a time).
class RecordSource
{
public:
  RecordSource(io::File& file, const Header& hd, LazLayout* laz)
    : File(file)
    , Hd(hd)
    , Laz(laz)
  {
  }

  void read(std::uint64_t done, std::size_t n, unsigned char* out)
  {
    if (!this->Laz)
    {
      this->File.readAt(this->Hd.offsetToPoints + done * this->Hd.recordLength, out,
        n * this->Hd.recordLength,
        "point records " + std::to_string(done + 1) + "-" + std::to_string(done + n));
      return;
    }
    const laz::Chunks& c = this->Laz->chunks;
    while (n > 0)
    {
      if (this->Left == 0)
      {
        this->checkChunk();
        if (this->Chunk >= c.start.size())
        {
          throw LasError(
            "'" + this->File.path() + "': the LAZ chunks hold fewer points than the header says");
        }
        this->Bytes.resize(static_cast<std::size_t>(c.bytes[this->Chunk]));
        this->File.readAt(c.start[this->Chunk], this->Bytes.data(), this->Bytes.size(),
          "LAZ chunk " + std::to_string(this->Chunk + 1));
        this->Dec.reset(
          new laz::ChunkDecoder(this->Laz->vlr.items, this->Bytes.data(), this->Bytes.size()));
        this->Left = c.points[this->Chunk];
        ++this->Chunk;
      }
      const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(n, this->Left));
      for (std::size_t i = 0; i < m; ++i, out += this->Hd.recordLength)
      {
        this->Dec->next(out);
      }
      this->checkChunk();
      n -= m;
      this->Left -= m;
    }
  }

private:
  // A valid chunk's stream ends within its bytes; a decoder that reads on means the table lied
  // about the chunk's size or its data is cut or corrupt. (A few bytes of slack for encoders
  // that end their streams short.)
  void checkChunk()
  {
    if (this->Dec && this->Dec->overrun() > 4)
    {
      throw LasError("'" + this->File.path() + "': LAZ chunk " + std::to_string(this->Chunk) +
        " of " + std::to_string(this->Laz->chunks.start.size()) +
        " is truncated or corrupt (its points need more bytes than the chunk table gives it)");
    }
  }

  io::File& File;
  const Header& Hd;
  LazLayout* Laz;
  std::size_t Chunk = 0;
  std::uint64_t Left = 0;
  std::vector<std::uint8_t> Bytes;
  std::unique_ptr<laz::ChunkDecoder> Dec;
};

struct Filter
{
  bool byClass = false;
  bool keepClass[256] = {};
  bool byBounds = false;
  double lo[3] = { 0, 0, 0 };
  double hi[3] = { 0, 0, 0 };
};

// Decodes `n` records starting at `rec` into `out` from index `kept` on (the vectors are already
// sized for kept + n); returns the new kept count.
template <bool Extended, bool HasGps, bool HasRgb, bool Filtered>
std::size_t decode(const unsigned char* rec, std::size_t n, std::size_t stride,
  const FormatTraits& t, const Header& hd, const Filter& filter, PointCloud& out, std::size_t kept)
{
  double* xyz = out.xyz.data();
  std::uint8_t* cls = out.classification.data();
  std::uint16_t* inten = out.intensity.data();
  std::uint8_t* rn = out.returnNumber.data();
  std::uint8_t* nr = out.numberOfReturns.data();
  double* gps = HasGps ? out.gpsTime.data() : nullptr;
  std::uint16_t* rgb = HasRgb ? out.rgb.data() : nullptr;
  const double sx = hd.scale[0], sy = hd.scale[1], sz = hd.scale[2];
  const double ox = hd.offset[0], oy = hd.offset[1], oz = hd.offset[2];
  for (std::size_t i = 0; i < n; ++i, rec += stride)
  {
    const std::uint8_t c = Extended ? rec[16] : (rec[15] & 0x1F);
    const double x = io::get<std::int32_t>(rec) * sx + ox;
    const double y = io::get<std::int32_t>(rec + 4) * sy + oy;
    const double z = io::get<std::int32_t>(rec + 8) * sz + oz;
    if (Filtered)
    {
      if (filter.byClass && !filter.keepClass[c])
      {
        continue;
      }
      if (filter.byBounds &&
        (x < filter.lo[0] || x > filter.hi[0] || y < filter.lo[1] || y > filter.hi[1] ||
          z < filter.lo[2] || z > filter.hi[2]))
      {
        continue;
      }
    }
    xyz[3 * kept] = x;
    xyz[3 * kept + 1] = y;
    xyz[3 * kept + 2] = z;
    cls[kept] = c;
    inten[kept] = io::get<std::uint16_t>(rec + 12);
    const std::uint8_t r = rec[14];
    rn[kept] = Extended ? (r & 0x0F) : (r & 0x07);
    nr[kept] = Extended ? (r >> 4) : ((r >> 3) & 0x07);
    if (HasGps)
    {
      gps[kept] = io::get<double>(rec + t.gpsTimeOffset);
    }
    if (HasRgb)
    {
      std::memcpy(rgb + 3 * kept, rec + t.rgbOffset, 6);
    }
    ++kept;
  }
  return kept;
}

using DecodeFn = std::size_t (*)(const unsigned char*, std::size_t, std::size_t,
  const FormatTraits&, const Header&, const Filter&, PointCloud&, std::size_t);

template <bool Filtered>
DecodeFn pickDecode(const FormatTraits& t)
{
  const bool g = t.gpsTimeOffset >= 0, c = t.rgbOffset >= 0;
  if (t.extended)
  {
    return g ? (c ? decode<true, true, true, Filtered> : decode<true, true, false, Filtered>)
             : (c ? decode<true, false, true, Filtered> : decode<true, false, false, Filtered>);
  }
  return g ? (c ? decode<false, true, true, Filtered> : decode<false, true, false, Filtered>)
           : (c ? decode<false, false, true, Filtered> : decode<false, false, false, Filtered>);
}

// Calls f(array, values per point) for every point array the format fills.
template <typename F>
void eachArray(PointCloud& pc, const FormatTraits& t, F&& f)
{
  f(pc.xyz, 3);
  f(pc.classification, 1);
  f(pc.intensity, 1);
  f(pc.returnNumber, 1);
  f(pc.numberOfReturns, 1);
  if (t.gpsTimeOffset >= 0)
  {
    f(pc.gpsTime, 1);
  }
  if (t.rgbOffset >= 0)
  {
    f(pc.rgb, 3);
  }
}

void resizeAll(PointCloud& pc, std::size_t n, const FormatTraits& t)
{
  eachArray(pc, t, [n](auto& a, std::size_t k) { a.resize(k * n); });
}

Filter makeFilter(const ReadOptions& options)
{
  Filter filter;
  for (int c : options.classes)
  {
    if (c < 0 || c > 255)
    {
      throw LasError("class " + std::to_string(c) + " is outside 0-255");
    }
    filter.byClass = true;
    filter.keepClass[c] = true;
  }
  if (options.useBounds)
  {
    filter.byBounds = true;
    for (int a = 0; a < 3; ++a)
    {
      filter.lo[a] = options.boundsMin[a];
      filter.hi[a] = options.boundsMax[a];
    }
  }
  return filter;
}

// An open file whose records are read chunk by chunk: the header, the records (read or
// decoded), and one chunk's buffer, never of more records than the file has (so the buffer
// stays within the file's size). What readLas(), streamLas() and streamRecords() share.
struct ChunkedRecords
{
  ChunkedRecords(const std::string& path, std::size_t chunkPoints)
    : File(path, "rb")
    , Hd(parseHeader(this->File, &this->Laz))
    , Source(this->File, this->Hd, this->Hd.compressed ? &this->Laz : nullptr)
    , Chunk(static_cast<std::size_t>(
        std::max<std::uint64_t>(1, std::min<std::uint64_t>(chunkPoints, this->Hd.pointCount))))
    , Buffer(this->Chunk * this->Hd.recordLength)
  {
  }
  ChunkedRecords(const ChunkedRecords&) = delete;
  ChunkedRecords& operator=(const ChunkedRecords&) = delete;

  // Reads the next chunk into Buffer; returns its record count, 0 once every record is read.
  std::size_t next()
  {
    const std::size_t n = static_cast<std::size_t>(
      std::min<std::uint64_t>(this->Chunk, this->Hd.pointCount - this->Done));
    if (n > 0)
    {
      this->Source.read(this->Done, n, this->Buffer.data());
      this->Done += n;
    }
    return n;
  }
  double fraction() const { return double(this->Done) / double(this->Hd.pointCount); }

  io::File File;
  LazLayout Laz; // filled by parseHeader() for LAZ
  const Header Hd;
  RecordSource Source;
  const std::size_t Chunk;
  std::vector<unsigned char> Buffer;
  std::uint64_t Done = 0;
};

// Records to points for readLas() and streamLas(): the format's decode() with the options'
// filters.
struct PointDecoder
{
  PointDecoder(const Header& hd, const ReadOptions& options)
    : Hd(hd)
    , Traits(formatTraits(hd.pointFormat))
    , Filt(makeFilter(options))
    , Filtered(this->Filt.byClass || this->Filt.byBounds)
    , Fn(this->Filtered ? pickDecode<true>(this->Traits) : pickDecode<false>(this->Traits))
  {
  }
  // Decodes `n` records into `out` from index `kept` on; returns the new kept count.
  std::size_t operator()(
    const unsigned char* rec, std::size_t n, PointCloud& out, std::size_t kept) const
  {
    return this->Fn(rec, n, this->Hd.recordLength, this->Traits, this->Hd, this->Filt, out, kept);
  }

  const Header& Hd;
  const FormatTraits Traits;
  const Filter Filt;
  const bool Filtered;
  const DecodeFn Fn;
};
} // namespace

Header readLasHeader(const std::string& path)
{
  io::File file(path, "rb");
  return parseHeader(file);
}

std::array<double, 3> suggestedOrigin(const Header& hd)
{
  std::array<double, 3> o{};
  for (int a = 0; a < 3; ++a)
  {
    const double c = 0.5 * (hd.min[a] + hd.max[a]);
    o[a] = std::isfinite(c) ? std::round(c) : hd.offset[a];
  }
  return o;
}

LasFile readLas(const std::string& path, const ReadOptions& options)
{
  ChunkedRecords in(path, options.chunkPoints);
  const PointDecoder decode(in.Hd, options);
  LasFile result;
  result.header = in.Hd;
  const Header& hd = in.Hd;
  const FormatTraits& traits = decode.Traits;
  PointCloud& pc = result.points;
  // Unfiltered, every record is kept: size once (the count was checked against the file size).
  // Filtered, room for every record is reserved but only address space: the arrays' large
  // blocks are mapped directly (um::ScratchVec), a page becomes resident when a kept point is
  // written to it, and shrinkScratch() gives back the rest; so no reallocation copies, and the
  // resident memory follows the kept points.
  // LAZ grows the same way: its point count cannot be checked against the file size (a
  // compressed point can take less than a byte), so nothing is sized before points are decoded;
  // the reservation is capped at 4096 points per compressed byte.
  const bool grow = decode.Filtered || hd.compressed;
  if (!grow)
  {
    resizeAll(pc, static_cast<std::size_t>(hd.pointCount), traits);
  }
  else
  {
    std::uint64_t bound = hd.pointCount;
    if (hd.compressed)
    {
      std::uint64_t bytes = 0;
      for (std::uint64_t b : in.Laz.chunks.bytes)
      {
        bytes += b;
      }
      bound = std::min<std::uint64_t>(bound, bytes * 4096 + 1);
    }
    const std::size_t all = static_cast<std::size_t>(bound);
    eachArray(pc, traits, [all](auto& a, std::size_t k) { a.reserve(k * all); });
  }
  std::size_t kept = 0;
  reportProgress(options.progress, 0.0);
  while (const std::size_t n = in.next())
  {
    if (grow)
    {
      resizeAll(pc, kept + n, traits);
    }
    kept = decode(in.Buffer.data(), n, pc, kept);
    reportProgress(options.progress, in.fraction());
  }
  if (grow)
  {
    // The pages beyond the kept points go back to the system (no copy).
    eachArray(pc, traits, [kept](auto& a, std::size_t k) { shrinkScratch(a, k * kept); });
  }
  return result;
}

Header streamLas(const std::string& path, const ReadOptions& options, const ChunkSink& sink)
{
  ChunkedRecords in(path, options.chunkPoints);
  const PointDecoder decode(in.Hd, options);
  // One chunk-sized cloud, reused: its memory is touched once, whatever the file's size.
  PointCloud pc;
  reportProgress(options.progress, 0.0);
  while (const std::size_t n = in.next())
  {
    resizeAll(pc, n, decode.Traits);
    const std::size_t kept = decode(in.Buffer.data(), n, pc, 0);
    resizeAll(pc, kept, decode.Traits); // shrinking keeps the capacity
    if (kept > 0)
    {
      sink(pc);
    }
    reportProgress(options.progress, in.fraction());
  }
  return in.Hd;
}

Header streamRecords(const std::string& path, std::size_t chunkPoints, const RecordSink& sink)
{
  ChunkedRecords in(path, chunkPoints);
  while (const std::size_t n = in.next())
  {
    sink(in.Buffer.data(), n, in.Hd.recordLength);
  }
  return in.Hd;
}
} // namespace las
} // namespace um
