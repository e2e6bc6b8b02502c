// Shared between the glb writer and its Draco part: the y-up local vertex data.
#pragma once

#include "umGlb.h"

#include <cstdint>
#include <vector>

namespace um
{
namespace glb
{
/// The primitive's data in glTF axes (y up), relative to the origin, float32.
struct LocalData
{
  std::vector<float> positions;       // 3 per point
  std::vector<float> normals;         // 3 per point or empty
  std::vector<std::uint8_t> colors;   // 3 per point or empty
  std::vector<std::uint32_t> indices; // 3 per triangle
};

/// A Draco-encoded primitive and what the accessors must say about it.
struct DracoData
{
  std::vector<std::uint8_t> bytes;
  std::size_t points = 0, triangles = 0;
  int positionId = -1, normalId = -1, colorId = -1;
  std::array<float, 3> min{}, max{}; // of the decoded positions
  int positionBits = 0;
  double positionStep = 0;
};

/// Encodes with Draco (Edgebreaker) and decodes the result once to learn the counts and bounds.
/// Throws um::Error when built without Draco or on encoder failure.
DracoData encodeDraco(const LocalData& data, const GlbOptions& options);
} // namespace glb
} // namespace um
