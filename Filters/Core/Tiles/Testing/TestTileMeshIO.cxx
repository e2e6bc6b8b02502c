// The merged-mesh PLY: what PlyStreamWriter writes, readPly() gives back bit for
// bit (double coordinates of a UTM-size scene); other layouts and damaged files
// are errors, not meshes.
#include "umTileMeshIO.h"

#include <gtest/gtest.h>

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
