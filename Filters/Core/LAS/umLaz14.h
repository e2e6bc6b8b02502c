// The layered LAZ compressor of LAS 1.4 point formats 6-8 (LASzip 3.x, compressor 3, items
// POINT14, RGB14, RGBNIR14 version 3). A chunk is its first record raw, the chunk's point count,
// the byte size of every layer, then the layers: each field group is its own range-coded stream
// (x/y and the return and channel changes; z; class; flags; intensity; scan angle; user data;
// point source id; GPS time; RGB; NIR), so a reader can skip what it does not need and a field
// that never changes in the chunk costs nothing (its layer is empty). Contexts are kept per
// scanner channel (up to 4), seeded from the previous channel's last point.
// Decoding also takes LASzip's item version 4 (its channel contexts); encoding writes version 3.
// Internal to um_las (the backends of ChunkDecoder/ChunkEncoder); the code is in umLaz14State.h,
// umLaz14Decoder.cxx and umLaz14Encoder.cxx.
#pragma once

#include "umLazItems.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace um
{
namespace las
{
namespace laz
{
/// The layered decoder of one chunk (umLaz14Decoder.cxx); `data` is kept, not copied.
std::unique_ptr<ChunkDecoder::Backend> layered14Decoder(
  const std::vector<Item>& items, const std::uint8_t* data, std::size_t size);

/// The layered encoder (umLaz14Encoder.cxx).
std::unique_ptr<ChunkEncoder::Backend> layered14Encoder(const std::vector<Item>& items);
} // namespace laz
} // namespace las
} // namespace um
