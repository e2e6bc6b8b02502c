// Tests of the bench/test PLY reader on files written here: every scalar type, both binary
// endians and ascii, properties in any order, skipped elements and lists.
#include "umTestPly.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
enum class Format
{
  Ascii,
  Little,
  Big
};

/// One property of a file to write: a scalar (countType empty) or a list.
struct Prop
{
  std::string type, name, countType;
};

struct Element
{
  std::string name;
  std::vector<Prop> props;
  std::vector<std::vector<double>> rows; ///< per record: scalars, or count then items for lists
};

void putBinary(std::string& out, const std::string& t, double v, bool big)
{
  char b[8];
  std::size_t n = 0;
  auto put = [&](auto x)
  {
    n = sizeof(x);
    std::memcpy(b, &x, n);
  };
  if (t == "char" || t == "int8")
    put(static_cast<std::int8_t>(v));
  else if (t == "uchar" || t == "uint8")
    put(static_cast<std::uint8_t>(v));
  else if (t == "short" || t == "int16")
    put(static_cast<std::int16_t>(v));
  else if (t == "ushort" || t == "uint16")
    put(static_cast<std::uint16_t>(v));
  else if (t == "int" || t == "int32")
    put(static_cast<std::int32_t>(v));
  else if (t == "uint" || t == "uint32")
    put(static_cast<std::uint32_t>(v));
  else if (t == "float" || t == "float32")
    put(static_cast<float>(v));
  else
    put(v);
  if (big) // the test machine is little-endian (checked in BigEndianIsSwapped)
    std::reverse(b, b + n);
  out.append(b, n);
}

std::string plyFile(Format f, const std::vector<Element>& elements)
{
  std::string s = "ply\nformat ";
  s += f == Format::Ascii ? "ascii"
    : f == Format::Little ? "binary_little_endian"
                          : "binary_big_endian";
  s += " 1.0\ncomment written by TestTestPly\n";
  for (const Element& e : elements)
  {
    s += "element " + e.name + " " + std::to_string(e.rows.size()) + "\n";
    for (const Prop& p : e.props)
      s += p.countType.empty()
        ? "property " + p.type + " " + p.name + "\n"
        : "property list " + p.countType + " " + p.type + " " + p.name + "\n";
  }
  s += "end_header\n";
  for (const Element& e : elements)
  {
    for (const std::vector<double>& row : e.rows)
    {
      std::size_t at = 0;
      for (const Prop& p : e.props)
      {
        std::size_t n = 1;
        if (!p.countType.empty())
        {
          n = static_cast<std::size_t>(row[at]);
          if (f == Format::Ascii)
            s += std::to_string(n) + " ";
          else
            putBinary(s, p.countType, row[at], f == Format::Big);
          ++at;
        }
        for (std::size_t i = 0; i < n; ++i, ++at)
        {
          if (f == Format::Ascii)
          {
            std::ostringstream w;
            w.precision(17);
            w << row[at] << " ";
            s += w.str();
          }
          else
            putBinary(s, p.type, row[at], f == Format::Big);
        }
      }
      if (f == Format::Ascii)
        s += "\n";
    }
  }
  return s;
}

