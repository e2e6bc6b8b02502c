// LAZ file structure (the parts around the item coders of umLazItems.h), from the LAZ
// specification:
//  - the LASzip VLR (user id "laszip encoded", record 22204): compressor (1 pointwise,
//    2 pointwise chunked, 3 layered chunked), coder (0 arithmetic), version, chunk size
//    (0xFFFFFFFF: variable), the item list;
//  - the point format byte has bit 7 set (bit 6 alone: an old LASzip convention; both: refused);
//  - at the point data offset an int64 points to the chunk table (-1: it is in the file's last
//    8 bytes), the chunks follow; each chunk is its first record raw, then one range-coded stream;
//  - the chunk table: uint32 version 0, uint32 chunk count, then range-coded with an integer
//    coder of 32 bits and 2 contexts: per chunk its point count (variable chunk size only,
//    context 0) and its byte count (context 1), each predicted by the previous chunk's.
#pragma once

#include "umLas.h"
#include "umLasIO.h"
#include "umLazItems.h"

#include <cstdint>
#include <string>
#include <vector>

namespace um
{
namespace las
{
namespace laz
{
constexpr std::uint32_t kVariableChunkSize = 0xFFFFFFFFu;
constexpr std::uint32_t kDefaultChunkPoints = 50000;

/// The LASzip VLR's payload.
struct Vlr
{
  std::uint16_t compressor = 2;
  std::uint16_t coder = 0;
  std::uint8_t versionMajor = 2;
  std::uint8_t versionMinor = 2;
  std::uint16_t revision = 0;
  std::uint32_t options = 0;
  std::uint32_t chunkSize = kDefaultChunkPoints;
  std::int64_t specialEvlrCount = -1;
  std::int64_t specialEvlrOffset = -1;
  std::vector<Item> items;
};

/// Parses the payload; throws LasError (naming `path`) if it is malformed.
Vlr parseVlr(const std::vector<unsigned char>& payload, const std::string& path);

/// The whole VLR (54-byte header and payload) that the writer stores.
std::vector<unsigned char> vlrRecord(const Vlr& vlr);

/// Where the chunks are.
struct Chunks
{
  std::vector<std::uint64_t> start;  ///< file offset of each chunk
  std::vector<std::uint64_t> bytes;  ///< its size
  std::vector<std::uint64_t> points; ///< its record count
};

/// Checks the VLR against the header (point format, record length, compressor) and reads and
/// checks the chunk table: chunks inside the file, before the table, point counts summing to the
/// header's. Throws LasError with one line for each kind of lie.
Chunks readChunks(io::File& file, const Header& header, const Vlr& vlr);

/// The chunk table for chunks of the given byte sizes (fixed chunk size).
std::vector<std::uint8_t> chunkTable(const std::vector<std::uint64_t>& chunkBytes);

/// "Point format N is LAZ-compressed with ..., which UrbanMesh does not decode; convert ..."
std::string unsupportedMessage(const std::string& path, const std::string& why);
} // namespace laz
} // namespace las
} // namespace um
