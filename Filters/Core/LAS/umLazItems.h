// The LAZ item coders of point formats 0-3 (LASzip's "pointwise chunked" compressor): a point
// record is a list of items (POINT10 20 bytes, GPSTIME11 8, RGB12 6, BYTE n extra bytes), each
// coded with its own context models into one range-coded stream per chunk. The first record of a
// chunk is stored raw, the following ones as predictions from the previous record:
//  - POINT10 v2: a 6-bit "which fields changed" symbol; x and y as corrections to the median of
//    the last five differences kept per return context, z to the last height of the return level;
//  - GPSTIME11 v2: differences as multiples of the last difference, up to 4 time sequences;
//  - RGB12 v2: changed bytes, green and blue predicted from red's change;
//  - BYTE v2: each byte's difference to the previous record.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace um
{
namespace las
{
namespace laz
{
/// One entry of the LASzip VLR's item list.
struct Item
{
  enum Type : std::uint16_t
  {
    Byte = 0,
    Point10 = 6,
    GpsTime11 = 7,
    Rgb12 = 8,
    Wavepacket13 = 9,
    Point14 = 10,
    Rgb14 = 11,
    RgbNir14 = 12,
    Wavepacket14 = 13,
    Byte14 = 14,
  };
  std::uint16_t type = 0;
  std::uint16_t size = 0;
  std::uint16_t version = 0;
};

/// The items LASzip writes for point format 0-3 with `extraBytes` extra bytes.
std::vector<Item> itemsOfFormat(int pointFormat, int extraBytes);

/// Empty if this reader can decode the item list, else why not (names the item and version).
std::string unsupportedItems(const std::vector<Item>& items);

/// Decodes the records of one chunk, one after the other.
class ChunkDecoder
{
public:
  /// @param[in] items  the item list (checked with unsupportedItems())
  /// @param[in] data   the chunk's bytes (kept, not copied)
  ChunkDecoder(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size);
  ~ChunkDecoder();
  ChunkDecoder(const ChunkDecoder&) = delete;
  ChunkDecoder& operator=(const ChunkDecoder&) = delete;

  /// Writes the next record (the items' sizes summed) to `record`.
  void next(std::uint8_t* record) { this->P->next(record); }
  /// Bytes the decoder needed past the chunk's end (non-zero: the chunk is truncated or corrupt).
  std::size_t overrun() const { return this->P->overrun(); }

  /// The decoder behind: pointwise for formats 0-3 (umLazItems.cxx), layered for 6-8
  /// (umLaz14.h).
  struct Backend
  {
    virtual ~Backend() = default;
    virtual void next(std::uint8_t* record) = 0;
    virtual std::size_t overrun() const = 0;
  };

private:
  std::unique_ptr<Backend> P;
};

/// Encodes records into one chunk.
class ChunkEncoder
{
public:
  explicit ChunkEncoder(const std::vector<Item>& items);
  ~ChunkEncoder();
  ChunkEncoder(const ChunkEncoder&) = delete;
  ChunkEncoder& operator=(const ChunkEncoder&) = delete;

  void add(const std::uint8_t* record) { this->P->add(record); }
  /// Finishes the chunk, appends its bytes to `out` and starts a new one.
  void finish(std::vector<std::uint8_t>& out) { this->P->finish(out); }

  /// The encoder behind, as ChunkDecoder's.
  struct Backend
  {
    virtual ~Backend() = default;
    virtual void add(const std::uint8_t* record) = 0;
    virtual void finish(std::vector<std::uint8_t>& out) = 0;
  };

private:
  std::unique_ptr<Backend> P;
};
} // namespace laz
} // namespace las
} // namespace um
