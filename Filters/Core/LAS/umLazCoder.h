// The entropy coder of LAZ (LASzip): a 32-bit range coder with adaptive bit and symbol models
// (after Said's FastAC, as the LAZ specification and Isenburg's LASzip paper describe it), and
// the "integer compressor" that codes a value as a corrector to a prediction: first the number k
// of significant bits of the corrector under a context, then the corrector within its k-bit
// interval (the top 8 bits modelled, the rest raw).
//
// Every constant, update rule and rounding below is part of the file format: a LAZ file decodes
// only if the models adapt exactly as the encoder's did.
//
// The decoder never reads outside its buffer (past the end it reads zeros and counts them in
// overrun()); corrupt input gives wrong values, never a crash or an endless loop.
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

namespace um
{
namespace las
{
namespace laz
{
constexpr std::uint32_t kMinLength = 0x01000000u; // renormalise below this interval length
constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;
constexpr std::uint32_t kBitShift = 13; // bit model probabilities have 13 bits
constexpr std::uint32_t kBitMaxCount = 1u << kBitShift;
constexpr std::uint32_t kSymShift = 15; // symbol model distributions have 15 bits
constexpr std::uint32_t kSymMaxCount = 1u << kSymShift;

/// Little-endian field access and the wrap-around int32 arithmetic the format's predictions use.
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

// The running median of the last five values, updated the way the format defines it (an
// insertion that alternately drops the largest and the smallest value).
class Median5
{
public:
  std::int32_t get() const { return this->V[2]; }
  void add(std::int32_t v)
  {
    std::int32_t* a = this->V;
    if (this->High)
    {
      if (v < a[2])
      {
        a[4] = a[3];
        a[3] = a[2];
        if (v < a[0])
        {
          a[2] = a[1];
          a[1] = a[0];
          a[0] = v;
        }
        else if (v < a[1])
        {
          a[2] = a[1];
          a[1] = v;
        }
        else
        {
          a[2] = v;
        }
      }
      else
      {
        if (v < a[3])
        {
          a[4] = a[3];
          a[3] = v;
        }
        else
        {
          a[4] = v;
        }
        this->High = false;
      }
    }
    else
    {
      if (a[2] < v)
      {
        a[0] = a[1];
        a[1] = a[2];
        if (a[4] < v)
        {
          a[2] = a[3];
          a[3] = a[4];
          a[4] = v;
        }
        else if (a[3] < v)
        {
          a[2] = a[3];
          a[3] = v;
        }
        else
        {
          a[2] = v;
        }
      }
      else
      {
        if (a[1] < v)
        {
          a[0] = a[1];
          a[1] = v;
        }
        else
        {
          a[0] = v;
        }
        this->High = true;
      }
    }
  }

private:
  std::int32_t V[5] = { 0, 0, 0, 0, 0 };
  bool High = true;
};

/// Adaptive binary model: starts at p(0) = 1/2, re-estimated after 4, 5, 6, ... up to every 64
/// bits.
struct BitModel
{
  std::uint32_t updateCycle = 4;
  std::uint32_t untilUpdate = 4;
  std::uint32_t prob0 = 1u << (kBitShift - 1);
  std::uint32_t count0 = 1;
  std::uint32_t count = 2;

  void update()
  {
    if ((count += updateCycle) > kBitMaxCount)
    {
      count = (count + 1) >> 1;
      count0 = (count0 + 1) >> 1;
      if (count0 == count)
      {
        ++count;
      }
    }
    const std::uint32_t scale = 0x80000000u / count;
    prob0 = (count0 * scale) >> (31 - kBitShift);
    updateCycle = (5 * updateCycle) >> 2;
    if (updateCycle > 64)
    {
      updateCycle = 64;
    }
    untilUpdate = updateCycle;
  }
};

/// Adaptive model of `symbols` (2..2048) symbols. A decoding model of more than 16 symbols keeps
/// a lookup table that narrows the search for the decoded symbol (speed only, same results).
class SymbolModel
{
public:
  SymbolModel(std::uint32_t symbols, bool decoding)
    : Symbols(symbols)
    , Last(symbols - 1)
    , Distribution(symbols)
    , Counts(symbols, 1)
  {
    if (decoding && symbols > 16)
    {
      std::uint32_t bits = 3;
      while (symbols > (1u << (bits + 2)))
      {
        ++bits;
      }
      this->TableSize = 1u << bits;
      this->TableShift = kSymShift - bits;
      this->Table.assign(this->TableSize + 2, 0);
    }
    this->UpdateCycle = symbols;
    this->update();
    this->UntilUpdate = this->UpdateCycle = (symbols + 6) >> 1;
  }

