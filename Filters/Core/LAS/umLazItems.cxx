// LAZ chunks of point formats 0-3 (LASzip "pointwise chunked": the item coders of
// umLazItems10.h in one range-coded stream) and 6-8 (the layered coder of umLaz14.h); the item
// lists both accept.
#include "umLazItems.h"

#include "umLaz14.h"
#include "umLazItems10.h"

#include <array>
#include <cmath>
#include <cstring>

namespace um
{
namespace las
{
namespace laz
{
namespace
{
using namespace items10;

// The coders of one record, fixed to formats 0-3 (+ extra bytes): no virtual calls per item.
struct RecordCoder
{
  RecordCoder(const std::vector<Item>& items, bool decoding)
  {
    std::size_t at = 0;
    for (const Item& it : items)
    {
      switch (it.type)
      {
        case Item::Point10:
          this->Point.reset(new Point10Coder(decoding));
          this->PointAt = at;
          break;
        case Item::GpsTime11:
          this->Gps.reset(new GpsTimeCoder(decoding));
          this->GpsAt = at;
          break;
        case Item::Rgb12:
          this->Rgb.reset(new RgbCoder(decoding));
          this->RgbAt = at;
          break;
        default: // Byte
          this->Bytes.reset(new BytesCoder(it.size, decoding));
          this->BytesAt = at;
          break;
      }
      if (this->Count < 4)
      {
        const int which = it.type == Item::Point10 ? 0
          : it.type == Item::GpsTime11             ? 1
          : it.type == Item::Rgb12                 ? 2
                                                   : 3;
        this->Slots[this->Count++] = { at, which };
      }
      at += it.size;
    }
    this->Size = at;
  }

  void first(const std::uint8_t* rec)
  {
    this->Point->first(rec + this->PointAt);
    if (this->Gps)
    {
      this->Gps->first(rec + this->GpsAt);
    }
    if (this->Rgb)
    {
      this->Rgb->first(rec + this->RgbAt);
    }
    if (this->Bytes)
    {
      this->Bytes->first(rec + this->BytesAt);
    }
  }

  // Items are coded in the order of the item list, which is the record's byte order.
  template <class Coder, class Rec>
  void each(Coder& c, Rec rec)
  {
    for (int i = 0; i < this->Count; ++i)
    {
      Rec p = rec + this->Slots[i].at;
      switch (this->Slots[i].which)
      {
        case 0:
          code(*this->Point, c, p);
          break;
        case 1:
          code(*this->Gps, c, p);
          break;
        case 2:
          code(*this->Rgb, c, p);
          break;
        default:
          code(*this->Bytes, c, p);
          break;
      }
    }
  }
  // The item's encoder or decoder side, by the coder's type.
  template <class ItemCoder>
  static void code(ItemCoder& item, Encoder& e, const std::uint8_t* p)
  {
    item.encode(e, p);
  }
  template <class ItemCoder>
  static void code(ItemCoder& item, Decoder& d, std::uint8_t* p)
  {
    item.decode(d, p);
  }

