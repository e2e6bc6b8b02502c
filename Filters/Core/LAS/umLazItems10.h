// The item coders of LAZ point formats 0-3 (LASzip 2.x, version 2 items): POINT10, GPSTIME11,
// RGB12 and BYTE, each an encoder and a decoder side by side so that they visibly make the same
// decisions in the same order. Internal to um_las (umLazItems.cxx).
#pragma once

#include "umLazCoder.h"
#include "umLazRgb.h"

#include <array>
#include <cstring>
#include <memory>
#include <vector>

namespace um
{
namespace las
{
namespace laz
{
namespace items10
{
// Which of the 16 return contexts (m) and 8 return levels (l) a (number of returns n, return r)
// pair belongs to: the tables of the LAZ specification.
inline constexpr std::uint8_t kReturnMap[8][8] = {
  { 15, 14, 13, 12, 11, 10, 9, 8 },
  { 14, 0, 1, 3, 6, 10, 10, 9 },
  { 13, 1, 2, 4, 7, 11, 11, 10 },
  { 12, 3, 4, 5, 8, 12, 12, 11 },
  { 11, 6, 7, 8, 9, 13, 13, 12 },
  { 10, 10, 11, 12, 13, 14, 14, 13 },
  { 9, 10, 11, 12, 13, 14, 15, 14 },
  { 8, 9, 10, 11, 12, 13, 14, 15 },
};
// The return level of the specification's table is the distance |n - r|.
inline constexpr unsigned returnLevel(unsigned n, unsigned r)
{
  return n > r ? n - r : r - n;
}

// 256 models selected by the previous value of a byte, made when first used.
class ModelsByByte
{
public:
  explicit ModelsByByte(bool decoding)
    : Decoding(decoding)
  {
  }
  SymbolModel& operator[](std::uint8_t b)
  {
    if (!this->M[b])
    {
      this->M[b].reset(new SymbolModel(256, this->Decoding));
    }
    return *this->M[b];
  }

private:
  bool Decoding;
  std::array<std::unique_ptr<SymbolModel>, 256> M;
};

// ---- POINT10 v2: x y z int32, intensity u16, bit byte, class, scan angle, user data, source id
class Point10Coder
{
public:
  explicit Point10Coder(bool decoding)
    : Changed(64, decoding)
    , ScanAngle{ { SymbolModel(256, decoding), SymbolModel(256, decoding) } }
    , BitByte(decoding)
    , Classification(decoding)
    , UserData(decoding)
    , Intensity(16, 4, decoding)
    , SourceId(16, 1, decoding)
    , Dx(32, 2, decoding)
    , Dy(32, 22, decoding)
    , Z(32, 20, decoding)
  {
  }

  void first(const std::uint8_t* item)
  {
    std::memcpy(this->Last, item, 20);
    // The prediction of an unchanged intensity is the last one of the return context; the raw
    // first record sets none.
    store<std::uint16_t>(this->Last + 12, 0);
  }

  void encode(Encoder& enc, const std::uint8_t* item)
  {
    std::uint8_t* L = this->Last;
    const unsigned r = item[14] & 7, n = (item[14] >> 3) & 7;
    const unsigned m = kReturnMap[n][r], l = returnLevel(n, r);
    const std::uint16_t intensity = load<std::uint16_t>(item + 12);
    const std::uint16_t sourceId = load<std::uint16_t>(item + 18);
    const unsigned changed = (unsigned(L[14] != item[14]) << 5) |
      (unsigned(this->LastIntensity[m] != intensity) << 4) | (unsigned(L[15] != item[15]) << 3) |
      (unsigned(L[16] != item[16]) << 2) | (unsigned(L[17] != item[17]) << 1) |
      unsigned(load<std::uint16_t>(L + 18) != sourceId);
    enc.encodeSymbol(this->Changed, changed);
    if (changed & 32)
    {
      enc.encodeSymbol(this->BitByte[L[14]], item[14]);
    }
    if (changed & 16)
    {
      this->Intensity.compress(enc, this->LastIntensity[m], intensity, m < 3 ? m : 3);
      this->LastIntensity[m] = intensity;
    }
    if (changed & 8)
    {
      enc.encodeSymbol(this->Classification[L[15]], item[15]);
    }
    if (changed & 4)
    {
      enc.encodeSymbol(this->ScanAngle[(item[14] >> 6) & 1], std::uint8_t(item[16] - L[16]));
    }
    if (changed & 2)
    {
      enc.encodeSymbol(this->UserData[L[17]], item[17]);
    }
    if (changed & 1)
    {
      this->SourceId.compress(enc, load<std::uint16_t>(L + 18), sourceId, 0);
    }
    this->coordinates(&enc, nullptr, item, n, m, l);
    std::memcpy(L, item, 20);
  }