std::string writeFile(const std::string& name, const std::string& content)
{
  const std::string path = ::testing::TempDir() + "um_test_ply_" + name + ".ply";
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

// A unit square as two faces: a quad (fanned) and nothing else, vertices with small integer
// coordinates so that every scalar type can hold them.
Element squareVertices(const std::string& type)
{
  return { "vertex", { { type, "x", "" }, { type, "y", "" }, { type, "z", "" } },
    { { 0, 0, 1 }, { 2, 0, 1 }, { 2, 3, 1 }, { 0, 3, 1 } } };
}

Element quadFace(const std::string& countType, const std::string& indexType,
  const std::string& name = "vertex_indices")
{
  return { "face", { { indexType, name, countType } }, { { 4, 0, 1, 2, 3 } } };
}

void expectSquare(const um::TestPly& p)
{
  ASSERT_EQ(p.mesh.points.size(), 4u);
  EXPECT_EQ(p.mesh.points[2], um::Vec3(2, 3, 1));
  EXPECT_EQ(p.mesh.points[3], um::Vec3(0, 3, 1));
  ASSERT_EQ(p.mesh.triangles.size(), 2u); // the quad, fanned from its first corner
  EXPECT_EQ(p.mesh.triangles[0], (um::Tri{ 0, 1, 2 }));
  EXPECT_EQ(p.mesh.triangles[1], (um::Tri{ 0, 2, 3 }));
  EXPECT_EQ(p.polygons, 1u);
}

const char* const kTypes[] = { "char", "uchar", "short", "ushort", "int", "uint", "float", "double",
  "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64" };
const Format kFormats[] = { Format::Ascii, Format::Little, Format::Big };

TEST(TestPly, EveryScalarTypeInEveryFormat)
{
  for (Format f : kFormats)
  {
    for (const char* type : kTypes)
    {
      // The count and index types go through every type as well (the count of 4 and the indices
      // fit all of them; float indices are legal PLY, if rare).
      const std::string name = std::string(type) + "_" + std::to_string(int(f));
      SCOPED_TRACE(name);
      // A second vertex property of the same type after x y z shifts the offsets by its size:
      // a reader that sizes the type wrongly reads y z of the next vertex.
      Element v = squareVertices(type);
      v.props.push_back({ type, "w", "" });
      for (auto& row : v.rows)
        row.push_back(7);
      expectSquare(um::readTestPly(writeFile(name, plyFile(f, { v, quadFace(type, type) }))));
    }
  }
}

TEST(TestPly, BigEndianIsSwapped)
{
  const std::uint16_t one = 1;
  char c;
  std::memcpy(&c, &one, 1);
  ASSERT_EQ(c, 1) << "the file writer of this test assumes a little-endian machine";
  // 1.5f big-endian is 3f c0 00 00; read as little-endian it would be a tiny denormal.
  Element v{ "vertex", { { "float", "x", "" }, { "float", "y", "" }, { "float", "z", "" } },
    { { 1.5, -2.25, 1e6 } } };
  const std::string content = plyFile(Format::Big, { v });
  EXPECT_NE(content.find(std::string("\x3f\xc0\x00\x00", 4)), std::string::npos);
  const um::TestPly p = um::readTestPly(writeFile("big", content));
  EXPECT_EQ(p.mesh.points[0], um::Vec3(1.5, -2.25, 1e6));
}

TEST(TestPly, PropertiesInAnyOrderWithNormalsAndExtras)
{
  for (Format f : kFormats)
  {
    SCOPED_TRACE(int(f));
    Element v{ "vertex",
      { { "uchar", "red", "" }, { "float", "nz", "" }, { "double", "z", "" },
        { "int", "skipme", "uchar" }, { "float", "quality", "" }, { "float", "nx", "" },
        { "short", "y", "" }, { "float", "ny", "" }, { "double", "x", "" } },
      {} };
    // red nz z [count items] quality nx y ny x
    v.rows = { { 255, 1, 0.5, 2, 9, 9, 0.25, 0, 3, 0, 1.25 },
      { 10, 0, -0.5, 0, 0.75, 1, -4, 0, 2.5 } };
    const um::TestPly p =
      um::readTestPly(writeFile("order" + std::to_string(int(f)), plyFile(f, { v })),
        { "quality", "red", "missing" });
    ASSERT_EQ(p.mesh.points.size(), 2u);
    EXPECT_EQ(p.mesh.points[0], um::Vec3(1.25, 3, 0.5));
    EXPECT_EQ(p.mesh.points[1], um::Vec3(2.5, -4, -0.5));
    ASSERT_EQ(p.normals.size(), 2u);
    EXPECT_EQ(p.normals[0], um::Vec3(0, 0, 1));
    EXPECT_EQ(p.normals[1], um::Vec3(1, 0, 0));
    ASSERT_EQ(p.extra.count("quality"), 1u);
    EXPECT_EQ(p.extra.at("quality"), (std::vector<float>{ 0.25f, 0.75f }));
    EXPECT_EQ(p.extra.at("red"), (std::vector<float>{ 255.0f, 10.0f }));
    EXPECT_EQ(p.extra.count("missing"), 0u);
    EXPECT_TRUE(p.mesh.triangles.empty());
  }
}

TEST(TestPly, SkipsOtherElementsAndFaceProperties)
{
  for (Format f : kFormats)
  {
    SCOPED_TRACE(int(f));
    // An element with a list before the vertices, face properties around the corner list
    // (named vertex_index here), and an element after the faces.
    Element before{ "material", { { "float", "shine", "" }, { "int", "ids", "ushort" } },
      { { 0.5, 3, 1, 2, 3 }, { 1.5, 0 } } };
    Element face{ "face",
      { { "uchar", "flags", "" }, { "uint", "vertex_index", "uchar" },
        { "float", "texcoord", "uchar" } },
      { { 7, 4, 0, 1, 2, 3, 2, 0.5, 0.5 } } };
    Element after{ "edge", { { "int", "vertex1", "" }, { "int", "vertex2", "" } }, { { 0, 1 } } };
    const um::TestPly p = um::readTestPly(writeFile("skip" + std::to_string(int(f)),
      plyFile(f, { before, squareVertices("float"), face, after })));
    expectSquare(p);
    EXPECT_TRUE(p.normals.empty());
    const um::TestPly points =
      um::readTestPly(writeFile("skip" + std::to_string(int(f)),
                        plyFile(f, { before, squareVertices("float"), face, after })),
        {}, false);
    EXPECT_EQ(points.mesh.points, p.mesh.points);
    EXPECT_TRUE(points.mesh.triangles.empty());
    EXPECT_EQ(points.polygons, 0u);
  }
}

TEST(TestPly, TrianglesAndPolygonsMixed)
{
  Element v{ "vertex", { { "float", "x", "" }, { "float", "y", "" }, { "float", "z", "" } },
    { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0.5, 2, 0 } } };
  Element f{ "face", { { "int", "vertex_indices", "uchar" } },
    { { 3, 0, 1, 2 }, { 5, 0, 2, 4, 3, 1 }, { 2, 0, 1 } } };
  const um::TestPly p = um::readTestPly(writeFile("mixed", plyFile(Format::Little, { v, f })));
  EXPECT_EQ(p.polygons, 3u);
  const std::vector<um::Tri> want = { { 0, 1, 2 }, { 0, 2, 4 }, { 0, 4, 3 }, { 0, 3, 1 } };
  EXPECT_EQ(p.mesh.triangles, want); // the two-corner face gives no triangle
  EXPECT_EQ(
    um::readTestPlyMesh(writeFile("mixed", plyFile(Format::Ascii, { v, f }))).triangles, want);
}

