// The state of the layered LAS 1.4 LAZ coder (see umLaz14.h): a format 6 record's fields, the
// models and predictions of each scanner channel, the layers. Shared by the decoder
// (umLaz14Decoder.cxx) and the encoder (umLaz14Encoder.cxx), which are written to mirror each
// other line by line. Internal to um_las.
#pragma once

#include "umLaz14.h"
#include "umLazCoder.h"
#include "umLazRgb.h"

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

namespace um
{
namespace las
{
namespace laz
{
namespace layered
{
inline std::int64_t addDiff(std::int64_t t, std::int32_t d)
{
  return static_cast<std::int64_t>(
    static_cast<std::uint64_t>(t) + static_cast<std::uint64_t>(static_cast<std::int64_t>(d)));
}

// Contexts of the 16 x 16 (number of returns, return number) pairs: 6 for x/y, 8 for z.
inline constexpr std::uint8_t kMap6[16][16] = {
  { 0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5 },
  { 1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3 },
  { 2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3 },
  { 3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4 },
  { 4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4 },
  { 5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4 },
  { 3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4 },
  { 4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4 },
  { 4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4 },
  { 5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4 },
  { 5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4 },
  { 5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4 },
  { 5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4 },
  { 5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4 },
  { 5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5 },
  { 5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5 },
};
// |n - r| capped at 7 (the distance of the return from the last one)
inline std::uint32_t level8(std::uint32_t n, std::uint32_t r)
{
  const std::uint32_t d = n > r ? n - r : r - n;
  return d < 7 ? d : 7;
}

enum Layer
{
  XY,
  Zl,
  Class,
  Flags,
  Intensity,
  ScanAngle,
  UserData,
  SourceId,
  Gps,
  Rgb,
  Nir,
  LayerCount
};

// A format 6 record's fields.
struct P14
{
  std::int32_t x = 0, y = 0, z = 0;
  std::uint16_t intensity = 0;
  std::uint32_t rn = 0, nr = 0, classFlags = 0, channel = 0, scanDir = 0, eof = 0;
  std::uint8_t cls = 0, user = 0;
  std::int16_t scanAngle = 0;
  std::uint16_t sourceId = 0;
  std::int64_t gps = 0;

  void unpack(const std::uint8_t* p)
  {
    x = load<std::int32_t>(p);
    y = load<std::int32_t>(p + 4);
    z = load<std::int32_t>(p + 8);
    intensity = load<std::uint16_t>(p + 12);
    rn = p[14] & 15;
    nr = p[14] >> 4;
    classFlags = p[15] & 15;
    channel = (p[15] >> 4) & 3;
    scanDir = (p[15] >> 6) & 1;
    eof = p[15] >> 7;
    cls = p[16];
    user = p[17];
    scanAngle = load<std::int16_t>(p + 18);
    sourceId = load<std::uint16_t>(p + 20);
    gps = load<std::int64_t>(p + 22);
  }
  void pack(std::uint8_t* p) const
  {
    store(p, x);
    store(p + 4, y);
    store(p + 8, z);
    store(p + 12, intensity);
    p[14] = std::uint8_t(rn | (nr << 4));
    p[15] = std::uint8_t(classFlags | (channel << 4) | (scanDir << 6) | (eof << 7));
    p[16] = cls;
    p[17] = user;
    store(p + 18, scanAngle);
    store(p + 20, sourceId);
    store(p + 22, gps);
  }
  std::uint32_t flags() const { return classFlags | (scanDir << 4) | (eof << 5); }
};

// The models and state of one scanner channel.
struct Channel14
{
  explicit Channel14(bool d)
    : Changed(8, SymbolModel(128, d))
    , ScannerChannel(3, d)
    , RnGpsSame(13, d)
    , Nr(16, SymbolModel(16, d))
    , Rn(16, SymbolModel(16, d))
    , ClassM(64, SymbolModel(256, d))
    , FlagM(64, SymbolModel(64, d))
    , UserM(64, SymbolModel(256, d))
    , GpsMulti(515, d)
    , Gps0Diff(5, d)
    , Dx(32, 2, d)
    , Dy(32, 22, d)
    , Zc(32, 20, d)
    , IntensityC(16, 4, d)
    , ScanAngleC(16, 2, d)
    , SourceIdC(16, 1, d)
    , GpsC(32, 9, d)
  {
  }
  std::vector<SymbolModel> Changed;
  SymbolModel ScannerChannel;
  SymbolModel RnGpsSame;
  std::vector<SymbolModel> Nr, Rn, ClassM, FlagM, UserM;
  SymbolModel GpsMulti, Gps0Diff;
  IntegerCoder Dx, Dy, Zc, IntensityC, ScanAngleC, SourceIdC, GpsC;