  void update()
  {
    if ((this->Total += this->UpdateCycle) > kSymMaxCount)
    {
      this->Total = 0;
      for (std::uint32_t& c : this->Counts)
      {
        this->Total += (c = (c + 1) >> 1);
      }
    }
    const std::uint32_t scale = 0x80000000u / this->Total;
    std::uint32_t sum = 0;
    if (this->TableSize == 0)
    {
      for (std::uint32_t k = 0; k < this->Symbols; ++k)
      {
        this->Distribution[k] = (scale * sum) >> (31 - kSymShift);
        sum += this->Counts[k];
      }
    }
    else
    {
      std::uint32_t s = 0;
      for (std::uint32_t k = 0; k < this->Symbols; ++k)
      {
        this->Distribution[k] = (scale * sum) >> (31 - kSymShift);
        sum += this->Counts[k];
        const std::uint32_t w = this->Distribution[k] >> this->TableShift;
        while (s < w)
        {
          this->Table[++s] = k - 1;
        }
      }
      this->Table[0] = 0;
      while (s <= this->TableSize)
      {
        this->Table[++s] = this->Symbols - 1;
      }
    }
    this->UpdateCycle = (5 * this->UpdateCycle) >> 2;
    const std::uint32_t maxCycle = (this->Symbols + 6) << 3;
    if (this->UpdateCycle > maxCycle)
    {
      this->UpdateCycle = maxCycle;
    }
    this->UntilUpdate = this->UpdateCycle;
  }

  void counted(std::uint32_t sym)
  {
    ++this->Counts[sym];
    if (--this->UntilUpdate == 0)
    {
      this->update();
    }
  }

  std::uint32_t Symbols;
  std::uint32_t Last;
  std::vector<std::uint32_t> Distribution;
  std::vector<std::uint32_t> Counts;
  std::vector<std::uint32_t> Table;
  std::uint32_t TableSize = 0;
  std::uint32_t TableShift = 0;
  std::uint32_t Total = 0;
  std::uint32_t UpdateCycle = 0;
  std::uint32_t UntilUpdate = 0;
};

/// Range encoder appending to a byte vector.
class Encoder
{
public:
  explicit Encoder(std::vector<std::uint8_t>& out)
    : Out(out)
  {
  }

  void encodeBit(BitModel& m, std::uint32_t bit)
  {
    const std::uint32_t x = m.prob0 * (this->Length >> kBitShift);
    if (bit == 0)
    {
      this->Length = x;
      ++m.count0;
    }
    else
    {
      const std::uint32_t before = this->Base;
      this->Base += x;
      this->Length -= x;
      if (before > this->Base)
      {
        this->carry();
      }
    }
    if (this->Length < kMinLength)
    {
      this->renormalise();
    }
    if (--m.untilUpdate == 0)
    {
      m.update();
    }
  }

  void encodeSymbol(SymbolModel& m, std::uint32_t sym)
  {
    const std::uint32_t before = this->Base;
    if (sym == m.Last)
    {
      const std::uint32_t x = m.Distribution[sym] * (this->Length >> kSymShift);
      this->Base += x;
      this->Length -= x;
    }
    else
    {
      this->Length >>= kSymShift;
      const std::uint32_t x = m.Distribution[sym] * this->Length;
      this->Base += x;
      this->Length = m.Distribution[sym + 1] * this->Length - x;
    }
    if (before > this->Base)
    {
      this->carry();
    }
    if (this->Length < kMinLength)
    {
      this->renormalise();
    }
    m.counted(sym);
  }

  /// `bits` (1..32) raw bits.
  void writeBits(std::uint32_t bits, std::uint32_t sym)
  {
    if (bits > 19)
    {
      this->writeShort(sym & 0xFFFFu);
      sym >>= 16;
      bits -= 16;
    }
    const std::uint32_t before = this->Base;
    this->Base += sym * (this->Length >>= bits);
    if (before > this->Base)
    {
      this->carry();
    }
    if (this->Length < kMinLength)
    {
      this->renormalise();
    }
  }

  void writeShort(std::uint32_t sym)
  {
    const std::uint32_t before = this->Base;
    this->Base += sym * (this->Length >>= 16);
    if (before > this->Base)
    {
      this->carry();
    }
    if (this->Length < kMinLength)
    {
      this->renormalise();
    }
  }

  void writeInt(std::uint32_t sym)
  {
    this->writeShort(sym & 0xFFFFu);
    this->writeShort(sym >> 16);
  }