  void decode(Decoder& dec, std::uint8_t* item)
  {
    std::uint8_t* L = this->Last;
    const unsigned changed = dec.decodeSymbol(this->Changed);
    if (changed & 32)
    {
      L[14] = static_cast<std::uint8_t>(dec.decodeSymbol(this->BitByte[L[14]]));
    }
    const unsigned r = L[14] & 7, n = (L[14] >> 3) & 7;
    const unsigned m = kReturnMap[n][r], l = returnLevel(n, r);
    if (changed & 16)
    {
      this->LastIntensity[m] = static_cast<std::uint16_t>(
        this->Intensity.decompress(dec, this->LastIntensity[m], m < 3 ? m : 3));
    }
    store<std::uint16_t>(L + 12, this->LastIntensity[m]);
    if (changed & 8)
    {
      L[15] = static_cast<std::uint8_t>(dec.decodeSymbol(this->Classification[L[15]]));
    }
    if (changed & 4)
    {
      L[16] =
        static_cast<std::uint8_t>(dec.decodeSymbol(this->ScanAngle[(L[14] >> 6) & 1]) + L[16]);
    }
    if (changed & 2)
    {
      L[17] = static_cast<std::uint8_t>(dec.decodeSymbol(this->UserData[L[17]]));
    }
    if (changed & 1)
    {
      store<std::uint16_t>(L + 18,
        static_cast<std::uint16_t>(this->SourceId.decompress(dec, load<std::uint16_t>(L + 18), 0)));
    }
    this->coordinates(nullptr, &dec, L, n, m, l);
    std::memcpy(item, L, 20);
  }

private:
  // x and y: the difference to the last point, predicted by the median of the last five
  // differences of the return context; z: the last height of the return level. Later contexts
  // use the k (bit count) of the earlier correctors: a big jump in x likely means one in y, z.
  // Encoding reads `item` and leaves Last alone; decoding updates Last (passed as `item`).
  void coordinates(
    Encoder* enc, Decoder* dec, const std::uint8_t* item, unsigned n, unsigned m, unsigned l)
  {
    std::uint8_t* L = this->Last;
    const std::uint32_t single = n == 1 ? 1 : 0;
    std::int32_t median = this->XMedian[m].get();
    std::int32_t diff;
    if (enc)
    {
      diff = wrapSub(load<std::int32_t>(item), load<std::int32_t>(this->Last));
      this->Dx.compress(*enc, median, diff, single);
    }
    else
    {
      diff = this->Dx.decompress(*dec, median, single);
      store<std::int32_t>(L, wrapAdd(load<std::int32_t>(L), diff));
    }
    this->XMedian[m].add(diff);

    std::uint32_t k = this->Dx.k();
    median = this->YMedian[m].get();
    const std::uint32_t yContext = single + (k < 20 ? (k & ~1u) : 20);
    if (enc)
    {
      diff = wrapSub(load<std::int32_t>(item + 4), load<std::int32_t>(this->Last + 4));
      this->Dy.compress(*enc, median, diff, yContext);
    }
    else
    {
      diff = this->Dy.decompress(*dec, median, yContext);
      store<std::int32_t>(L + 4, wrapAdd(load<std::int32_t>(L + 4), diff));
    }
    this->YMedian[m].add(diff);

    k = (this->Dx.k() + this->Dy.k()) / 2;
    const std::uint32_t zContext = single + (k < 18 ? (k & ~1u) : 18);
    if (enc)
    {
      const std::int32_t z = load<std::int32_t>(item + 8);
      this->Z.compress(*enc, this->LastHeight[l], z, zContext);
      this->LastHeight[l] = z;
    }
    else
    {
      const std::int32_t z = this->Z.decompress(*dec, this->LastHeight[l], zContext);
      store<std::int32_t>(L + 8, z);
      this->LastHeight[l] = z;
    }
  }

