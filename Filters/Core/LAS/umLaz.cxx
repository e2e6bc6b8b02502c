// LAZ file structure: the LASzip VLR and the chunk table (see umLaz.h).
#include "umLaz.h"

#include "umLazCoder.h"

#include <algorithm>

namespace um
{
namespace las
{
namespace laz
{
namespace
{
void check(bool ok, const std::string& path, const std::string& what)
{
  if (!ok)
  {
    throw LasError("'" + path + "': " + what);
  }
}
} // namespace

std::string unsupportedMessage(const std::string& path, const std::string& why)
{
  return "'" + path + "' is LAZ compressed with " + why +
    "; UrbanMesh decodes LAZ of point formats 0-3 and 6-8; convert it first, e.g. "
    "'laszip -i in.laz -o out.las' (LAStools) or 'pdal translate in.laz out.las'";
}

Vlr parseVlr(const std::vector<unsigned char>& d, const std::string& path)
{
  check(
    d.size() >= 34, path, "the LASzip VLR is too short (" + std::to_string(d.size()) + " bytes)");
  Vlr v;
  v.compressor = io::get<std::uint16_t>(d.data());
  v.coder = io::get<std::uint16_t>(d.data() + 2);
  v.versionMajor = d[4];
  v.versionMinor = d[5];
  v.revision = io::get<std::uint16_t>(d.data() + 6);
  v.options = io::get<std::uint32_t>(d.data() + 8);
  v.chunkSize = io::get<std::uint32_t>(d.data() + 12);
  v.specialEvlrCount = io::get<std::int64_t>(d.data() + 16);
  v.specialEvlrOffset = io::get<std::int64_t>(d.data() + 24);
  const std::uint16_t n = io::get<std::uint16_t>(d.data() + 32);
  check(d.size() >= 34 + 6 * std::size_t(n), path,
    "the LASzip VLR lists " + std::to_string(n) + " items but holds only " +
      std::to_string((d.size() - 34) / 6));
  for (std::uint16_t i = 0; i < n; ++i)
  {
    const unsigned char* p = d.data() + 34 + 6 * i;
    v.items.push_back(
      { io::get<std::uint16_t>(p), io::get<std::uint16_t>(p + 2), io::get<std::uint16_t>(p + 4) });
  }
  return v;
}

std::vector<unsigned char> vlrRecord(const Vlr& v)
{
  std::vector<unsigned char> r(54 + 34 + 6 * v.items.size(), 0);
  const char user[] = "laszip encoded";
  std::memcpy(r.data() + 2, user, sizeof(user) - 1);
  io::put<std::uint16_t>(r.data() + 18, 22204);
  io::put<std::uint16_t>(r.data() + 20, std::uint16_t(r.size() - 54));
  const char desc[] = "UrbanMesh LAZ";
  std::memcpy(r.data() + 22, desc, std::min<std::size_t>(31, sizeof(desc) - 1));
  unsigned char* p = r.data() + 54;
  io::put<std::uint16_t>(p, v.compressor);
  io::put<std::uint16_t>(p + 2, v.coder);
  p[4] = v.versionMajor;
  p[5] = v.versionMinor;
  io::put<std::uint16_t>(p + 6, v.revision);
  io::put<std::uint32_t>(p + 8, v.options);
  io::put<std::uint32_t>(p + 12, v.chunkSize);
  io::put<std::int64_t>(p + 16, v.specialEvlrCount);
  io::put<std::int64_t>(p + 24, v.specialEvlrOffset);
  io::put<std::uint16_t>(p + 32, std::uint16_t(v.items.size()));
  for (std::size_t i = 0; i < v.items.size(); ++i)
  {
    io::put<std::uint16_t>(p + 34 + 6 * i, v.items[i].type);
    io::put<std::uint16_t>(p + 36 + 6 * i, v.items[i].size);
    io::put<std::uint16_t>(p + 38 + 6 * i, v.items[i].version);
  }
  return r;
}

Chunks readChunks(io::File& file, const Header& hd, const Vlr& vlr)
{
  const std::string& path = file.path();
  const bool layered = hd.pointFormat >= 6;
  if (layered &&
    (vlr.compressor != 3 || (hd.pointFormat != 6 && hd.pointFormat != 7 && hd.pointFormat != 8)))
  {
    throw LasError(unsupportedMessage(path,
      "point format " + std::to_string(hd.pointFormat) + " and compressor " +
        std::to_string(vlr.compressor) +
        " (of LAS 1.4, only point formats 6-8 with the layered compressor 3 are decoded)"));
  }
  if (!layered && vlr.compressor == 3)
  {
    throw LasError(unsupportedMessage(path,
      "the layered compressor for point format " + std::to_string(hd.pointFormat) +
        " (only formats 6-8 use it)"));
  }
  if (vlr.compressor != 1 && vlr.compressor != 2 && vlr.compressor != 3)
  {
    throw LasError(unsupportedMessage(path,
      "an unknown compressor (" + std::to_string(vlr.compressor) + ", LASzip " +
        std::to_string(vlr.versionMajor) + "." + std::to_string(vlr.versionMinor) + ")"));
  }
  if (vlr.coder != 0)
  {
    throw LasError(
      unsupportedMessage(path, "an unknown coder (" + std::to_string(vlr.coder) + ")"));
  }
  const std::string why = unsupportedItems(vlr.items);
  if (!why.empty())
  {
    throw LasError(unsupportedMessage(path, why));
  }
  std::size_t itemBytes = 0;
  for (const Item& it : vlr.items)
  {
    itemBytes += it.size;
  }
  const FormatTraits t = formatTraits(hd.pointFormat);
  check(itemBytes == hd.recordLength, path,
    "the LASzip items make records of " + std::to_string(itemBytes) + " bytes, the header says " +
      std::to_string(hd.recordLength));
  check(itemBytes >= t.minRecordLength, path,
    "the LASzip items do not hold point format " + std::to_string(hd.pointFormat));
  const bool hasGps = std::any_of(vlr.items.begin(), vlr.items.end(),
    [](const Item& i) { return i.type == Item::GpsTime11 || i.type == Item::Point14; });
  const bool hasRgb = std::any_of(vlr.items.begin(), vlr.items.end(),
    [](const Item& i)
    { return i.type == Item::Rgb12 || i.type == Item::Rgb14 || i.type == Item::RgbNir14; });
  const bool hasNir = std::any_of(
    vlr.items.begin(), vlr.items.end(), [](const Item& i) { return i.type == Item::RgbNir14; });
  check(hasNir == (hd.pointFormat == 8 || hd.pointFormat == 10), path,
    "the LASzip items do not match point format " + std::to_string(hd.pointFormat));
  check(hasGps == (t.gpsTimeOffset >= 0) && hasRgb == (t.rgbOffset >= 0), path,
    "the LASzip items do not match point format " + std::to_string(hd.pointFormat));

  const std::uint64_t size = file.size();
  // Where the chunks end: the EVLRs (LAS 1.4) or the file's end.
  const std::uint64_t dataEnd =
    hd.evlrCount > 0 && hd.evlrStart > hd.offsetToPoints && hd.evlrStart <= size ? hd.evlrStart
                                                                                 : size;
  Chunks c;
  if (hd.pointCount == 0)
  {
    return c;
  }
  if (vlr.compressor == 1 && !layered) // pointwise: one stream, no chunk table
  {
    c.start.push_back(hd.offsetToPoints);
    c.bytes.push_back(dataEnd - hd.offsetToPoints);
    c.points.push_back(hd.pointCount);
    return c;
  }
  check(vlr.chunkSize > 0, path, "the LASzip VLR gives a chunk size of 0");
  unsigned char b[8];
  check(std::uint64_t(hd.offsetToPoints) + 8 <= dataEnd, path,
    "truncated: the file ends before the LAZ chunk table offset");
  file.readAt(hd.offsetToPoints, b, 8, "the LAZ chunk table offset");
  std::int64_t tableAt = io::get<std::int64_t>(b);
  if (tableAt == -1) // written by a streaming encoder: the offset is the file's last 8 bytes
  {
    check(size >= 8, path, "truncated: no LAZ chunk table");
    file.readAt(size - 8, b, 8, "the LAZ chunk table offset");
    tableAt = io::get<std::int64_t>(b);
  }
  const std::uint64_t firstChunk = std::uint64_t(hd.offsetToPoints) + 8;
  check(tableAt >= std::int64_t(firstChunk) && std::uint64_t(tableAt) + 8 <= size, path,
    "the LAZ chunk table offset (" + std::to_string(tableAt) +
      ") lies outside the point data (truncated file?)");
  unsigned char th[8];
  file.readAt(std::uint64_t(tableAt), th, 8, "the LAZ chunk table");
  const std::uint32_t version = io::get<std::uint32_t>(th);
  const std::uint32_t count = io::get<std::uint32_t>(th + 4);
  check(version == 0, path, "unknown LAZ chunk table version " + std::to_string(version));
  const bool variable = vlr.chunkSize == kVariableChunkSize;
  if (!variable)
  {
    const std::uint64_t expect = (hd.pointCount + vlr.chunkSize - 1) / vlr.chunkSize;
    check(count == expect, path,
      "the LAZ chunk table lists " + std::to_string(count) + " chunks, " +
        std::to_string(hd.pointCount) + " points in chunks of " + std::to_string(vlr.chunkSize) +
        " need " + std::to_string(expect));
  }
  check(count > 0 && count <= hd.pointCount, path,
    "the LAZ chunk table lists " + std::to_string(count) + " chunks for " +
      std::to_string(hd.pointCount) + " points");
  // The table's bytes: from after its 8-byte head to the EVLRs or the end.
  const std::uint64_t tableEnd = std::max<std::uint64_t>(dataEnd, std::uint64_t(tableAt) + 8);
  std::vector<std::uint8_t> table(static_cast<std::size_t>(std::min<std::uint64_t>(
    tableEnd - std::uint64_t(tableAt) - 8, 16 * std::uint64_t(count) + 64)));
  file.readAt(std::uint64_t(tableAt) + 8, table.data(), table.size(), "the LAZ chunk table");
  Decoder dec(table.data(), table.data() + table.size());
  IntegerCoder ic(32, 2, true);
  std::uint32_t prevPoints = 0, prevBytes = 0;
  std::uint64_t at = firstChunk, points = 0;
  c.start.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i)
  {
    std::uint64_t n;
    if (variable)
    {
      prevPoints = static_cast<std::uint32_t>(ic.decompress(dec, std::int32_t(prevPoints), 0));
      n = prevPoints;
    }
    else
    {
      n = std::min<std::uint64_t>(vlr.chunkSize, hd.pointCount - points);
    }
    prevBytes = static_cast<std::uint32_t>(ic.decompress(dec, std::int32_t(prevBytes), 1));
    const std::string which = "chunk " + std::to_string(i + 1) + " of " + std::to_string(count);
    check(n > 0 && points + n <= hd.pointCount, path,
      "the LAZ chunk table does not match the header: " + which + " has " + std::to_string(n) +
        " points, beyond the header's " + std::to_string(hd.pointCount));
    check(at + prevBytes <= std::uint64_t(tableAt), path,
      "the LAZ chunk table does not match the file: " + which + " (" + std::to_string(prevBytes) +
        " bytes at " + std::to_string(at) + ") runs past the chunk table at " +
        std::to_string(tableAt));
    check(prevBytes > 0, path, "the LAZ chunk table gives " + which + " 0 bytes");
    c.start.push_back(at);
    c.bytes.push_back(prevBytes);
    c.points.push_back(n);
    at += prevBytes;
    points += n;
  }
  check(points == hd.pointCount, path,
    "the LAZ chunk table holds " + std::to_string(points) + " points, the header says " +
      std::to_string(hd.pointCount));
  return c;
}

std::vector<std::uint8_t> chunkTable(const std::vector<std::uint64_t>& chunkBytes)
{
  std::vector<std::uint8_t> out(8, 0);
  io::put<std::uint32_t>(out.data() + 4, std::uint32_t(chunkBytes.size()));
  Encoder enc(out);
  IntegerCoder ic(32, 2, false);
  std::uint32_t prev = 0;
  for (std::uint64_t b : chunkBytes)
  {
    ic.compress(enc, std::int32_t(prev), std::int32_t(std::uint32_t(b)), 1);
    prev = std::uint32_t(b);
  }
  enc.done();
  return out;
}
} // namespace laz
} // namespace las
} // namespace um