  /// Flushes the interval and the zero bytes the decoder reads ahead.
  void done()
  {
    const std::uint32_t before = this->Base;
    bool anotherByte = true;
    if (this->Length > 2 * kMinLength)
    {
      this->Base += kMinLength;
      this->Length = kMinLength >> 1;
    }
    else
    {
      this->Base += kMinLength >> 1;
      this->Length = kMinLength >> 9;
      anotherByte = false;
    }
    if (before > this->Base)
    {
      this->carry();
    }
    this->renormalise();
    this->Out.push_back(0);
    this->Out.push_back(0);
    if (anotherByte)
    {
      this->Out.push_back(0);
    }
  }

private:
  void carry()
  {
    // The output of this encoder starts at Start: a carry never runs past its first byte.
    std::size_t i = this->Out.size();
    while (i > this->Start && this->Out[i - 1] == 0xFF)
    {
      this->Out[--i] = 0;
    }
    if (i > this->Start)
    {
      ++this->Out[i - 1];
    }
  }
  void renormalise()
  {
    do
    {
      this->Out.push_back(static_cast<std::uint8_t>(this->Base >> 24));
      this->Base <<= 8;
    } while ((this->Length <<= 8) < kMinLength);
  }

  std::vector<std::uint8_t>& Out;
  std::size_t Start = Out.size();
  std::uint32_t Base = 0;
  std::uint32_t Length = kMaxLength;
};

/// Range decoder over a byte range.
class Decoder
{
public:
  /// Starts decoding at `p` (reads 4 bytes).
  Decoder(const std::uint8_t* p, const std::uint8_t* end)
    : P(p)
    , End(end)
  {
    for (int i = 0; i < 4; ++i)
    {
      this->Value = (this->Value << 8) | this->byte();
    }
  }

  std::uint32_t decodeBit(BitModel& m)
  {
    const std::uint32_t x = m.prob0 * (this->Length >> kBitShift);
    std::uint32_t bit;
    if (this->Value < x)
    {
      bit = 0;
      this->Length = x;
      ++m.count0;
    }
    else
    {
      bit = 1;
      this->Value -= x;
      this->Length -= x;
    }
    if (this->Length < kMinLength)
    {
      this->renormalise();
    }
    if (--m.untilUpdate == 0)
    {
      m.update();
    }
    return bit;
  }

  std::uint32_t decodeSymbol(SymbolModel& m)
  {
    std::uint32_t sym, x, y = this->Length;
    const std::uint32_t* d = m.Distribution.data();
    if (m.TableSize)
    {
      this->Length >>= kSymShift;
      const std::uint32_t dv = this->Value / this->Length;
      std::uint32_t t = dv >> m.TableShift;
      if (t > m.TableSize) // only for corrupt input
      {
        t = m.TableSize;
      }
      sym = m.Table[t];
      std::uint32_t n = m.Table[t + 1] + 1;
      while (n > sym + 1)
      {
        const std::uint32_t k = (sym + n) >> 1;
        if (d[k] > dv)
        {
          n = k;
        }
        else
        {
          sym = k;
        }
      }
      x = d[sym] * this->Length;
      if (sym != m.Last)
      {
        y = d[sym + 1] * this->Length;
      }
    }
    else
    {
      x = sym = 0;
      this->Length >>= kSymShift;
      std::uint32_t n = m.Symbols;
      std::uint32_t k = n >> 1;
      do
      {
        const std::uint32_t z = this->Length * d[k];
        if (z > this->Value)
        {
          n = k;
          y = z;
        }
        else
        {
          sym = k;
          x = z;
        }
      } while ((k = (sym + n) >> 1) != sym);
    }
    this->Value -= x;
    this->Length = y - x;
    if (this->Length < kMinLength)
    {
      this->renormalise();
    }
    m.counted(sym);
    return sym;
  }

  std::uint32_t readBits(std::uint32_t bits)
  {
    if (bits > 19)
    {
      const std::uint32_t low = this->readShort();
      return (this->readBits(bits - 16) << 16) | low;
    }
    const std::uint32_t sym = this->Value / (this->Length >>= bits);
    this->Value -= this->Length * sym;
    if (this->Length < kMinLength)
    {
      this->renormalise();
    }
    return sym;
  }

  std::uint32_t readShort()
  {
    const std::uint32_t sym = this->Value / (this->Length >>= 16);
    this->Value -= this->Length * sym;
    if (this->Length < kMinLength)
    {
      this->renormalise();
    }
    return sym & 0xFFFFu;
  }

  std::uint32_t readInt()
  {
    const std::uint32_t low = this->readShort();
    return (this->readShort() << 16) | low;
  }

  /// Bytes asked for past the end of the buffer (a valid stream needs none).
  std::size_t overrun() const { return this->Overrun; }

private:
  std::uint32_t byte()
  {
    if (this->P < this->End)
    {
      return *this->P++;
    }
    ++this->Overrun;
    return 0;
  }
  void renormalise()
  {
    do
    {
      this->Value = (this->Value << 8) | this->byte();
    } while ((this->Length <<= 8) < kMinLength);
  }

