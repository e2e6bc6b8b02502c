// LAS writing: LAS 1.2 for point formats 0-3 and LAS 1.4 for 6-8; LAZ (formats 0-3) as LASzip
// 2.x writes it: the LASzip VLR, an int64 pointing to the chunk table, chunks of
// WriteOptions::lazChunkPoints records, the chunk table last.
// Why these two versions: 1.2 is what most readers (also @loaders.gl/las) take; formats 6-8
// exist only from 1.4, which also lifts the 32-bit point count.
#include "umLas.h"
#include "umLasIO.h"
#include "umLaz.h"

#include <cctype>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

namespace um
{
namespace las
{
namespace
{
void fail(const std::string& path, const std::string& what)
{
  throw LasError("'" + path + "': " + what);
}

int chooseFormat(const PointCloud& pc)
{
  bool needExtended = false;
  for (std::uint8_t c : pc.classification)
  {
    needExtended = needExtended || c > 31;
  }
  for (std::size_t i = 0; i < pc.returnNumber.size(); ++i)
  {
    needExtended = needExtended || pc.returnNumber[i] > 7;
  }
  for (std::size_t i = 0; i < pc.numberOfReturns.size(); ++i)
  {
    needExtended = needExtended || pc.numberOfReturns[i] > 7;
  }
  const bool gps = !pc.gpsTime.empty(), rgb = !pc.rgb.empty();
  if (needExtended)
  {
    return rgb ? 7 : 6;
  }
  return gps ? (rgb ? 3 : 1) : (rgb ? 2 : 0);
}

// The VLR of the CRS: GeoTIFF keys for "EPSG:<h>[+<v>]", else the text as OGC WKT.
std::vector<unsigned char> crsVlr(const std::string& crs, bool& isWkt)
{
  std::vector<unsigned char> vlr;
  isWkt = false;
  if (crs.empty())
  {
    return vlr;
  }
  std::vector<std::uint16_t> payloadKeys;
  std::uint16_t recordId = 2112;
  std::vector<unsigned char> payload;
  int h = 0, v = 0;
  int used = 0;
  if (std::sscanf(crs.c_str(), "EPSG:%d%n", &h, &used) == 1 &&
    (used == int(crs.size()) ||
      (std::sscanf(crs.c_str() + used, "+%d", &v) == 1 && v > 0 && v < 32767)) &&
    h > 0 && h < 32767)
  {
    recordId = 34735;
    // GeoKeyDirectory: version 1.1.0; GTModelType (1 projected, 2 geographic), then the code.
    const bool geographic = h >= 4000 && h < 5000;
    std::vector<std::array<std::uint16_t, 4>> keys = {
      { 1024, 0, 1, std::uint16_t(geographic ? 2 : 1) },
      { std::uint16_t(geographic ? 2048 : 3072), 0, 1, std::uint16_t(h) },
    };
    if (v > 0)
    {
      keys.push_back({ 4096, 0, 1, std::uint16_t(v) });
    }
    payloadKeys = { 1, 1, 0, std::uint16_t(keys.size()) };
    for (const auto& k : keys)
    {
      payloadKeys.insert(payloadKeys.end(), k.begin(), k.end());
    }
    payload.resize(2 * payloadKeys.size());
    std::memcpy(payload.data(), payloadKeys.data(), payload.size());
  }
  else
  {
    isWkt = true;
    payload.assign(crs.begin(), crs.end());
    payload.push_back(0);
    if (payload.size() > 65535)
    {
      throw LasError("the CRS text is longer than a VLR holds (65535 bytes)");
    }
  }
  vlr.assign(54, 0);
  const char user[] = "LASF_Projection";
  std::memcpy(vlr.data() + 2, user, sizeof(user) - 1);
  io::put<std::uint16_t>(vlr.data() + 18, recordId);
  io::put<std::uint16_t>(vlr.data() + 20, std::uint16_t(payload.size()));
  const char* desc = isWkt ? "OGC WKT" : "GeoTIFF GeoKeyDirectoryTag";
  std::memcpy(vlr.data() + 22, desc, std::strlen(desc));
  vlr.insert(vlr.end(), payload.begin(), payload.end());
  return vlr;
}

void checkSize(const std::string& path, const char* name, std::size_t have, std::size_t want)
{
  if (have != 0 && have != want)
  {
    fail(path,
      std::string("the ") + name + " array has " + std::to_string(have) +
        " values, the cloud needs " + std::to_string(want));
  }
}
} // namespace

int writeLas(const std::string& path, const PointCloud& pc, const WriteOptions& options)
{
  if (pc.xyz.size() % 3 != 0)
  {
    fail(path, "the coordinate array is not a multiple of 3 long");
  }
  const std::size_t n = pc.size();
  checkSize(path, "Classification", pc.classification.size(), n);
  checkSize(path, "Intensity", pc.intensity.size(), n);
  checkSize(path, "ReturnNumber", pc.returnNumber.size(), n);
  checkSize(path, "NumberOfReturns", pc.numberOfReturns.size(), n);
  checkSize(path, "GpsTime", pc.gpsTime.size(), n);
  checkSize(path, "RGB", pc.rgb.size(), 3 * n);

  const int format = options.pointFormat < 0 ? chooseFormat(pc) : options.pointFormat;
  if (!(format >= 0 && format <= 3) && !(format >= 6 && format <= 8))
  {
    fail(path, "the writer writes point formats 0-3 and 6-8, not " + std::to_string(format));
  }
  const FormatTraits t = formatTraits(format);
  const bool v14 = t.extended;
  bool lazOut = options.compression == WriteOptions::Compression::Laz;
  if (options.compression == WriteOptions::Compression::ByExtension && path.size() >= 4)
  {
    std::string ext = path.substr(path.size() - 4);
    for (char& c : ext)
    {
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    lazOut = ext == ".laz";
  }

  if (lazOut && options.lazChunkPoints == 0)
  {
    fail(path, "the LAZ chunk size must be at least 1 point");
  }
  const int maxClass = v14 ? 255 : 31;
  const int maxReturn = v14 ? 15 : 7;

  std::array<double, 3> offset = options.offset;
  std::array<double, 3> lo{ { 0, 0, 0 } }, hi{ { 0, 0, 0 } };
  for (int a = 0; a < 3; ++a)
  {
    if (!(options.scale[a] > 0) || !std::isfinite(options.scale[a]))
    {
      fail(path, "the scale must be positive and finite");
    }
    double mn = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i)
    {
      const double c = pc.xyz[3 * i + a];
      if (!std::isfinite(c))
      {
        fail(path, "point " + std::to_string(i) + " has a non-finite coordinate");
      }
      mn = std::min(mn, c);
    }
    if (options.autoOffset)
    {
      offset[a] = n ? std::floor(mn) : 0.0;
    }
  }

  // Records first (they give the bounds and the per-return counts), straight to the file after
  // the header, which is written last.
  const std::string part = path + ".part";
  std::vector<unsigned char> crs;
  bool wkt = false;
  crs = crsVlr(options.crs, wkt);
  const std::uint16_t headerSize = v14 ? 375 : 227;
  laz::Vlr lazVlr;
  std::vector<unsigned char> lazRecord;
  if (lazOut)
  {
    lazVlr.chunkSize = options.lazChunkPoints;
    lazVlr.items = laz::itemsOfFormat(format, 0);
    if (v14) // the layered compressor of LASzip 3.x
    {
      lazVlr.compressor = 3;
      lazVlr.versionMajor = 3;
      lazVlr.versionMinor = 4;
      lazVlr.revision = 3;
    }
    lazRecord = laz::vlrRecord(lazVlr);
  }
  const std::uint32_t offsetToPoints =
    headerSize + std::uint32_t(crs.size()) + std::uint32_t(lazRecord.size());
  std::uint64_t byReturn[15] = {};
  try
  {
    io::File file(part, "wb");
    // LAZ: the chunk table's offset follows the header and VLRs.
    std::vector<unsigned char> head(offsetToPoints + (lazOut ? 8 : 0), 0);
    file.write(head.data(), head.size());
    std::unique_ptr<laz::ChunkEncoder> encoder;
    std::vector<std::uint64_t> chunkBytes;
    std::vector<std::uint8_t> coded;
    std::uint32_t inChunk = 0;
    std::uint64_t written = head.size();
    if (lazOut)
    {
      encoder.reset(new laz::ChunkEncoder(lazVlr.items));
    }
    const std::size_t chunk = 1 << 16;
    std::vector<unsigned char> buf(chunk * t.minRecordLength);
    bool first = true;
    for (std::size_t base = 0; base < n; base += chunk)
    {
      const std::size_t m = std::min(chunk, n - base);
      std::fill(buf.begin(), buf.begin() + m * t.minRecordLength, 0);
      for (std::size_t j = 0; j < m; ++j)
      {
        const std::size_t i = base + j;
        unsigned char* r = buf.data() + j * t.minRecordLength;
        for (int a = 0; a < 3; ++a)
        {
          const double q = std::round((pc.xyz[3 * i + a] - offset[a]) / options.scale[a]);
          if (!(q >= -2147483648.0 && q <= 2147483647.0))
          {
            fail(path,
              "point " + std::to_string(i) +
                " does not fit the int32 grid of this scale and offset (use a coarser scale)");
          }
          io::put<std::int32_t>(r + 4 * a, std::int32_t(q));
          const double back = q * options.scale[a] + offset[a];
          lo[a] = first ? back : std::min(lo[a], back);
          hi[a] = first ? back : std::max(hi[a], back);
        }
        first = false;
        const int c = pc.classification.empty() ? 0 : pc.classification[i];
        const int rn = pc.returnNumber.empty() ? 1 : pc.returnNumber[i];
        const int nr = pc.numberOfReturns.empty() ? 1 : pc.numberOfReturns[i];
        if (c > maxClass || rn > maxReturn || nr > maxReturn)
        {
          fail(path,
            "point " + std::to_string(i) + " has a class or return number that point format " +
              std::to_string(format) + " cannot hold (use 6-8)");
        }
        if (!pc.intensity.empty())
        {
          io::put<std::uint16_t>(r + 12, pc.intensity[i]);
        }
        if (v14)
        {
          r[14] = std::uint8_t(rn | (nr << 4));
          r[16] = std::uint8_t(c);
        }
        else
        {
          r[14] = std::uint8_t(rn | (nr << 3));
          r[15] = std::uint8_t(c);
        }
        if (rn >= 1 && rn <= (v14 ? 15 : 5))
        {
          ++byReturn[rn - 1];
        }
        if (t.gpsTimeOffset >= 0 && !pc.gpsTime.empty())
        {
          io::put<double>(r + t.gpsTimeOffset, pc.gpsTime[i]);
        }
        if (t.rgbOffset >= 0 && !pc.rgb.empty())
        {
          std::memcpy(r + t.rgbOffset, pc.rgb.data() + 3 * i, 6);
        }
      }
      if (!lazOut)
      {
        file.write(buf.data(), m * t.minRecordLength);
        continue;
      }
      for (std::size_t j = 0; j < m; ++j)
      {
        encoder->add(buf.data() + j * t.minRecordLength);
        if (++inChunk == options.lazChunkPoints)
        {
          coded.clear();
          encoder->finish(coded);
          file.write(coded.data(), coded.size());
          chunkBytes.push_back(coded.size());
          written += coded.size();
          inChunk = 0;
        }
      }
    }
    if (lazOut)
    {
      if (inChunk > 0)
      {
        coded.clear();
        encoder->finish(coded);
        file.write(coded.data(), coded.size());
        chunkBytes.push_back(coded.size());
        written += coded.size();
      }
      const std::vector<std::uint8_t> table = laz::chunkTable(chunkBytes);
      file.write(table.data(), table.size());
      io::put<std::int64_t>(head.data() + offsetToPoints, std::int64_t(written));
    }
    file.close();

    // The header, now that the bounds are known.
    unsigned char* h = head.data();
    std::memcpy(h, "LASF", 4);
    io::put<std::uint16_t>(h + 6, std::uint16_t(wkt && v14 ? 0x10 : 0)); // bit 4: WKT CRS
    h[24] = 1;
    h[25] = v14 ? 4 : 2;
    std::memcpy(h + 26, "UrbanMesh", 9);
    std::memcpy(
      h + 58, options.software.data(), std::min<std::size_t>(31, options.software.size()));
    io::put<std::uint16_t>(h + 94, headerSize);
    io::put<std::uint32_t>(h + 96, offsetToPoints);
    io::put<std::uint32_t>(h + 100, (crs.empty() ? 0 : 1) + (lazOut ? 1 : 0));
    h[104] = std::uint8_t(format | (lazOut ? 0x80 : 0)); // bit 7: LAZ
    io::put<std::uint16_t>(h + 105, t.minRecordLength);
    // Formats 6-10 keep the legacy counts at zero (LAS 1.4); 0-3 in 1.2 need them below 2^32.
    if (!v14)
    {
      if (n > 0xFFFFFFFFull)
      {
        fail(path, "more than 2^32-1 points need LAS 1.4 (point format 6-8)");
      }
      io::put<std::uint32_t>(h + 107, std::uint32_t(n));
      for (int k = 0; k < 5; ++k)
      {
        io::put<std::uint32_t>(h + 111 + 4 * k, std::uint32_t(byReturn[k]));
      }
    }
    for (int a = 0; a < 3; ++a)
    {
      io::put<double>(h + 131 + 8 * a, options.scale[a]);
      io::put<double>(h + 155 + 8 * a, offset[a]);
      io::put<double>(h + 179 + 16 * a, hi[a]);
      io::put<double>(h + 187 + 16 * a, lo[a]);
    }
    if (v14)
    {
      io::put<std::uint64_t>(h + 227, 0); // no waveform data
      io::put<std::uint64_t>(h + 235, 0); // no EVLRs
      io::put<std::uint32_t>(h + 243, 0);
      io::put<std::uint64_t>(h + 247, n);
      for (int k = 0; k < 15; ++k)
      {
        io::put<std::uint64_t>(h + 255 + 8 * k, byReturn[k]);
      }
    }
    std::copy(crs.begin(), crs.end(), head.begin() + headerSize);
    std::copy(lazRecord.begin(), lazRecord.end(), head.begin() + headerSize + crs.size());
    io::File again(part, "r+b");
    again.write(head.data(), head.size());
    again.close();
  }
  catch (...)
  {
    std::remove(part.c_str());
    throw;
  }
  if (std::rename(part.c_str(), path.c_str()) != 0)
  {
    std::remove(part.c_str());
    fail(path, "cannot move the written file into place");
  }
  return format;
}
} // namespace las
} // namespace um