TEST(TestPly, CrLfHeader)
{
  std::string s = plyFile(Format::Ascii, { squareVertices("float"), quadFace("uchar", "int") });
  std::string crlf;
  for (char c : s)
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  expectSquare(um::readTestPly(writeFile("crlf", crlf)));
}

TEST(TestPly, RefusesBadFiles)
{
  const std::string good =
    plyFile(Format::Little, { squareVertices("float"), quadFace("uchar", "int") });
  EXPECT_THROW(um::readTestPly(::testing::TempDir() + "no_such_file.ply"), um::Error);
  EXPECT_THROW(um::readTestPly(writeFile("truncated", good.substr(0, good.size() - 3))), um::Error);
  EXPECT_THROW(um::readTestPly(writeFile("noheader", good.substr(0, 40))), um::Error);
  EXPECT_THROW(um::readTestPly(writeFile("notply", "plx\n" + good.substr(4))), um::Error);
  Element noZ{ "vertex", { { "float", "x", "" }, { "float", "y", "" } }, { { 0, 0 } } };
  EXPECT_THROW(um::readTestPly(writeFile("noz", plyFile(Format::Little, { noZ }))), um::Error);
  Element badType{ "vertex", { { "float", "x", "" }, { "float", "y", "" }, { "float", "z", "" } },
    {} };
  std::string unknown = plyFile(Format::Ascii, { badType });
  unknown.replace(unknown.find("float z"), 7, "half z");
  EXPECT_THROW(um::readTestPly(writeFile("half", unknown)), um::Error);
  Element outside{ "face", { { "int", "vertex_indices", "uchar" } }, { { 3, 0, 1, 4 } } };
  EXPECT_THROW(um::readTestPly(writeFile(
                 "outside", plyFile(Format::Little, { squareVertices("float"), outside }))),
    um::Error);
  std::string word = plyFile(Format::Ascii, { squareVertices("float") });
  word.replace(word.rfind("1"), 1, "one");
  EXPECT_THROW(um::readTestPly(writeFile("word", word)), um::Error);
}
} // namespace