  bool Have = false;
  P14 Last;
  std::uint16_t LastIntensity[8] = {};
  std::int32_t LastZ[8] = {};
  Median5 XMed[12], YMed[12];
  std::uint32_t GpsSeq = 0, GpsNext = 0;
  std::int64_t GpsTime[4] = { 0, 0, 0, 0 };
  std::int32_t GpsDiff[4] = { 0, 0, 0, 0 };
  std::int32_t GpsExtreme[4] = { 0, 0, 0, 0 };
  bool GpsChanged = false;

  // A channel seen for the first time starts from the previous channel's last point.
  void seed(const P14& p)
  {
    Have = true;
    Last = p;
    for (auto& z : LastZ)
    {
      z = p.z;
    }
    for (auto& i : LastIntensity)
    {
      i = p.intensity;
    }
    GpsTime[0] = p.gps;
  }
  void countExtreme(std::int32_t d)
  {
    if (++GpsExtreme[GpsSeq] > 3)
    {
      GpsExtreme[GpsSeq] = 0;
      GpsDiff[GpsSeq] = d;
    }
  }
};

inline constexpr std::uint32_t kMulti14 = 500;
inline constexpr std::int32_t kMultiMinus14 = -10;
inline constexpr std::uint32_t kCodeFull14 = 511;

struct RgbChannel
{
  explicit RgbChannel(bool d)
    : Used(128, d)
    , Diff(6, SymbolModel(256, d))
  {
  }
  bool Have = false;
  std::uint16_t Last[3] = { 0, 0, 0 };
  SymbolModel Used;
  std::vector<SymbolModel> Diff;
};

struct NirChannel
{
  explicit NirChannel(bool d)
    : Used(4, d)
    , Diff(2, SymbolModel(256, d))
  {
  }
  bool Have = false;
  std::uint16_t Last = 0;
  SymbolModel Used;
  std::vector<SymbolModel> Diff;
};

// BYTE14: each extra byte its own layer, coded as the difference to the channel's last.
struct ByteChannel
{
  ByteChannel(std::size_t n, bool d)
    : Last(n, 0)
    , Models(n, SymbolModel(256, d))
  {
  }
  bool Have = false;
  std::vector<std::uint8_t> Last;
  std::vector<SymbolModel> Models;
};

// What the item list holds: RGB (7, 8), NIR (8), extra bytes (BYTE14), and where.
struct Items14
{
  explicit Items14(const std::vector<Item>& items)
  {
    Version = items.empty() ? 3 : items[0].version;
    for (const Item& it : items)
    {
      HasRgb = HasRgb || it.type == Item::Rgb14 || it.type == Item::RgbNir14;
      HasNir = HasNir || it.type == Item::RgbNir14;
      if (it.type == Item::Byte14)
      {
        Bytes = it.size;
      }
      RecordSize += it.size;
    }
    BytesAt = 30 + (HasNir ? 8 : HasRgb ? 6 : 0);
    Order.clear();
    for (int l = 0; l <= Gps; ++l)
    {
      Order.push_back(l);
    }
    if (HasRgb)
    {
      Order.push_back(Rgb);
    }
    if (HasNir)
    {
      Order.push_back(Nir);
    }
    for (std::size_t b = 0; b < Bytes; ++b)
    {
      Order.push_back(int(LayerCount + b));
    }
  }
  bool HasRgb = false, HasNir = false;
  int Version = 3;
  std::size_t Bytes = 0, BytesAt = 30, RecordSize = 0;
  std::vector<int> Order; ///< the layers in the order of the chunk: point, RGB, NIR, bytes
};

// Everything of one chunk; `decoding` builds the decoders' model tables.
struct State14
{
  State14(bool d, bool rgb, bool nir, std::size_t bytes = 0)
    : HasRgb(rgb)
    , HasNir(nir)
  {
    for (int i = 0; i < 4; ++i)
    {
      Ch.emplace_back(new Channel14(d));
      RgbCh.emplace_back(new RgbChannel(d));
      NirCh.emplace_back(new NirChannel(d));
      ByteCh.emplace_back(new ByteChannel(bytes, d));
    }
  }
  bool HasRgb, HasNir;
  std::vector<std::unique_ptr<ByteChannel>> ByteCh;
  int ByteLastChannel = -1;
  std::vector<std::unique_ptr<Channel14>> Ch;
  std::vector<std::unique_ptr<RgbChannel>> RgbCh;
  std::vector<std::unique_ptr<NirChannel>> NirCh;
  int LastChannel = -1;
  int RgbLastChannel = -1;
  int NirLastChannel = -1;
  std::size_t RecordSize = 30;
};
} // namespace layered
} // namespace laz
} // namespace las
} // namespace um
