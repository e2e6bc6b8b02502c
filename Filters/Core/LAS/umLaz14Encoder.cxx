// Encoding of the layered LAS 1.4 LAZ chunks (point formats 6-8), see umLaz14.h: the mirror of
// umLaz14Decoder.cxx. Layers whose field never changes from the channel's last point are left
// empty (0 bytes), as the format allows.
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

// ------------------------------------------------------------------------------------ encoder
struct Layered14Encoder final : ChunkEncoder::Backend
{
  explicit Layered14Encoder(const std::vector<Item>& items)
    : Items(items)
    , I(items)
    , Bufs(LayerCount + I.Bytes)
    , Enc(LayerCount + I.Bytes)
    , Valid(LayerCount + I.Bytes, false)
  {
    RecordSize = I.RecordSize;
    HasRgb = I.HasRgb;
    HasNir = I.HasNir;
  }
  std::vector<Item> Items;
  std::size_t RecordSize = 0;
  bool HasRgb = false, HasNir = false;
  std::unique_ptr<State14> S;
  std::vector<std::uint8_t> Raw;
  Items14 I;
  std::vector<std::vector<std::uint8_t>> Bufs; ///< by Layer, then the byte layers
  std::vector<std::unique_ptr<Encoder>> Enc;
  std::vector<bool> Valid;
  std::uint32_t Count = 0;

  void start(const std::uint8_t* rec)
  {
    S.reset(new State14(false, HasRgb, HasNir, I.Bytes));
    Raw.assign(rec, rec + RecordSize);
    for (std::size_t l = 0; l < Bufs.size(); ++l)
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
    if (I.Bytes)
    {
      ByteChannel& c = *S->ByteCh[sc];
      c.Have = true;
      std::memcpy(c.Last.data(), rec + I.BytesAt, I.Bytes);
      S->ByteLastChannel = sc;
    }
    Count = 1;
  }

  void encodeGps(Channel14& c, std::int64_t t)
  {
    Encoder& e = *Enc[Gps];
    Valid[Gps] = true;
    auto fits = [](std::int64_t d) { return d == std::int64_t(std::int32_t(d)); };
    auto diffTo = [&c, t](std::uint32_t seq)
    { return std::int64_t(std::uint64_t(t) - std::uint64_t(c.GpsTime[seq])); };
    auto findSeq = [&](int from)
    {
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

  void add(const std::uint8_t* rec) override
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
    if (I.Bytes)
    {
      encodeBytes(rec + I.BytesAt, itemContext);
    }
  }

  void encodeBytes(const std::uint8_t* in, int sc)
  {
    ByteChannel& c = *S->ByteCh[sc];
    std::uint8_t* lastp = S->ByteCh[S->ByteLastChannel]->Last.data();
    if (!c.Have)
    {
      c.Have = true;
      std::memcpy(c.Last.data(), lastp, I.Bytes);
      lastp = c.Last.data();
    }
    for (std::size_t b = 0; b < I.Bytes; ++b)
    {
      const std::uint8_t diff = std::uint8_t(in[b] - lastp[b]);
      Enc[LayerCount + b]->encodeSymbol(c.Models[b], diff);
      if (diff)
      {
        Valid[LayerCount + b] = true;
        lastp[b] = in[b];
      }
    }
    S->ByteLastChannel = sc;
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
    const std::uint32_t sym = laz::encodeRgb(*Enc[Rgb], c.Used, c.Diff.data(), lastp, in);
    Valid[Rgb] = Valid[Rgb] || sym != 0;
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

  void finish(std::vector<std::uint8_t>& out) override
  {
    if (!S)
    {
      return;
    }
    const int layers = int(I.Order.size());
    auto which = [this](int l) { return std::size_t(I.Order[std::size_t(l)]); };
    out.insert(out.end(), Raw.begin(), Raw.end());
    std::uint8_t b4[4];
    store(b4, Count);
    out.insert(out.end(), b4, b4 + 4);
    for (int l = 0; l < layers; ++l)
    {
      const std::size_t w = which(l);
      Enc[w]->done();
      store(b4, std::uint32_t(Valid[w] ? Bufs[w].size() : 0));
      out.insert(out.end(), b4, b4 + 4);
    }
    for (int l = 0; l < layers; ++l)
    {
      const std::size_t w = which(l);
      if (Valid[w])
      {
        out.insert(out.end(), Bufs[w].begin(), Bufs[w].end());
      }
    }
    S.reset();
  }
};

} // namespace

std::unique_ptr<ChunkEncoder::Backend> layered14Encoder(const std::vector<Item>& items)
{
  return std::unique_ptr<ChunkEncoder::Backend>(new Layered14Encoder(items));
}
} // namespace laz
} // namespace las
} // namespace um