  std::uint8_t Last[20] = {};
  std::uint16_t LastIntensity[16] = {};
  Median5 XMedian[16];
  Median5 YMedian[16];
  std::int32_t LastHeight[8] = {};
  SymbolModel Changed;
  std::array<SymbolModel, 2> ScanAngle;
  ModelsByByte BitByte;
  ModelsByByte Classification;
  ModelsByByte UserData;
  IntegerCoder Intensity;
  IntegerCoder SourceId;
  IntegerCoder Dx;
  IntegerCoder Dy;
  IntegerCoder Z;
};

// ---- GPSTIME11 v2: the double's bits as int64. Up to four sequences of times (interleaved
// flight lines) are tracked; a difference is coded as a multiple of the sequence's last one.
inline constexpr std::uint32_t kMulti = 500;
inline constexpr std::int32_t kMultiMinus = -10;
inline constexpr std::uint32_t kMultiUnchanged = kMulti - kMultiMinus + 1; // 511
inline constexpr std::uint32_t kMultiCodeFull = kMulti - kMultiMinus + 2;  // 512
inline constexpr std::uint32_t kMultiTotal = kMulti - kMultiMinus + 6;     // 516

class GpsTimeCoder
{
public:
  explicit GpsTimeCoder(bool decoding)
    : Multi(kMultiTotal, decoding)
    , ZeroDiff(6, decoding)
    , Ic(32, 9, decoding)
  {
  }

  void first(const std::uint8_t* item) { this->Time[0] = load<std::int64_t>(item); }

  void encode(Encoder& enc, const std::uint8_t* item)
  {
    const std::int64_t t = load<std::int64_t>(item);
    for (;;) // repeats once after switching to another sequence
    {
      const std::int64_t d64 = static_cast<std::int64_t>(
        static_cast<std::uint64_t>(t) - static_cast<std::uint64_t>(this->Time[this->Last]));
      const bool fits = d64 == static_cast<std::int64_t>(static_cast<std::int32_t>(d64));
      const std::int32_t d = static_cast<std::int32_t>(d64);
      std::int32_t& lastDiff = this->Diff[this->Last];
      std::int32_t& extreme = this->Extreme[this->Last];
      if (lastDiff == 0)
      {
        if (t == this->Time[this->Last])
        {
          enc.encodeSymbol(this->ZeroDiff, 0);
          return;
        }
        if (fits)
        {
          enc.encodeSymbol(this->ZeroDiff, 1);
          this->Ic.compress(enc, 0, d, 0);
          lastDiff = d;
          extreme = 0;
          this->Time[this->Last] = t;
          return;
        }
        const int other = this->otherSequence(t);
        if (other > 0)
        {
          enc.encodeSymbol(this->ZeroDiff, std::uint32_t(other + 2));
          this->Last = (this->Last + other) & 3;
          continue;
        }
        enc.encodeSymbol(this->ZeroDiff, 2);
        this->newSequence(enc, t);
        return;
      }
      if (t == this->Time[this->Last])
      {
        enc.encodeSymbol(this->Multi, kMultiUnchanged);
        return;
      }
      if (fits)
      {
        const float f = static_cast<float>(d) / static_cast<float>(lastDiff);
        // rounded to nearest as the format does (+-0.5 then truncation); far values clipped
        // before the conversion, they take the extreme codes anyway
        const std::int32_t multi = f >= 1e6f ? 1000000
          : f <= -1e6f                       ? -1000000
          : f >= 0                           ? static_cast<std::int32_t>(f + 0.5f)
                                             : static_cast<std::int32_t>(f - 0.5f);
        if (multi == 1)
        {
          enc.encodeSymbol(this->Multi, 1);
          this->Ic.compress(enc, lastDiff, d, 1);
          extreme = 0;
        }
        else if (multi > 0)
        {
          if (multi < std::int32_t(kMulti))
          {
            enc.encodeSymbol(this->Multi, std::uint32_t(multi));
            this->Ic.compress(enc, wrapMul(multi, lastDiff), d, multi < 10 ? 2 : 3);
          }
          else
          {
            enc.encodeSymbol(this->Multi, kMulti);
            this->Ic.compress(enc, wrapMul(kMulti, lastDiff), d, 4);
            this->countExtreme(d);
          }
        }
        else if (multi < 0)
        {
          if (multi > kMultiMinus)
          {
            enc.encodeSymbol(this->Multi, std::uint32_t(std::int32_t(kMulti) - multi));
            this->Ic.compress(enc, wrapMul(multi, lastDiff), d, 5);
          }
          else
          {
            enc.encodeSymbol(this->Multi, std::uint32_t(std::int32_t(kMulti) - kMultiMinus));
            this->Ic.compress(enc, wrapMul(kMultiMinus, lastDiff), d, 6);
            this->countExtreme(d);
          }
        }
        else
        {
          enc.encodeSymbol(this->Multi, 0);
          this->Ic.compress(enc, 0, d, 7);
          this->countExtreme(d);
        }
        this->Time[this->Last] = t;
        return;
      }
      const int other = this->otherSequence(t);
      if (other > 0)
      {
        enc.encodeSymbol(this->Multi, kMultiCodeFull + std::uint32_t(other));
        this->Last = (this->Last + other) & 3;
        continue;
      }
      enc.encodeSymbol(this->Multi, kMultiCodeFull);
      this->newSequence(enc, t);
      return;
    }
  }