  const std::uint8_t* P;
  const std::uint8_t* End;
  std::uint32_t Value = 0;
  std::uint32_t Length = kMaxLength;
  std::size_t Overrun = 0;
};

/// Codes integers as correctors to a prediction, under one of `contexts` contexts; `bits` is the
/// width of the values (32: full int32 with wrap-around; below: values in [0, 2^bits)).
class IntegerCoder
{
public:
  IntegerCoder(std::uint32_t bits, std::uint32_t contexts, bool decoding)
  {
    if (bits > 0 && bits < 32)
    {
      this->CorrBits = bits;
      this->CorrRange = 1u << bits;
      this->CorrMin = -static_cast<std::int32_t>(this->CorrRange / 2);
      this->CorrMax = static_cast<std::int32_t>(this->CorrMin + this->CorrRange - 1);
    }
    else
    {
      this->CorrBits = 32;
      this->CorrRange = 0;
      this->CorrMin = INT32_MIN;
      this->CorrMax = INT32_MAX;
    }
    for (std::uint32_t i = 0; i < contexts; ++i)
    {
      this->KModels.emplace_back(this->CorrBits + 1, decoding);
    }
    for (std::uint32_t i = 1; i <= this->CorrBits; ++i)
    {
      this->Correctors.emplace_back(i <= kBitsHigh ? 1u << i : 1u << kBitsHigh, decoding);
    }
  }

  /// The k of the last coded corrector (its number of significant bits): a context for others.
  std::uint32_t k() const { return this->K; }

  void compress(Encoder& enc, std::int32_t pred, std::int32_t real, std::uint32_t context)
  {
    std::int32_t corr = static_cast<std::int32_t>(
      static_cast<std::uint32_t>(real) - static_cast<std::uint32_t>(pred));
    if (corr < this->CorrMin)
    {
      corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr) + this->CorrRange);
    }
    else if (corr > this->CorrMax)
    {
      corr = static_cast<std::int32_t>(static_cast<std::uint32_t>(corr) - this->CorrRange);
    }
    // k: the smallest with c in [-(2^k - 1), 2^k]
    std::uint32_t c1 =
      corr <= 0 ? 0u - static_cast<std::uint32_t>(corr) : static_cast<std::uint32_t>(corr) - 1u;
    std::uint32_t k = 0;
    while (c1)
    {
      c1 >>= 1;
      ++k;
    }
    this->K = k;
    enc.encodeSymbol(this->KModels[context], k);
    if (k == 0)
    {
      enc.encodeBit(this->Corrector0, static_cast<std::uint32_t>(corr));
      return;
    }
    if (k == 32) // INT32_MIN: k says it all
    {
      return;
    }
    // into [0, 2^k - 1]
    std::uint32_t c = corr < 0 ? static_cast<std::uint32_t>(corr) + ((1u << k) - 1u)
                               : static_cast<std::uint32_t>(corr) - 1u;
    if (k <= kBitsHigh)
    {
      enc.encodeSymbol(this->Correctors[k - 1], c);
    }
    else
    {
      const std::uint32_t low = k - kBitsHigh;
      enc.encodeSymbol(this->Correctors[k - 1], c >> low);
      enc.writeBits(low, c & ((1u << low) - 1u));
    }
  }

  std::int32_t decompress(Decoder& dec, std::int32_t pred, std::uint32_t context)
  {
    const std::uint32_t k = dec.decodeSymbol(this->KModels[context]);
    this->K = k;
    std::uint32_t c;
    if (k == 0)
    {
      c = dec.decodeBit(this->Corrector0);
    }
    else if (k < 32)
    {
      if (k <= kBitsHigh)
      {
        c = dec.decodeSymbol(this->Correctors[k - 1]);
      }
      else
      {
        const std::uint32_t low = k - kBitsHigh;
        c = dec.decodeSymbol(this->Correctors[k - 1]) << low;
        c |= dec.readBits(low);
      }
      c = c >= (1u << (k - 1)) ? c + 1u : c - ((1u << k) - 1u);
    }
    else
    {
      c = static_cast<std::uint32_t>(this->CorrMin);
    }
    std::int32_t real = static_cast<std::int32_t>(static_cast<std::uint32_t>(pred) + c);
    if (real < 0)
    {
      real = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) + this->CorrRange);
    }
    else if (static_cast<std::uint32_t>(real) >= this->CorrRange && this->CorrRange != 0)
    {
      real = static_cast<std::int32_t>(static_cast<std::uint32_t>(real) - this->CorrRange);
    }
    return real;
  }

private:
  static constexpr std::uint32_t kBitsHigh = 8;
  std::uint32_t CorrBits;
  std::uint32_t CorrRange;
  std::int32_t CorrMin;
  std::int32_t CorrMax;
  std::uint32_t K = 0;
  std::vector<SymbolModel> KModels;
  BitModel Corrector0;
  std::vector<SymbolModel> Correctors;
};
} // namespace laz
} // namespace las
} // namespace um
