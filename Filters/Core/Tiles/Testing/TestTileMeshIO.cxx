// The merged-mesh PLY: what PlyStreamWriter writes, readPly() gives back bit for
// bit (double coordinates of a UTM-size scene); other layouts and damaged files
// are errors, not meshes.
#include "umTileMeshIO.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

using namespace um;
using namespace um::tiles;

namespace
{
std::string scratchFile(const std::string& name)
{
  return (std::filesystem::temp_directory_path() /
    ("um_tile_mesh_io_" + std::to_string(::getpid()) + "_" + name))
    .string();
}

TriangleMesh utmTetrahedron()
{
  TriangleMesh m;
  // Millimetres at 85 km: lost in float32, kept in double.
  m.points = { Vec3(85000.001, 445000.002, 3.003), Vec3(85001.004, 445000.005, 3.006),
    Vec3(85000.007, 445001.008, 3.009), Vec3(85000.010, 445000.011, 4.012) };
  m.triangles = { { 0, 2, 1 }, { 0, 1, 3 }, { 1, 2, 3 }, { 0, 3, 2 } };
  return m;
}
} // namespace

TEST(TileMeshIO, ReadPlyGivesBackTheWrittenDoubles)
{
  const std::string path = scratchFile("round.ply");
  const TriangleMesh m = utmTetrahedron();
  writePly(path, m);
  const TriangleMesh back = readPly(path);
  std::remove(path.c_str());
  ASSERT_EQ(back.points.size(), m.points.size());
  ASSERT_EQ(back.triangles.size(), m.triangles.size());
  for (std::size_t i = 0; i < m.points.size(); ++i)
    EXPECT_EQ(back.points[i], m.points[i]) << i;
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    EXPECT_EQ(back.triangles[i], m.triangles[i]) << i;
}

TEST(TileMeshIO, ReadPlyRejectsOtherLayoutsAndDamage)
{
  const std::string path = scratchFile("bad.ply");
  const TriangleMesh m = utmTetrahedron();
  writePly(path, m);
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 5); // the last face cut short
  EXPECT_THROW(readPly(path), Error);

  {
    std::ofstream ascii(path, std::ios::trunc);
    ascii << "ply\nformat ascii 1.0\nelement vertex 0\nproperty double x\nproperty double y\n"
             "property double z\nelement face 0\nproperty list uchar int vertex_indices\n"
             "end_header\n";
  }
  EXPECT_THROW(readPly(path), Error);

  writePly(path, m);
  {
    // The first face's third index made 7 (4 vertices): bytes after the header.
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::size_t body = text.find("end_header\n") + 11;
    const std::int32_t bad = 7;
    f.seekp(static_cast<std::streamoff>(body + 4 * 3 * sizeof(double) + 1 + 8));
    f.write(reinterpret_cast<const char*>(&bad), sizeof(bad));
  }
  EXPECT_THROW(readPly(path), Error);
  EXPECT_THROW(readPly(path + ".missing"), Error);
  std::remove(path.c_str());
}

// The one double PLY reader also serves `urbanmesh export --district` (readDistrictTiles()):
// another binary little-endian layout (float and extra vertex properties, a quad, other
// elements) comes back with its coordinates; the quad is an error unless fanned.
TEST(TileMeshIO, ReadPlyTakesOtherBinaryLayouts)
{
  const std::string path = scratchFile("other.ply");
  {
    std::ofstream f(path, std::ios::binary);
    f << "ply\r\nformat binary_little_endian 1.0\r\ncomment made by hand\r\nelement camera 1\r\n"
      << "property uchar id\r\nelement vertex 4\r\nproperty uchar red\r\nproperty float z\r\n"
      << "property double y\r\nproperty float x\r\nelement face 1\r\n"
      << "property uchar flags\r\nproperty list ushort uint vertex_index\r\nend_header\r\n";
    f.put(9);
    for (int i = 0; i < 4; ++i)
    {
      const float z = 1.5f * i, x = static_cast<float>(i % 2);
      const double y = 445000.125 + i / 2;
      f.put(static_cast<char>(i));
      f.write(reinterpret_cast<const char*>(&z), 4);
      f.write(reinterpret_cast<const char*>(&y), 8);
      f.write(reinterpret_cast<const char*>(&x), 4);
    }
    f.put(0);
    const std::uint16_t n = 4;
    const std::uint32_t quad[4] = { 0, 1, 3, 2 };
    f.write(reinterpret_cast<const char*>(&n), 2);
    f.write(reinterpret_cast<const char*>(quad), 16);
  }
  EXPECT_THROW(readPly(path), Error); // the quad
  PlyReadOptions fan;
  fan.triangulate = true;
  const TriangleMesh m = readPly(path, fan);
  ASSERT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.points[3], Vec3(1, 445001.125, 4.5));
  ASSERT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.triangles[0], (Tri{ 0, 1, 3 }));
  EXPECT_EQ(m.triangles[1], (Tri{ 0, 3, 2 }));
  std::remove(path.c_str());
}