  void decode(Decoder& dec, std::uint8_t* item)
  {
    for (;;)
    {
      std::int32_t& lastDiff = this->Diff[this->Last];
      if (lastDiff == 0)
      {
        const std::uint32_t s = dec.decodeSymbol(this->ZeroDiff);
        if (s == 1)
        {
          lastDiff = this->Ic.decompress(dec, 0, 0);
          this->Time[this->Last] = wrapAdd64(this->Time[this->Last], lastDiff);
          this->Extreme[this->Last] = 0;
        }
        else if (s == 2)
        {
          this->readNewSequence(dec);
        }
        else if (s > 2)
        {
          this->Last = (this->Last + s - 2) & 3;
          continue;
        }
        break;
      }
      const std::uint32_t s = dec.decodeSymbol(this->Multi);
      if (s == 1)
      {
        this->Time[this->Last] =
          wrapAdd64(this->Time[this->Last], this->Ic.decompress(dec, lastDiff, 1));
        this->Extreme[this->Last] = 0;
      }
      else if (s < kMultiUnchanged)
      {
        std::int32_t d;
        if (s == 0)
        {
          d = this->Ic.decompress(dec, 0, 7);
          this->countExtreme(d);
        }
        else if (s < kMulti)
        {
          d = this->Ic.decompress(dec, wrapMul(std::int32_t(s), lastDiff), s < 10 ? 2 : 3);
        }
        else if (s == kMulti)
        {
          d = this->Ic.decompress(dec, wrapMul(kMulti, lastDiff), 4);
          this->countExtreme(d);
        }
        else
        {
          const std::int32_t multi = std::int32_t(kMulti) - std::int32_t(s);
          if (multi > kMultiMinus)
          {
            d = this->Ic.decompress(dec, wrapMul(multi, lastDiff), 5);
          }
          else
          {
            d = this->Ic.decompress(dec, wrapMul(kMultiMinus, lastDiff), 6);
            this->countExtreme(d);
          }
        }
        this->Time[this->Last] = wrapAdd64(this->Time[this->Last], d);
      }
      else if (s == kMultiCodeFull)
      {
        this->readNewSequence(dec);
      }
      else if (s > kMultiCodeFull)
      {
        this->Last = (this->Last + s - kMultiCodeFull) & 3;
        continue;
      }
      break;
    }
    store<std::int64_t>(item, this->Time[this->Last]);
  }

private:
  static std::int64_t wrapAdd64(std::int64_t a, std::int32_t d)
  {
    return static_cast<std::int64_t>(
      static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(static_cast<std::int64_t>(d)));
  }
  // after more than three extreme multipliers in a row the difference itself is the new base
  void countExtreme(std::int32_t d)
  {
    if (++this->Extreme[this->Last] > 3)
    {
      this->Diff[this->Last] = d;
      this->Extreme[this->Last] = 0;
    }
  }
  // the first of the other three sequences whose last time is within int32 of t, 0 if none
  int otherSequence(std::int64_t t) const
  {
    for (int i = 1; i < 4; ++i)
    {
      const std::int64_t d = static_cast<std::int64_t>(static_cast<std::uint64_t>(t) -
        static_cast<std::uint64_t>(this->Time[(this->Last + i) & 3]));
      if (d == static_cast<std::int64_t>(static_cast<std::int32_t>(d)))
      {
        return i;
      }
    }
    return 0;
  }
  void newSequence(Encoder& enc, std::int64_t t)
  {
    this->Ic.compress(enc, static_cast<std::int32_t>(this->Time[this->Last] >> 32),
      static_cast<std::int32_t>(t >> 32), 8);
    enc.writeInt(static_cast<std::uint32_t>(t));
    this->Next = (this->Next + 1) & 3;
    this->Last = this->Next;
    this->Diff[this->Last] = 0;
    this->Extreme[this->Last] = 0;
    this->Time[this->Last] = t;
  }
  void readNewSequence(Decoder& dec)
  {
    this->Next = (this->Next + 1) & 3;
    const std::int32_t high =
      this->Ic.decompress(dec, static_cast<std::int32_t>(this->Time[this->Last] >> 32), 8);
    const std::uint64_t low = dec.readInt();
    this->Time[this->Next] = static_cast<std::int64_t>(
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(high)) << 32) | low);
    this->Last = this->Next;
    this->Diff[this->Last] = 0;
    this->Extreme[this->Last] = 0;
  }

