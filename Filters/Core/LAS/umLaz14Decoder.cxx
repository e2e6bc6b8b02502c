// Decoding of the layered LAS 1.4 LAZ chunks (point formats 6-8), see umLaz14.h. Prediction
// rules and contexts from the LAZ specification's POINT14/RGB14/RGBNIR14 version 3; the encoder
// (umLaz14Encoder.cxx) mirrors every step.
#include "umLaz14State.h"

namespace um
{
namespace las
{
namespace laz
{
namespace
{
using namespace layered;

// ------------------------------------------------------------------------------------ decoder
struct Layered14Decoder final : ChunkDecoder::Backend
{
  Layered14Decoder(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size)
    : I(items)
    , S(true, I.HasRgb, I.HasNir, I.Bytes)
    , Data(data)
    , Size(size)
    , Dec(LayerCount + I.Bytes)
    , Valid(LayerCount + I.Bytes, false)
  {
    S.RecordSize = I.RecordSize;
  }
  Items14 I;
  State14 S;
  const std::uint8_t* Data;
  std::size_t Size;
  std::vector<std::unique_ptr<Decoder>> Dec; ///< by Layer, then the byte layers
  std::vector<bool> Valid;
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
    if (I.Bytes)
    {
      ByteChannel& c = *S.ByteCh[sc];
      c.Have = true;
      std::memcpy(c.Last.data(), rec + I.BytesAt, I.Bytes);
      S.ByteLastChannel = sc;
    }
    // the chunk's point count, the layer sizes, the layers
    std::size_t at = n + 4;
    const int layers = int(I.Order.size());
    std::vector<std::uint32_t> sizes(I.Order.size(), 0);
    if (at + 4 * std::size_t(layers) > Size)
    {
      Overrun += 1000;
      at = Size;
    }
    else
    {
      for (int l = 0; l < layers; ++l)
      {
        sizes[std::size_t(l)] = load<std::uint32_t>(Data + at + 4 * std::size_t(l));
      }
      at += 4 * std::size_t(layers);
    }
    for (int l = 0; l < layers; ++l)
    {
      const int which = I.Order[std::size_t(l)];
      std::size_t len = sizes[std::size_t(l)];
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
    for (std::size_t l = 0; l < Dec.size(); ++l)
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
          newSequence(c, d);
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
        newSequence(c, d);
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
  // A time of a new sequence (the encoder's newSequence()): its high 32 bits predicted by the
  // current sequence's, the low 32 raw.
  static void newSequence(Channel14& c, Decoder& d)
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

  void next(std::uint8_t* rec) override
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
    // The context of the items after POINT14: version 3 passes the channel only on a point that
    // changes it, else 0 (LASzip's v3 coders, laz-perf); version 4 always the point's channel, and
    // on a switch to a channel seen before predicts from that channel's last item (v3: from the
    // previous channel's). Checked on a LASzip-written v4 file (all four channels, RGB, bytes).
    const int itemContext = (I.Version >= 4 || channelChanged) ? int(sc) : 0;
    if (S.HasRgb)
    {
      decodeRgb(rec + 30, itemContext);
    }
    if (S.HasNir)
    {
      decodeNir(rec + 36, itemContext);
    }
    if (I.Bytes)
    {
      decodeBytes(rec + I.BytesAt, itemContext);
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
      else if (I.Version >= 4)
      {
        lastp = c.Last;
      }
    }
    laz::decodeRgb(*Dec[Rgb], c.Used, c.Diff.data(), lastp);
    std::memcpy(out, lastp, 6);
  }

  void decodeBytes(std::uint8_t* out, int sc)
  {
    ByteChannel& c = *S.ByteCh[sc];
    std::uint8_t* lastp = S.ByteCh[S.ByteLastChannel]->Last.data();
    if (sc != S.ByteLastChannel)
    {
      S.ByteLastChannel = sc;
      if (!c.Have)
      {
        c.Have = true;
        std::memcpy(c.Last.data(), lastp, I.Bytes);
        lastp = c.Last.data();
      }
      else if (I.Version >= 4)
      {
        lastp = c.Last.data();
      }
    }
    for (std::size_t b = 0; b < I.Bytes; ++b)
    {
      if (Valid[LayerCount + b])
      {
        lastp[b] = std::uint8_t(lastp[b] + Dec[LayerCount + b]->decodeSymbol(c.Models[b]));
      }
      out[b] = lastp[b];
    }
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
      else if (I.Version >= 4)
      {
        lastp = &c.Last;
      }
    }
    Decoder& d = *Dec[Nir];
    const std::uint32_t sym = d.decodeSymbol(c.Used);
    int v = (sym & 1) ? std::uint8_t(d.decodeSymbol(c.Diff[0]) + (*lastp & 0xFF)) : (*lastp & 0xFF);
    v |=
      (sym & 2) ? std::uint8_t(d.decodeSymbol(c.Diff[1]) + (*lastp >> 8)) << 8 : (*lastp & 0xFF00);
    *lastp = std::uint16_t(v);
    store(out, *lastp);
  }

  std::size_t overrun() const override
  {
    std::size_t o = Overrun;
    for (const auto& d : Dec)
    {
      o += d ? d->overrun() : 0;
    }
    return o - Initial;
  }
};

} // namespace

std::unique_ptr<ChunkDecoder::Backend> layered14Decoder(
  const std::vector<Item>& items, const std::uint8_t* data, std::size_t size)
{
  return std::unique_ptr<ChunkDecoder::Backend>(new Layered14Decoder(items, data, size));
}
} // namespace laz
} // namespace las
} // namespace um
