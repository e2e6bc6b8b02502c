// The layered LAS 1.4 LAZ compressor (see umLaz14.h). Prediction rules and contexts from the LAZ
// specification's POINT14/RGB14/RGBNIR14 version 3 description; the encoder and decoder of each
// field are written side by side.
#include "umLaz14.h"

#include "umLazCoder.h"

#include <algorithm>
#include <array>
#include <cstring>

namespace um
{
namespace las
{
namespace laz
{
namespace
{
template <typename T>
T load(const std::uint8_t* p)
{
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <typename T>
void store(std::uint8_t* p, T v)
{
  std::memcpy(p, &v, sizeof(T));
}
inline std::int32_t wrapAdd(std::int32_t a, std::int32_t b)
{
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
inline std::int32_t wrapSub(std::int32_t a, std::int32_t b)
{
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}
inline std::int32_t wrapMul(std::int32_t a, std::int32_t b)
{
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}
inline std::int64_t addDiff(std::int64_t t, std::int32_t d)
{
  return static_cast<std::int64_t>(
    static_cast<std::uint64_t>(t) + static_cast<std::uint64_t>(static_cast<std::int64_t>(d)));
}
inline int clamp8(int v)
{
  return v <= 0 ? 0 : v >= 255 ? 255 : v;
}

// Contexts of the 16 x 16 (number of returns, return number) pairs: 6 for x/y, 8 for z.
constexpr std::uint8_t kMap6[16][16] = {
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
  struct Median5
  {
    std::int32_t v[5] = { 0, 0, 0, 0, 0 };
    bool high = true;
    std::int32_t get() const { return v[2]; }
    void add(std::int32_t x)
    {
      std::int32_t* a = v;
      if (high)
      {
        if (x < a[2])
        {
          a[4] = a[3];
          a[3] = a[2];
          if (x < a[0]) { a[2] = a[1]; a[1] = a[0]; a[0] = x; }
          else if (x < a[1]) { a[2] = a[1]; a[1] = x; }
          else { a[2] = x; }
        }
        else
        {
          if (x < a[3]) { a[4] = a[3]; a[3] = x; }
          else { a[4] = x; }
          high = false;
        }
      }
      else
      {
        if (a[2] < x)
        {
          a[0] = a[1];
          a[1] = a[2];
          if (a[4] < x) { a[2] = a[3]; a[3] = a[4]; a[4] = x; }
          else if (a[3] < x) { a[2] = a[3]; a[3] = x; }
          else { a[2] = x; }
        }
        else
        {
          if (a[1] < x) { a[0] = a[1]; a[1] = x; }
          else { a[0] = x; }
          high = true;
        }
      }
    }
  };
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

constexpr std::uint32_t kMulti14 = 500;
constexpr std::int32_t kMultiMinus14 = -10;
constexpr std::uint32_t kCodeFull14 = 511;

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

// Everything of one chunk; `decoding` builds the decoders' model tables.
struct State14
{
  explicit State14(bool d, bool rgb, bool nir)
    : HasRgb(rgb)
    , HasNir(nir)
  {
    for (int i = 0; i < 4; ++i)
    {
      Ch.emplace_back(new Channel14(d));
      RgbCh.emplace_back(new RgbChannel(d));
      NirCh.emplace_back(new NirChannel(d));
    }
  }
  bool HasRgb, HasNir;
  std::vector<std::unique_ptr<Channel14>> Ch;
  std::vector<std::unique_ptr<RgbChannel>> RgbCh;
  std::vector<std::unique_ptr<NirChannel>> NirCh;
  int LastChannel = -1;
  int RgbLastChannel = -1;
  int NirLastChannel = -1;
  std::size_t RecordSize = 30;
};
} // namespace

// ------------------------------------------------------------------------------------ decoder
struct Layered14Decoder::Impl
{
  Impl(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size)
    : S(true, items.size() > 1, items.size() > 1 && items[1].type == Item::RgbNir14)
    , Data(data)
    , Size(size)
  {
    S.RecordSize = 0;
    for (const Item& it : items)
    {
      S.RecordSize += it.size;
    }
  }
  State14 S;
  const std::uint8_t* Data;
  std::size_t Size;
  std::unique_ptr<Decoder> Dec[LayerCount];
  bool Valid[LayerCount] = {};
  std::size_t Overrun = 0;
  std::vector<std::uint8_t> Empty = std::vector<std::uint8_t>(1, 0);

  void first(std::uint8_t* rec)
  {
    const std::size_t n = S.RecordSize;
    if (Size < n)
    {
      std::memset(rec, 0, n);
      std::memcpy(rec, Data, Size);
      Overrun += n - Size + 1000;
      return;
    }
    std::memcpy(rec, Data, n);
    P14 p;
    p.unpack(rec);
    const int sc = int(p.channel);
    S.Ch[sc]->seed(p);
    S.LastChannel = sc;
    if (S.HasRgb)
    {
      RgbChannel& c = *S.RgbCh[sc];
      c.Have = true;
      for (int k = 0; k < 3; ++k)
      {
        c.Last[k] = load<std::uint16_t>(rec + 30 + 2 * k);
      }
      S.RgbLastChannel = sc;
    }
    if (S.HasNir)
    {
      NirChannel& c = *S.NirCh[sc];
      c.Have = true;
      c.Last = load<std::uint16_t>(rec + 36);
      S.NirLastChannel = sc;
    }
    // the chunk's point count, the layer sizes, the layers
    std::size_t at = n + 4;
    const int layers = Gps + 1 + (S.HasRgb ? 1 : 0) + (S.HasNir ? 1 : 0);
    std::uint32_t sizes[LayerCount] = {};
    if (at + 4 * std::size_t(layers) > Size)
    {
      Overrun += 1000;
      at = Size;
    }
    else
    {
      for (int l = 0; l < layers; ++l)
      {
        sizes[l] = load<std::uint32_t>(Data + at + 4 * l);
      }
      at += 4 * std::size_t(layers);
    }
    for (int l = 0; l < layers; ++l)
    {
      const int which = l <= Gps ? l : (l == Gps + 1 ? Rgb : Nir);
      std::size_t len = sizes[l];
      if (len > Size - at)
      {
        Overrun += 1000; // the layer runs past the chunk
        len = Size - at;
      }
      Valid[which] = len > 0;
      Dec[which].reset(len > 0 ? new Decoder(Data + at, Data + at + len)
                               : new Decoder(Empty.data(), Empty.data()));
      at += len;
    }
    for (int l = 0; l < LayerCount; ++l)
    {
      if (!Dec[l])
      {
        Dec[l].reset(new Decoder(Empty.data(), Empty.data()));
      }
      // an empty layer's decoder read its 4 start bytes as zeros: not an overrun unless used
      Initial += Dec[l]->overrun();
    }
    Started = true;
  }
  bool Started = false;
  std::size_t Initial = 0;

  void decodeGps(Channel14& c)
  {
    Decoder& d = *Dec[Gps];
    for (;;)
    {
      if (c.GpsDiff[c.GpsSeq] == 0)
      {
        const std::uint32_t s = d.decodeSymbol(c.Gps0Diff);
        if (s == 0)
        {
          const std::int32_t diff = c.GpsC.decompress(d, 0, 0);
          c.GpsDiff[c.GpsSeq] = diff;
          c.GpsTime[c.GpsSeq] = addDiff(c.GpsTime[c.GpsSeq], diff);
          c.GpsExtreme[c.GpsSeq] = 0;
        }
        else if (s == 1)
        {
          c.GpsNext = (c.GpsNext + 1) & 3;
          const std::int32_t high =
            c.GpsC.decompress(d, std::int32_t(std::uint64_t(c.GpsTime[c.GpsSeq]) >> 32), 8);
          const std::uint64_t low = d.readInt();
          c.GpsTime[c.GpsNext] =
            std::int64_t((std::uint64_t(std::uint32_t(high)) << 32) | low);
          c.GpsSeq = c.GpsNext;
          c.GpsDiff[c.GpsSeq] = 0;
          c.GpsExtreme[c.GpsSeq] = 0;
        }
        else
        {
          c.GpsSeq = (c.GpsSeq + s - 1) & 3;
          continue;
        }
        break;
      }
      const std::uint32_t s = d.decodeSymbol(c.GpsMulti);
      const std::int32_t last = c.GpsDiff[c.GpsSeq];
      if (s == 1)
      {
        c.GpsTime[c.GpsSeq] = addDiff(c.GpsTime[c.GpsSeq], c.GpsC.decompress(d, last, 1));
        c.GpsExtreme[c.GpsSeq] = 0;
      }
      else if (s < kCodeFull14)
      {
        std::int32_t diff;
        if (s == 0)
        {
          diff = c.GpsC.decompress(d, 0, 7);
          c.countExtreme(diff);
        }
        else if (s < kMulti14)
        {
          diff = c.GpsC.decompress(d, wrapMul(std::int32_t(s), last), s < 10 ? 2 : 3);
        }
        else if (s == kMulti14)
        {
          diff = c.GpsC.decompress(d, wrapMul(kMulti14, last), 4);
          c.countExtreme(diff);
        }
        else
        {
          const std::int32_t multi = std::int32_t(kMulti14) - std::int32_t(s);
          if (multi > kMultiMinus14)
          {
            diff = c.GpsC.decompress(d, wrapMul(multi, last), 5);
          }
          else
          {
            diff = c.GpsC.decompress(d, wrapMul(kMultiMinus14, last), 6);
            c.countExtreme(diff);
          }
        }
        c.GpsTime[c.GpsSeq] = addDiff(c.GpsTime[c.GpsSeq], diff);
      }
      else if (s == kCodeFull14)
      {
        c.GpsNext = (c.GpsNext + 1) & 3;
        const std::int32_t high =
          c.GpsC.decompress(d, std::int32_t(std::uint64_t(c.GpsTime[c.GpsSeq]) >> 32), 8);
        const std::uint64_t low = d.readInt();
        c.GpsTime[c.GpsNext] = std::int64_t((std::uint64_t(std::uint32_t(high)) << 32) | low);
        c.GpsSeq = c.GpsNext;
        c.GpsDiff[c.GpsSeq] = 0;
        c.GpsExtreme[c.GpsSeq] = 0;
      }
      else
      {
        c.GpsSeq = (c.GpsSeq + s - kCodeFull14) & 3;
        continue;
      }
      break;
    }
    c.Last.gps = c.GpsTime[c.GpsSeq];
  }

  void next(std::uint8_t* rec)
  {
    if (!Started)
    {
      first(rec);
      return;
    }
    Channel14& prev = *S.Ch[S.LastChannel];
    Decoder& xy = *Dec[XY];
    const std::uint32_t stream = (prev.Last.rn == 1 ? 1u : 0u) |
      (prev.Last.rn >= prev.Last.nr ? 2u : 0u) | (prev.GpsChanged ? 4u : 0u);
    const std::uint32_t cv = xy.decodeSymbol(prev.Changed[stream]);
    const bool channelChanged = (cv >> 6) & 1, sourceChanged = (cv >> 5) & 1,
               gpsChanged = (cv >> 4) & 1, angleChanged = (cv >> 3) & 1, nrChanged = (cv >> 2) & 1,
               rnMinus = (cv >> 1) & 1, rnPlus = cv & 1;
    std::uint32_t sc = prev.Last.channel;
    if (channelChanged)
    {
      sc = (sc + xy.decodeSymbol(prev.ScannerChannel) + 1) & 3;
      S.LastChannel = int(sc);
    }
    Channel14& c = *S.Ch[sc];
    if (!c.Have)
    {
      c.seed(prev.Last);
    }
    c.Last.channel = sc;
    std::uint32_t n = c.Last.nr, r = c.Last.rn;
    if (nrChanged)
    {
      n = xy.decodeSymbol(c.Nr[c.Last.nr]);
    }
    c.Last.nr = n;
    if (rnPlus && !rnMinus)
    {
      r = (r + 1) & 15;
    }
    else if (rnMinus && !rnPlus)
    {
      r = (r + 15) & 15;
    }
    else if (rnPlus && rnMinus)
    {
      r = gpsChanged ? xy.decodeSymbol(c.Rn[r]) : (r + xy.decodeSymbol(c.RnGpsSame) + 2) & 15;
    }
    c.Last.rn = r;
    const std::uint32_t single = n == 1 ? 1 : 0;
    const std::uint32_t ctx = (std::uint32_t(kMap6[n][r]) << 1) | (gpsChanged ? 1 : 0);
    std::int32_t diff = c.Dx.decompress(xy, c.XMed[ctx].get(), single);
    c.Last.x = wrapAdd(c.Last.x, diff);
    c.XMed[ctx].add(diff);
    std::uint32_t k = std::min<std::uint32_t>(c.Dx.k(), 20) & ~1u;
    diff = c.Dy.decompress(xy, c.YMed[ctx].get(), single | k);
    c.Last.y = wrapAdd(c.Last.y, diff);
    c.YMed[ctx].add(diff);
    if (Valid[Zl])
    {
      k = std::min<std::uint32_t>((c.Dx.k() + c.Dy.k()) / 2, 18) & ~1u;
      const std::uint32_t l = level8(n, r);
      c.Last.z = c.Zc.decompress(*Dec[Zl], c.LastZ[l], single | k);
      c.LastZ[l] = c.Last.z;
    }
    if (Valid[Class])
    {
      const std::uint32_t cc = ((r == 1 && r >= n) ? 1u : 0u) | ((c.Last.cls & 0x1Fu) << 1);
      c.Last.cls = std::uint8_t(Dec[Class]->decodeSymbol(c.ClassM[cc]));
    }
    if (Valid[Flags])
    {
      const std::uint32_t f = Dec[Flags]->decodeSymbol(c.FlagM[c.Last.flags()]);
      c.Last.eof = (f >> 5) & 1;
      c.Last.scanDir = (f >> 4) & 1;
      c.Last.classFlags = f & 15;
    }
    if (Valid[Intensity])
    {
      const std::uint32_t ic = (gpsChanged ? 1u : 0u) | (r >= n ? 2u : 0u) | (r == 1 ? 4u : 0u);
      const std::uint16_t v =
        std::uint16_t(c.IntensityC.decompress(*Dec[Intensity], c.LastIntensity[ic], ic >> 1));
      c.LastIntensity[ic] = v;
      c.Last.intensity = v;
    }
    if (angleChanged)
    {
      c.Last.scanAngle = std::int16_t(
        c.ScanAngleC.decompress(*Dec[ScanAngle], c.Last.scanAngle, gpsChanged ? 1 : 0));
    }
    if (Valid[UserData])
    {
      c.Last.user = std::uint8_t(Dec[UserData]->decodeSymbol(c.UserM[c.Last.user / 4]));
    }
    if (sourceChanged)
    {
      c.Last.sourceId = std::uint16_t(c.SourceIdC.decompress(*Dec[SourceId], c.Last.sourceId, 0));
    }
    if (gpsChanged)
    {
      decodeGps(c);
    }
    c.GpsChanged = gpsChanged;
    c.Last.pack(rec);
    // The context of the items after POINT14 (version 3): the channel on a point that changes
    // it, else 0 (what LASzip's v3 coders do; version 4 passes the channel always).
    const int itemContext = channelChanged ? int(sc) : 0;
    if (S.HasRgb)
    {
      decodeRgb(rec + 30, itemContext);
    }
    if (S.HasNir)
    {
      decodeNir(rec + 36, itemContext);
    }
  }

  // The last colour of the new channel, or of the previous one for a channel's first point.
  void decodeRgb(std::uint8_t* out, int sc)
  {
    RgbChannel& c = *S.RgbCh[sc];
    if (!Valid[Rgb])
    {
      std::memcpy(out, S.RgbCh[S.RgbLastChannel]->Last, 6);
      return;
    }
    std::uint16_t* lastp = S.RgbCh[S.RgbLastChannel]->Last;
    if (sc != S.RgbLastChannel)
    {
      S.RgbLastChannel = sc;
      if (!c.Have)
      {
        c.Have = true;
        std::memcpy(c.Last, lastp, 6);
        lastp = c.Last;
      }
    }
    Decoder& d = *Dec[Rgb];
    const int lr = lastp[0], lg = lastp[1], lb = lastp[2];
    const std::uint32_t sym = d.decodeSymbol(c.Used);
    int r = (sym & 1) ? std::uint8_t(d.decodeSymbol(c.Diff[0]) + (lr & 0xFF)) : (lr & 0xFF);
    r |= (sym & 2) ? std::uint8_t(d.decodeSymbol(c.Diff[1]) + (lr >> 8)) << 8 : (lr & 0xFF00);
    int g, b;
    if (sym & 64)
    {
      int diff = (r & 0xFF) - (lr & 0xFF);
      g = (sym & 4) ? std::uint8_t(d.decodeSymbol(c.Diff[2]) + clamp8(diff + (lg & 0xFF))) : (lg & 0xFF);
      if (sym & 16)
      {
        const std::uint32_t corr = d.decodeSymbol(c.Diff[4]);
        diff = (diff + (g & 0xFF) - (lg & 0xFF)) / 2;
        b = std::uint8_t(corr + clamp8(diff + (lb & 0xFF)));
      }
      else
      {
        b = lb & 0xFF;
      }
      diff = (r >> 8) - (lr >> 8);
      g |= (sym & 8) ? std::uint8_t(d.decodeSymbol(c.Diff[3]) + clamp8(diff + (lg >> 8))) << 8 : (lg & 0xFF00);
      if (sym & 32)
      {
        const std::uint32_t corr = d.decodeSymbol(c.Diff[5]);
        diff = (diff + (g >> 8) - (lg >> 8)) / 2;
        b |= std::uint8_t(corr + clamp8(diff + (lb >> 8))) << 8;
      }
      else
      {
        b |= lb & 0xFF00;
      }
    }
    else
    {
      g = b = r;
    }
    lastp[0] = std::uint16_t(r);
    lastp[1] = std::uint16_t(g);
    lastp[2] = std::uint16_t(b);
    std::memcpy(out, lastp, 6);
  }

  void decodeNir(std::uint8_t* out, int sc)
  {
    NirChannel& c = *S.NirCh[sc];
    if (!Valid[Nir])
    {
      store(out, S.NirCh[S.NirLastChannel]->Last);
      return;
    }
    std::uint16_t* lastp = &S.NirCh[S.NirLastChannel]->Last;
    if (sc != S.NirLastChannel)
    {
      S.NirLastChannel = sc;
      if (!c.Have)
      {
        c.Have = true;
        c.Last = *lastp;
        lastp = &c.Last;
      }
    }
    Decoder& d = *Dec[Nir];
    const std::uint32_t sym = d.decodeSymbol(c.Used);
    int v = (sym & 1) ? std::uint8_t(d.decodeSymbol(c.Diff[0]) + (*lastp & 0xFF)) : (*lastp & 0xFF);
    v |= (sym & 2) ? std::uint8_t(d.decodeSymbol(c.Diff[1]) + (*lastp >> 8)) << 8 : (*lastp & 0xFF00);
    *lastp = std::uint16_t(v);
    store(out, *lastp);
  }
};

Layered14Decoder::Layered14Decoder(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size)
  : P(new Impl(items, data, size))
{
}
Layered14Decoder::~Layered14Decoder() = default;
void Layered14Decoder::next(std::uint8_t* record)
{
  this->P->next(record);
}
std::size_t Layered14Decoder::overrun() const
{
  std::size_t o = this->P->Overrun;
  for (const auto& d : this->P->Dec)
  {
    o += d ? d->overrun() : 0;
  }
  return o - this->P->Initial;
}

// ------------------------------------------------------------------------------------ encoder
struct Layered14Encoder::Impl
{
  explicit Impl(const std::vector<Item>& items)
    : Items(items)
  {
    for (const Item& it : items)
    {
      RecordSize += it.size;
    }
    HasRgb = items.size() > 1;
    HasNir = HasRgb && items[1].type == Item::RgbNir14;
  }
  std::vector<Item> Items;
  std::size_t RecordSize = 0;
  bool HasRgb = false, HasNir = false;
  std::unique_ptr<State14> S;
  std::vector<std::uint8_t> Raw;
  std::vector<std::uint8_t> Bufs[LayerCount];
  std::unique_ptr<Encoder> Enc[LayerCount];
  bool Valid[LayerCount] = {};
  std::uint32_t Count = 0;

  void start(const std::uint8_t* rec)
  {
    S.reset(new State14(false, HasRgb, HasNir));
    Raw.assign(rec, rec + RecordSize);
    for (int l = 0; l < LayerCount; ++l)
    {
      Bufs[l].clear();
      Enc[l].reset(new Encoder(Bufs[l]));
      Valid[l] = l == XY || l == Zl;
    }
    P14 p;
    p.unpack(rec);
    const int sc = int(p.channel);
    S->Ch[sc]->seed(p);
    S->LastChannel = sc;
    if (HasRgb)
    {
      RgbChannel& c = *S->RgbCh[sc];
      c.Have = true;
      for (int k = 0; k < 3; ++k)
      {
        c.Last[k] = load<std::uint16_t>(rec + 30 + 2 * k);
      }
      S->RgbLastChannel = sc;
    }
    if (HasNir)
    {
      NirChannel& c = *S->NirCh[sc];
      c.Have = true;
      c.Last = load<std::uint16_t>(rec + 36);
      S->NirLastChannel = sc;
    }
    Count = 1;
  }

  void encodeGps(Channel14& c, std::int64_t t)
  {
    Encoder& e = *Enc[Gps];
    Valid[Gps] = true;
    auto fits = [](std::int64_t d) { return d == std::int64_t(std::int32_t(d)); };
    auto diffTo = [&c, t](std::uint32_t seq) {
      return std::int64_t(std::uint64_t(t) - std::uint64_t(c.GpsTime[seq]));
    };
    auto findSeq = [&](int from) {
      for (int i = from; i < 4; ++i)
      {
        if (fits(diffTo((c.GpsSeq + i) & 3)))
        {
          return i;
        }
      }
      return -1;
    };
    for (;;)
    {
      if (c.GpsDiff[c.GpsSeq] == 0)
      {
        const int idx = findSeq(0);
        if (idx == 0)
        {
          const std::int32_t d = std::int32_t(diffTo(c.GpsSeq));
          e.encodeSymbol(c.Gps0Diff, 0);
          c.GpsC.compress(e, 0, d, 0);
          c.GpsDiff[c.GpsSeq] = d;
          c.GpsExtreme[c.GpsSeq] = 0;
        }
        else if (idx > 0)
        {
          e.encodeSymbol(c.Gps0Diff, std::uint32_t(idx + 1));
          c.GpsSeq = (c.GpsSeq + std::uint32_t(idx)) & 3;
          continue;
        }
        else
        {
          e.encodeSymbol(c.Gps0Diff, 1);
          newSequence(c, e, t);
        }
        c.GpsTime[c.GpsSeq] = t;
        return;
      }
      const std::int64_t d64 = diffTo(c.GpsSeq);
      if (fits(d64))
      {
        const std::int32_t d = std::int32_t(d64);
        const std::int32_t last = c.GpsDiff[c.GpsSeq];
        const float f = float(d) / float(last);
        const std::int32_t multi = f >= 1e6f ? 1000000
          : f <= -1e6f                       ? -1000000
          : f >= 0                           ? std::int32_t(f + 0.5f)
                                             : std::int32_t(f - 0.5f);
        if (multi > 0 && multi < std::int32_t(kMulti14))
        {
          e.encodeSymbol(c.GpsMulti, std::uint32_t(multi));
          c.GpsC.compress(e, wrapMul(multi, last), d, multi == 1 ? 1 : multi < 10 ? 2 : 3);
          if (multi == 1)
          {
            c.GpsExtreme[c.GpsSeq] = 0;
          }
        }
        else if (multi >= std::int32_t(kMulti14))
        {
          e.encodeSymbol(c.GpsMulti, kMulti14);
          c.GpsC.compress(e, wrapMul(kMulti14, last), d, 4);
          c.countExtreme(d);
        }
        else if (multi < 0 && multi > kMultiMinus14)
        {
          e.encodeSymbol(c.GpsMulti, std::uint32_t(std::int32_t(kMulti14) - multi));
          c.GpsC.compress(e, wrapMul(multi, last), d, 5);
        }
        else if (multi <= kMultiMinus14)
        {
          e.encodeSymbol(c.GpsMulti, std::uint32_t(std::int32_t(kMulti14) - kMultiMinus14));
          c.GpsC.compress(e, wrapMul(kMultiMinus14, last), d, 6);
          c.countExtreme(d);
        }
        else
        {
          e.encodeSymbol(c.GpsMulti, 0);
          c.GpsC.compress(e, 0, d, 7);
          c.countExtreme(d);
        }
      }
      else
      {
        const int idx = findSeq(1);
        if (idx > 0)
        {
          e.encodeSymbol(c.GpsMulti, kCodeFull14 + std::uint32_t(idx));
          c.GpsSeq = (c.GpsSeq + std::uint32_t(idx)) & 3;
          continue;
        }
        e.encodeSymbol(c.GpsMulti, kCodeFull14);
        newSequence(c, e, t);
      }
      c.GpsTime[c.GpsSeq] = t;
      return;
    }
  }
  static void newSequence(Channel14& c, Encoder& e, std::int64_t t)
  {
    c.GpsC.compress(e, std::int32_t(std::uint64_t(c.GpsTime[c.GpsSeq]) >> 32),
      std::int32_t(std::uint64_t(t) >> 32), 8);
    e.writeInt(std::uint32_t(std::uint64_t(t)));
    c.GpsNext = (c.GpsNext + 1) & 3;
    c.GpsSeq = c.GpsNext;
    c.GpsDiff[c.GpsSeq] = 0;
    c.GpsExtreme[c.GpsSeq] = 0;
  }

  void add(const std::uint8_t* rec)
  {
    if (!S)
    {
      start(rec);
      return;
    }
    ++Count;
    P14 p;
    p.unpack(rec);
    const std::uint32_t sc = p.channel;
    Channel14& prev = *S->Ch[S->LastChannel];
    const std::uint32_t stream = (prev.Last.rn == 1 ? 1u : 0u) |
      (prev.Last.rn >= prev.Last.nr ? 2u : 0u) | (prev.GpsChanged ? 4u : 0u);
    Channel14& c = *S->Ch[sc];
    const P14& old = c.Have ? c.Last : prev.Last;
    const bool gpsChanged = p.gps != old.gps; // the bits: -0.0 and NaN payloads kept
    const bool sourceChanged = p.sourceId != old.sourceId;
    const bool angleChanged = p.scanAngle != old.scanAngle;
    const std::uint32_t lastN = old.nr, lastR = old.rn, n = p.nr, r = p.rn;
    const bool inc = r == ((lastR + 1) & 15), dec = r == ((lastR + 15) & 15);
    const bool misc = r != lastR && !inc && !dec;
    const std::uint32_t cv = ((inc || misc) ? 1u : 0u) | ((dec || misc) ? 2u : 0u) |
      (n != lastN ? 4u : 0u) | (angleChanged ? 8u : 0u) | (gpsChanged ? 16u : 0u) |
      (sourceChanged ? 32u : 0u) | (int(sc) != S->LastChannel ? 64u : 0u);
    Encoder& xy = *Enc[XY];
    const int itemContext = int(sc) != S->LastChannel ? int(sc) : 0; // see the decoder
    xy.encodeSymbol(prev.Changed[stream], cv);
    if (int(sc) != S->LastChannel)
    {
      xy.encodeSymbol(prev.ScannerChannel, (sc + 4 - std::uint32_t(S->LastChannel) - 1) & 3);
    }
    if (!c.Have)
    {
      c.seed(prev.Last);
    }
    if (n != lastN)
    {
      xy.encodeSymbol(c.Nr[lastN], n);
    }
    if (misc)
    {
      if (gpsChanged)
      {
        xy.encodeSymbol(c.Rn[lastR], r);
      }
      else
      {
        xy.encodeSymbol(c.RnGpsSame, (r + 16 - lastR - 2) & 15);
      }
    }
    const std::uint32_t single = n == 1 ? 1 : 0;
    const std::uint32_t ctx = (std::uint32_t(kMap6[n][r]) << 1) | (gpsChanged ? 1 : 0);
    std::int32_t diff = wrapSub(p.x, c.Last.x);
    c.Dx.compress(xy, c.XMed[ctx].get(), diff, single);
    c.XMed[ctx].add(diff);
    std::uint32_t k = std::min<std::uint32_t>(c.Dx.k(), 20) & ~1u;
    diff = wrapSub(p.y, c.Last.y);
    c.Dy.compress(xy, c.YMed[ctx].get(), diff, single | k);
    c.YMed[ctx].add(diff);
    k = std::min<std::uint32_t>((c.Dx.k() + c.Dy.k()) / 2, 18) & ~1u;
    const std::uint32_t l = level8(n, r);
    c.Zc.compress(*Enc[Zl], c.LastZ[l], p.z, single | k);
    c.LastZ[l] = p.z;
    {
      const std::uint32_t cc = ((r == 1 && r >= n) ? 1u : 0u) | ((c.Last.cls & 0x1Fu) << 1);
      Valid[Class] = Valid[Class] || p.cls != c.Last.cls;
      Enc[Class]->encodeSymbol(c.ClassM[cc], p.cls);
    }
    {
      const std::uint32_t f = p.flags(), lf = c.Last.flags();
      Valid[Flags] = Valid[Flags] || f != lf;
      Enc[Flags]->encodeSymbol(c.FlagM[lf], f);
    }
    {
      const std::uint32_t ic = (gpsChanged ? 1u : 0u) | (r >= n ? 2u : 0u) | (r == 1 ? 4u : 0u);
      Valid[Intensity] = Valid[Intensity] || p.intensity != c.Last.intensity;
      c.IntensityC.compress(*Enc[Intensity], c.LastIntensity[ic], p.intensity, ic >> 1);
      c.LastIntensity[ic] = p.intensity;
    }
    if (p.scanAngle != c.Last.scanAngle)
    {
      Valid[ScanAngle] = true;
      c.ScanAngleC.compress(*Enc[ScanAngle], c.Last.scanAngle, p.scanAngle, gpsChanged ? 1 : 0);
    }
    {
      Valid[UserData] = Valid[UserData] || p.user != c.Last.user;
      Enc[UserData]->encodeSymbol(c.UserM[c.Last.user / 4], p.user);
    }
    if (sourceChanged)
    {
      Valid[SourceId] = true;
      c.SourceIdC.compress(*Enc[SourceId], c.Last.sourceId, p.sourceId, 0);
    }
    if (gpsChanged)
    {
      encodeGps(c, p.gps);
    }
    S->LastChannel = int(sc);
    c.GpsChanged = gpsChanged;
    c.Last = p;
    if (HasRgb)
    {
      encodeRgb(rec + 30, itemContext);
    }
    if (HasNir)
    {
      encodeNir(rec + 36, itemContext);
    }
  }

  void encodeRgb(const std::uint8_t* in, int sc)
  {
    RgbChannel& c = *S->RgbCh[sc];
    std::uint16_t* lastp = S->RgbCh[S->RgbLastChannel]->Last;
    if (!c.Have)
    {
      c.Have = true;
      std::memcpy(c.Last, lastp, 6);
      lastp = c.Last;
    }
    const int r = load<std::uint16_t>(in), g = load<std::uint16_t>(in + 2),
              b = load<std::uint16_t>(in + 4);
    const int lr = lastp[0], lg = lastp[1], lb = lastp[2];
    std::uint32_t sym = std::uint32_t((lr & 0xFF) != (r & 0xFF)) |
      (std::uint32_t((lr & 0xFF00) != (r & 0xFF00)) << 1) |
      (std::uint32_t((lg & 0xFF) != (g & 0xFF)) << 2) |
      (std::uint32_t((lg & 0xFF00) != (g & 0xFF00)) << 3) |
      (std::uint32_t((lb & 0xFF) != (b & 0xFF)) << 4) |
      (std::uint32_t((lb & 0xFF00) != (b & 0xFF00)) << 5);
    const bool grey = (r & 0xFF) == (g & 0xFF) && (r & 0xFF) == (b & 0xFF) &&
      (r & 0xFF00) == (g & 0xFF00) && (r & 0xFF00) == (b & 0xFF00);
    sym |= std::uint32_t(!grey) << 6;
    Valid[Rgb] = Valid[Rgb] || sym != 0;
    Encoder& e = *Enc[Rgb];
    e.encodeSymbol(c.Used, sym);
    int dl = 0, dh = 0;
    if (sym & 1)
    {
      dl = (r & 0xFF) - (lr & 0xFF);
      e.encodeSymbol(c.Diff[0], std::uint8_t(dl));
    }
    if (sym & 2)
    {
      dh = (r >> 8) - (lr >> 8);
      e.encodeSymbol(c.Diff[1], std::uint8_t(dh));
    }
    if (sym & 64)
    {
      if (sym & 4)
      {
        e.encodeSymbol(c.Diff[2], std::uint8_t((g & 0xFF) - clamp8(dl + (lg & 0xFF))));
      }
      if (sym & 16)
      {
        dl = (dl + (g & 0xFF) - (lg & 0xFF)) / 2;
        e.encodeSymbol(c.Diff[4], std::uint8_t((b & 0xFF) - clamp8(dl + (lb & 0xFF))));
      }
      if (sym & 8)
      {
        e.encodeSymbol(c.Diff[3], std::uint8_t((g >> 8) - clamp8(dh + (lg >> 8))));
      }
      if (sym & 32)
      {
        dh = (dh + (g >> 8) - (lg >> 8)) / 2;
        e.encodeSymbol(c.Diff[5], std::uint8_t((b >> 8) - clamp8(dh + (lb >> 8))));
      }
    }
    lastp[0] = std::uint16_t(r);
    lastp[1] = std::uint16_t(g);
    lastp[2] = std::uint16_t(b);
    S->RgbLastChannel = sc;
  }

  void encodeNir(const std::uint8_t* in, int sc)
  {
    NirChannel& c = *S->NirCh[sc];
    std::uint16_t* lastp = &S->NirCh[S->NirLastChannel]->Last;
    if (!c.Have)
    {
      c.Have = true;
      c.Last = *lastp;
      lastp = &c.Last;
    }
    const int v = load<std::uint16_t>(in), lv = *lastp;
    const bool lo = (lv & 0xFF) != (v & 0xFF), hi = (lv & 0xFF00) != (v & 0xFF00);
    const std::uint32_t sym = (lo ? 1u : 0u) | (hi ? 2u : 0u);
    Valid[Nir] = Valid[Nir] || sym != 0;
    Encoder& e = *Enc[Nir];
    e.encodeSymbol(c.Used, sym);
    if (lo)
    {
      e.encodeSymbol(c.Diff[0], std::uint8_t((v & 0xFF) - (lv & 0xFF)));
    }
    if (hi)
    {
      e.encodeSymbol(c.Diff[1], std::uint8_t((v >> 8) - (lv >> 8)));
    }
    *lastp = std::uint16_t(v);
    S->NirLastChannel = sc;
  }

  void finish(std::vector<std::uint8_t>& out)
  {
    if (!S)
    {
      return;
    }
    const int layers = Gps + 1 + (HasRgb ? 1 : 0) + (HasNir ? 1 : 0);
    auto which = [](int l) { return l <= Gps ? l : (l == Gps + 1 ? int(Rgb) : int(Nir)); };
    out.insert(out.end(), Raw.begin(), Raw.end());
    std::uint8_t b4[4];
    store(b4, Count);
    out.insert(out.end(), b4, b4 + 4);
    for (int l = 0; l < layers; ++l)
    {
      const int w = which(l);
      Enc[w]->done();
      store(b4, std::uint32_t(Valid[w] ? Bufs[w].size() : 0));
      out.insert(out.end(), b4, b4 + 4);
    }
    for (int l = 0; l < layers; ++l)
    {
      const int w = which(l);
      if (Valid[w])
      {
        out.insert(out.end(), Bufs[w].begin(), Bufs[w].end());
      }
    }
    S.reset();
  }
};

Layered14Encoder::Layered14Encoder(const std::vector<Item>& items)
  : P(new Impl(items))
{
}
Layered14Encoder::~Layered14Encoder() = default;
void Layered14Encoder::add(const std::uint8_t* record)
{
  this->P->add(record);
}
void Layered14Encoder::finish(std::vector<std::uint8_t>& out)
{
  this->P->finish(out);
}
} // namespace laz
} // namespace las
} // namespace um