  unsigned Last = 0;
  unsigned Next = 0;
  std::int64_t Time[4] = { 0, 0, 0, 0 };
  std::int32_t Diff[4] = { 0, 0, 0, 0 };
  std::int32_t Extreme[4] = { 0, 0, 0, 0 };
  SymbolModel Multi;
  SymbolModel ZeroDiff;
  IntegerCoder Ic;
};

// ---- RGB12 v2: which bytes changed, red's change predicts green's and blue's.
class RgbCoder
{
public:
  explicit RgbCoder(bool decoding)
    : Used(128, decoding)
    , Diff{ { SymbolModel(256, decoding), SymbolModel(256, decoding), SymbolModel(256, decoding),
        SymbolModel(256, decoding), SymbolModel(256, decoding), SymbolModel(256, decoding) } }
  {
  }

  void first(const std::uint8_t* item)
  {
    for (int c = 0; c < 3; ++c)
    {
      this->Last[c] = load<std::uint16_t>(item + 2 * c);
    }
  }

  void encode(Encoder& enc, const std::uint8_t* item)
  {
    encodeRgb(enc, this->Used, this->Diff.data(), this->Last, item);
  }

  void decode(Decoder& dec, std::uint8_t* item)
  {
    decodeRgb(dec, this->Used, this->Diff.data(), this->Last);
    std::memcpy(item, this->Last, 6);
  }

private:
  std::uint16_t Last[3] = { 0, 0, 0 };
  SymbolModel Used;
  std::array<SymbolModel, 6> Diff;
};

// ---- BYTE v2: every extra byte as its difference to the previous record's.
class BytesCoder
{
public:
  BytesCoder(std::size_t n, bool decoding)
    : Last(n, 0)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      this->Models.emplace_back(256, decoding);
    }
  }
  void first(const std::uint8_t* item) { std::memcpy(this->Last.data(), item, this->Last.size()); }
  void encode(Encoder& enc, const std::uint8_t* item)
  {
    for (std::size_t i = 0; i < this->Last.size(); ++i)
    {
      enc.encodeSymbol(this->Models[i], std::uint8_t(item[i] - this->Last[i]));
      this->Last[i] = item[i];
    }
  }
  void decode(Decoder& dec, std::uint8_t* item)
  {
    for (std::size_t i = 0; i < this->Last.size(); ++i)
    {
      this->Last[i] = std::uint8_t(this->Last[i] + dec.decodeSymbol(this->Models[i]));
      item[i] = this->Last[i];
    }
  }

private:
  std::vector<std::uint8_t> Last;
  std::vector<SymbolModel> Models;
};

} // namespace items10
} // namespace laz
} // namespace las
} // namespace um