  std::unique_ptr<Point10Coder> Point;
  std::unique_ptr<GpsTimeCoder> Gps;
  std::unique_ptr<RgbCoder> Rgb;
  std::unique_ptr<BytesCoder> Bytes;
  std::size_t PointAt = 0, GpsAt = 0, RgbAt = 0, BytesAt = 0;
  std::size_t Size = 0;
  struct Slot
  {
    std::size_t at;
    int which;
  };
  Slot Slots[4] = {};
  int Count = 0;
};
} // namespace

std::vector<Item> itemsOfFormat(int f, int extraBytes)
{
  std::vector<Item> items;
  if (f >= 6)
  {
    items.push_back({ Item::Point14, 30, 3 });
    if (f == 7)
    {
      items.push_back({ Item::Rgb14, 6, 3 });
    }
    if (f == 8)
    {
      items.push_back({ Item::RgbNir14, 8, 3 });
    }
    if (extraBytes > 0)
    {
      items.push_back({ Item::Byte14, std::uint16_t(extraBytes), 3 });
    }
    return items;
  }
  items.push_back({ Item::Point10, 20, 2 });
  if (f == 1 || f == 3)
  {
    items.push_back({ Item::GpsTime11, 8, 2 });
  }
  if (f == 2 || f == 3)
  {
    items.push_back({ Item::Rgb12, 6, 2 });
  }
  if (extraBytes > 0)
  {
    items.push_back({ Item::Byte, std::uint16_t(extraBytes), 2 });
  }
  return items;
}

std::string unsupportedItems(const std::vector<Item>& items)
{
  if (!items.empty() && items[0].type == Item::Point14)
  {
    if (items[0].size != 30 || (items[0].version != 3 && items[0].version != 4))
    {
      return "item POINT14 version " + std::to_string(items[0].version) +
        " (versions 3 and 4 are decoded)";
    }
    // POINT14 [RGB14 | RGBNIR14] [BYTE14], all version 3
    std::size_t k = 1;
    if (k < items.size() && (items[k].type == Item::Rgb14 || items[k].type == Item::RgbNir14))
    {
      const Item& c = items[k];
      if ((c.version != 3 && c.version != 4) || c.size != (c.type == Item::Rgb14 ? 6 : 8))
      {
        return "item " + std::string(c.type == Item::Rgb14 ? "RGB14" : "RGBNIR14") + " version " +
          std::to_string(c.version) + " (versions 3 and 4 are decoded)";
      }
      ++k;
    }
    if (k < items.size() && items[k].type == Item::Byte14)
    {
      if ((items[k].version != 3 && items[k].version != 4) || items[k].size == 0)
      {
        return "item BYTE14 version " + std::to_string(items[k].version) +
          " (versions 3 and 4 are decoded)";
      }
      ++k;
    }
    if (k != items.size())
    {
      return "item " + std::to_string(items[k].type) +
        " in a layered LAS 1.4 file (waveforms are not implemented)";
    }
    return std::string();
  }
  int points = 0, gps = 0, rgb = 0, bytes = 0;
  for (const Item& it : items)
  {
    const std::string v = " version " + std::to_string(it.version);
    switch (it.type)
    {
      case Item::Point10:
        if (it.size != 20 || it.version != 2)
        {
          return "item POINT10" + v + " of " + std::to_string(it.size) +
            " bytes (only version 2, written by LASzip 2.0 and later, is decoded)";
        }
        ++points;
        break;
      case Item::GpsTime11:
        if (it.size != 8 || it.version != 2)
        {
          return "item GPSTIME11" + v + " (only version 2 is decoded)";
        }
        ++gps;
        break;
      case Item::Rgb12:
        if (it.size != 6 || it.version != 2)
        {
          return "item RGB12" + v + " (only version 2 is decoded)";
        }
        ++rgb;
        break;
      case Item::Byte:
        if (it.version != 2 || it.size == 0)
        {
          return "item BYTE" + v + " (only version 2 is decoded)";
        }
        ++bytes;
        break;
      case Item::Point14:
      case Item::Rgb14:
      case Item::RgbNir14:
      case Item::Byte14:
        return "LAS 1.4 items (POINT14, RGB14, BYTE14) mixed with others";
      case Item::Wavepacket13:
      case Item::Wavepacket14:
        return "waveform packets (point formats 4, 5, 9, 10), which are not implemented";
      default:
        return "unknown item type " + std::to_string(it.type);
    }
  }
  if (points != 1 || gps > 1 || rgb > 1 || bytes > 1)
  {
    return "an item list that is not one of point formats 0-3";
  }
  return std::string();
}

namespace
{
// Formats 0-3: the first record raw, then one range-coded stream of every item.
struct PointwiseDecoder final : ChunkDecoder::Backend
{
  PointwiseDecoder(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size)
    : Coder(items, true)
    , Data(data)
    , Size(size)
  {
  }

  void next(std::uint8_t* record) override
  {
    if (!this->Dec)
    {
      // The first record is raw, the range-coded stream follows it.
      const std::size_t n = this->Coder.Size;
      if (this->Size >= n)
      {
        std::memcpy(record, this->Data, n);
      }
      else
      {
        std::memset(record, 0, n);
        std::memcpy(record, this->Data, this->Size);
        this->RawOverrun = n - this->Size;
      }
      this->Coder.first(record);
      const std::size_t start = std::min(n, this->Size);
      this->Dec.reset(new Decoder(this->Data + start, this->Data + this->Size));
      return;
    }
    this->Coder.each(*this->Dec, record);
  }

  std::size_t overrun() const override
  {
    return this->RawOverrun + (this->Dec ? this->Dec->overrun() : 0);
  }

  RecordCoder Coder;
  const std::uint8_t* Data;
  std::size_t Size;
  std::unique_ptr<Decoder> Dec;
  std::size_t RawOverrun = 0;
};

struct PointwiseEncoder final : ChunkEncoder::Backend
{
  explicit PointwiseEncoder(const std::vector<Item>& items)
    : Items(items)
  {
  }

  void add(const std::uint8_t* record) override
  {
    if (!this->Coder)
    {
      this->Coder.reset(new RecordCoder(this->Items, false));
      this->Raw.assign(record, record + this->Coder->Size);
      this->Coder->first(record);
      this->Coded.clear();
      this->Enc.reset(new Encoder(this->Coded));
      return;
    }
    this->Coder->each(*this->Enc, record);
  }

  void finish(std::vector<std::uint8_t>& out) override
  {
    if (!this->Coder)
    {
      return;
    }
    this->Enc->done();
    out.insert(out.end(), this->Raw.begin(), this->Raw.end());
    out.insert(out.end(), this->Coded.begin(), this->Coded.end());
    this->Enc.reset();
    this->Coder.reset();
  }

  std::vector<Item> Items;
  std::unique_ptr<RecordCoder> Coder;
  std::vector<std::uint8_t> Raw;   // the first record
  std::vector<std::uint8_t> Coded; // the range coder's output
  std::unique_ptr<Encoder> Enc;
};
} // namespace

ChunkDecoder::ChunkDecoder(
  const std::vector<Item>& items, const std::uint8_t* data, std::size_t size)
  : P(items[0].type == Item::Point14
        ? layered14Decoder(items, data, size)
        : std::unique_ptr<Backend>(new PointwiseDecoder(items, data, size)))
{
}
ChunkDecoder::~ChunkDecoder() = default;

ChunkEncoder::ChunkEncoder(const std::vector<Item>& items)
  : P(items[0].type == Item::Point14 ? layered14Encoder(items)
                                     : std::unique_ptr<Backend>(new PointwiseEncoder(items)))
{
}
ChunkEncoder::~ChunkEncoder() = default;
} // namespace laz
} // namespace las
} // namespace um
