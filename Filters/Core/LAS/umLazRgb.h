// The colour coding of the LAZ items RGB12 (version 2, point formats 2-3) and RGB14/RGBNIR14
// (version 3, formats 7-8), which the specification defines alike: a 7-bit symbol says which of
// the six bytes changed against the last colour (bit 6: the colour is not grey); red's changed
// bytes are coded as differences, green's and blue's as corrections to the last value moved by
// red's difference (blue: by the mean of red's and green's). One implementation, so that the
// pointwise coder (umLazItems10.h) and the layered one (umLaz14*.cxx) cannot drift apart.
// Internal to um_las.
#pragma once

#include "umLazCoder.h"

#include <cstdint>

namespace um
{
namespace las
{
namespace laz
{
inline int clamp8(int v)
{
  return v <= 0 ? 0 : v >= 255 ? 255 : v;
}

/// Codes the colour at `item` (uint16 r, g, b) against `last`, then makes it the last.
///
/// @param[in] e     the colour's stream
/// @param[in] used  the model of the change symbol (128 symbols)
/// @param[in] diff  the six byte models (256 symbols each)
/// @param[in,out] last  the previous colour
/// @return the change symbol (0: the colour is the last one, and grey)
inline std::uint32_t encodeRgb(
  Encoder& e, SymbolModel& used, SymbolModel* diff, std::uint16_t last[3], const std::uint8_t* item)
{
  const int r = load<std::uint16_t>(item), g = load<std::uint16_t>(item + 2),
            b = load<std::uint16_t>(item + 4);
  const int lr = last[0], lg = last[1], lb = last[2];
  std::uint32_t sym = std::uint32_t((lr & 0xFF) != (r & 0xFF)) |
    (std::uint32_t((lr & 0xFF00) != (r & 0xFF00)) << 1) |
    (std::uint32_t((lg & 0xFF) != (g & 0xFF)) << 2) |
    (std::uint32_t((lg & 0xFF00) != (g & 0xFF00)) << 3) |
    (std::uint32_t((lb & 0xFF) != (b & 0xFF)) << 4) |
    (std::uint32_t((lb & 0xFF00) != (b & 0xFF00)) << 5);
  const bool grey = (r & 0xFF) == (g & 0xFF) && (r & 0xFF) == (b & 0xFF) &&
    (r & 0xFF00) == (g & 0xFF00) && (r & 0xFF00) == (b & 0xFF00);
  sym |= std::uint32_t(!grey) << 6;
  e.encodeSymbol(used, sym);
  // Differences and corrections lie in [-255, 255]: as a byte, they wrap as the decoder adds.
  int dl = 0, dh = 0;
  if (sym & 1)
  {
    dl = (r & 0xFF) - (lr & 0xFF);
    e.encodeSymbol(diff[0], std::uint8_t(dl));
  }
  if (sym & 2)
  {
    dh = (r >> 8) - (lr >> 8);
    e.encodeSymbol(diff[1], std::uint8_t(dh));
  }
  if (sym & 64)
  {
    if (sym & 4)
    {
      e.encodeSymbol(diff[2], std::uint8_t((g & 0xFF) - clamp8(dl + (lg & 0xFF))));
    }
    if (sym & 16)
    {
      dl = (dl + (g & 0xFF) - (lg & 0xFF)) / 2;
      e.encodeSymbol(diff[4], std::uint8_t((b & 0xFF) - clamp8(dl + (lb & 0xFF))));
    }
    if (sym & 8)
    {
      e.encodeSymbol(diff[3], std::uint8_t((g >> 8) - clamp8(dh + (lg >> 8))));
    }
    if (sym & 32)
    {
      dh = (dh + (g >> 8) - (lg >> 8)) / 2;
      e.encodeSymbol(diff[5], std::uint8_t((b >> 8) - clamp8(dh + (lb >> 8))));
    }
  }
  last[0] = std::uint16_t(r);
  last[1] = std::uint16_t(g);
  last[2] = std::uint16_t(b);
  return sym;
}

/// Decodes a colour coded by encodeRgb() into `last` (the models as there).
inline void decodeRgb(Decoder& d, SymbolModel& used, SymbolModel* diff, std::uint16_t last[3])
{
  const int lr = last[0], lg = last[1], lb = last[2];
  const std::uint32_t sym = d.decodeSymbol(used);
  int r = (sym & 1) ? std::uint8_t(d.decodeSymbol(diff[0]) + (lr & 0xFF)) : (lr & 0xFF);
  r |= (sym & 2) ? std::uint8_t(d.decodeSymbol(diff[1]) + (lr >> 8)) << 8 : (lr & 0xFF00);
  int g, b;
  if (sym & 64)
  {
    int dl = (r & 0xFF) - (lr & 0xFF);
    g = (sym & 4) ? std::uint8_t(d.decodeSymbol(diff[2]) + clamp8(dl + (lg & 0xFF))) : (lg & 0xFF);
    if (sym & 16)
    {
      const std::uint32_t corr = d.decodeSymbol(diff[4]);
      dl = (dl + (g & 0xFF) - (lg & 0xFF)) / 2;
      b = std::uint8_t(corr + clamp8(dl + (lb & 0xFF)));
    }
    else
    {
      b = lb & 0xFF;
    }
    int dh = (r >> 8) - (lr >> 8);
    g |= (sym & 8) ? std::uint8_t(d.decodeSymbol(diff[3]) + clamp8(dh + (lg >> 8))) << 8
                   : (lg & 0xFF00);
    if (sym & 32)
    {
      const std::uint32_t corr = d.decodeSymbol(diff[5]);
      dh = (dh + (g >> 8) - (lg >> 8)) / 2;
      b |= std::uint8_t(corr + clamp8(dh + (lb >> 8))) << 8;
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
  last[0] = std::uint16_t(r);
  last[1] = std::uint16_t(g);
  last[2] = std::uint16_t(b);
}
} // namespace laz
} // namespace las
} // namespace um
