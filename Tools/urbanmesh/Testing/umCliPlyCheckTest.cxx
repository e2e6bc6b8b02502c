// The PLY walk and the VTP count guard (umCliPlyCheck.h) on hand-made files: every bad file is
// refused with its own message, every good one (ASCII, both binary byte orders, extra elements
// and properties) is accepted and then read by vtkPLYReader with the expected points and faces.
#include "umCliFormats.h"
#include "umCliOptions.h"
#include "umCliPlyCheck.h"

#include "vtkPolyData.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace umCli;

namespace
{
std::string file(const std::string& name, const std::string& content)
{
  const fs::path dir = fs::temp_directory_path() / "umCliPlyCheckTest";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

const char* kTetraHeader = "ply\nformat ascii 1.0\ncomment a tetrahedron\nelement vertex 4\n"
                           "property float x\nproperty float y\nproperty float z\n"
                           "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
const char* kTetraBody = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

std::string tetra()
{
  return std::string(kTetraHeader) + kTetraBody;
}

/// Bytes of `v` as `T` in little- or big-endian order.
template <class T>
std::string bytes(T v, bool big)
{
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  std::string s(b, sizeof(T));
  if (big)
  {
    std::string r(s.rbegin(), s.rend());
    return r;
  }
  return s;
}

/// The tetrahedron in binary, with a double `quality` per vertex and an element `edge` of two
/// shorts after the faces.
std::string binaryTetra(bool big, int badFaceCount = 3, int badIndex = -1, bool cut = false)
{
  std::string s = std::string("ply\nformat ") +
    (big ? "binary_big_endian" : "binary_little_endian") +
    " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "property double quality\nelement face 4\nproperty list uchar uint vertex_indices\n"
    "element edge 1\nproperty short a\nproperty short b\nend_header\n";
  const float p[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  for (int i = 0; i < 4; ++i)
  {
    for (float c : p[i])
    {
      s += bytes(c, big);
    }
    s += bytes(0.5 * i, big);
  }
  const std::uint32_t f[4][3] = { { 0, 2, 1 }, { 0, 1, 3 }, { 1, 2, 3 }, { 0, 3, 2 } };
  for (int i = 0; i < 4; ++i)
  {
    s += static_cast<char>(i == 3 ? badFaceCount : 3);
    for (int k = 0; k < 3; ++k)
    {
      const std::uint32_t id = (i == 2 && k == 1 && badIndex >= 0) ? badIndex : f[i][k];
      s += bytes(id, big);
    }
  }
  s += bytes<std::int16_t>(0, big) + bytes<std::int16_t>(1, big);
  if (cut)
  {
    s.resize(s.size() - 5);
  }
  return s;
}

std::string replaced(std::string s, const std::string& from, const std::string& to)
{
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

void expectRefused(const std::string& name, const std::string& content, const std::string& why)
{
  const std::string problem = plyProblem(file(name, content));
  EXPECT_NE(problem.find(why), std::string::npos) << name << ": '" << problem << "'";
  EXPECT_EQ(problem.find('\n'), std::string::npos) << name;
  EXPECT_THROW(readPly(file(name, content)), RunError) << name;
}

void expectRead(
  const std::string& name, const std::string& content, vtkIdType points, vtkIdType faces)
{
  const std::string path = file(name, content);
  EXPECT_EQ(plyProblem(path), "") << name;
  vtkSmartPointer<vtkPolyData> data = readPly(path);
  ASSERT_TRUE(data) << name;
  EXPECT_EQ(data->GetNumberOfPoints(), points) << name;
  EXPECT_EQ(data->GetNumberOfPolys(), faces) << name;
  if (points == 4)
  {
    double p[3];
    data->GetPoint(3, p);
    EXPECT_EQ(p[2], 1.0) << name;
  }
}
} // namespace

TEST(PlyCheck, GoodFilesAreAcceptedAndRead)
{
  expectRead("ascii.ply", tetra(), 4, 4);
  expectRead("crlf.ply",
    replaced(replaced(tetra(), "end_header\n", "end_header\r\n"), "ply\n", "ply\r\n"), 4, 4);
  expectRead("little.ply", binaryTetra(false), 4, 4);
  expectRead("big.ply", binaryTetra(true), 4, 4);
  // Extra properties (normals, colours, unknown ones, a list on the vertices) and an element
  // after the faces, which VTK does not read.
  std::string extra = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                      "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                      "property float nz\nproperty uchar red\nproperty uchar green\n"
                      "property uchar blue\nproperty int label\n"
                      "property list uchar float neighbours\nelement face 4\n"
                      "property list uchar int vertex_indices\nproperty uchar intensity\n"
                      "element material 2\nproperty double shine\nend_header\n";
  extra += "0 0 0 0 0 1 255 0 0 -7 0\n1 0 0 0 0 1 0 255 0 8 2 1.5 nan\n"
           "0 1 0 0 0 1 0 0 255 9 1 inf\n0 0 1 1 0 0 9 9 9 10 0\n"
           "3 0 2 1 10\n3 0 1 3 20\n3 1 2 3 30\n3 0 3 2 40\n0.5\n1e300\n";
  expectRead("extra.ply", extra, 4, 4);
  expectRead("cloud.ply",
    "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
    "property double z\nend_header\n1 2 3\n4 5 6\n\n",
    2, 0);
}

TEST(PlyCheck, HeaderErrors)
{
  expectRefused("magic.ply", "plx\n" + tetra().substr(4), "the first line is not 'ply'");
  expectRefused("format.ply", replaced(tetra(), "ascii 1.0", "ascii 2.0"), "the format is not");
  expectRefused("noformat.ply", replaced(tetra(), "format ascii 1.0\n", ""), "before the format");
  expectRefused("type.ply", replaced(tetra(), "float y", "real y"), "unknown type 'real'");
  expectRefused("listcount.ply", replaced(tetra(), "list uchar int", "list float int"),
    "'float' is not an integer type for a list count");
  expectRefused("count.ply", replaced(tetra(), "vertex 4", "vertex -4"), "non-negative COUNT");
  expectRefused("huge.ply", replaced(tetra(), "vertex 4", "vertex 2147483648"), "2^31-1");
  expectRefused("keyword.ply", replaced(tetra(), "comment", "remark"), "unknown keyword 'remark'");
  expectRefused("noend.ply", replaced(tetra(), "end_header\n", ""), "unknown keyword '0'");
  expectRefused("noend2.ply", std::string(kTetraHeader).substr(0, 60), "no end_header");
  expectRefused("emptyline.ply", replaced(tetra(), "element face", "\nelement face"), "is empty");
  expectRefused("dupelement.ply", replaced(tetra(), "element face 4", "element vertex 4"),
    "a second element 'vertex'");
  expectRefused("dupprop.ply", replaced(tetra(), "float y", "float x"), "a second property 'x'");
  expectRefused("novertex.ply", replaced(tetra(), "vertex 4", "point 4"), "no 'vertex' element");
  expectRefused("noz.ply", replaced(tetra(), "float z", "float w"), "has no property 'z'");
  expectRefused("xlist.ply", replaced(tetra(), "property float x", "property list uchar float x"),
    "'x' of element 'vertex' is a list");
  expectRefused("between.ply",
    replaced(tetra(), "element face",
      "element edge 0\nproperty int a\nelement edge2 1\n"
      "property int a\nelement face"),
    "element 'edge2' comes before element 'face'");
  expectRefused(
    "noindices.ply", replaced(tetra(), "vertex_indices", "corners"), "no 'vertex_indices' list");
  expectRefused(
    "floatindices.ply", replaced(tetra(), "uchar int", "uchar float"), "not an integer type");
  expectRefused("longline.ply", replaced(tetra(), "comment", "comment " + std::string(5000, 'a')),
    "longer than 4000 characters");
  expectRefused("control.ply", replaced(tetra(), "comment a", std::string("comment \x01", 9)),
    "control character");
}

TEST(PlyCheck, AsciiBodyErrors)
{
  expectRefused("short.ply", replaced(tetra(), "1 0 0\n", "1 0\n"), "the line ends before");
  expectRefused("long.ply", replaced(tetra(), "1 0 0\n", "1 0 0 7\n"), "4 values, the header");
  expectRefused("word.ply", replaced(tetra(), "1 0 0\n", "1 zero 0\n"), "'zero' is not a number");
  expectRefused(
    "fraction.ply", replaced(tetra(), "3 0 2 1", "3 0 2.5 1"), "'2.5' is not an integer");
  expectRefused(
    "range.ply", replaced(tetra(), "3 0 2 1", "300 0 2 1"), "out of the range of uchar");
  expectRefused(
    "index.ply", replaced(tetra(), "3 0 2 1", "3 0 4 1"), "vertex index 4 is not in [0, 4)");
  expectRefused("negindex.ply", replaced(tetra(), "3 0 2 1", "3 0 -1 1"), "vertex index -1");
  expectRefused("twoverts.ply", replaced(tetra(), "3 0 2 1", "2 0 2 1"), "a face of 2 vertices");
  expectRefused("listshort.ply", replaced(tetra(), "3 0 2 1", "4 0 2 1"), "a list of 4 values");
  expectRefused("blank.ply", replaced(tetra(), "0 1 0\n", "\n0 1 0\n"), "is empty");
  expectRefused("truncated.ply", replaced(tetra(), "3 0 3 2\n", ""), "after 3 of its 4 records");
  expectRefused("trailing.ply", tetra() + "9 9 9\n", "data after the last record");
}

TEST(PlyCheck, BinaryBodyErrors)
{
  expectRefused("cut.ply", binaryTetra(false, 3, -1, true), "record 4 of 4");
  expectRefused("bigindex.ply", binaryTetra(true, 3, 70000), "vertex index 70000");
  expectRefused("twovertsbin.ply", binaryTetra(false, 2), "a face of 2 vertices");
  expectRefused("listpast.ply", binaryTetra(false, 200), "past the end of the file");
  expectRefused("trailingbin.ply", binaryTetra(false) + "x", "1 bytes after the last record");
  std::string points = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                       "property float x\nproperty float y\nproperty float z\nend_header\n" +
    std::string(30, '\0');
  expectRefused("points.ply", points, "after 2 of its 3 records (of 12 bytes)");
  std::string negative = "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
                         "property float x\nproperty float y\nproperty float z\n"
                         "property list int float w\nend_header\n" +
    std::string(12, '\0') + bytes<std::int32_t>(-2, false);
  expectRefused("negative.ply", negative, "negative list count -2");
}

TEST(VtpCheck, Counts)
{
  const std::string head = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\"";
  const std::string piece = "<Piece NumberOfPoints=\"3\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
                            "NumberOfStrips=\"0\" NumberOfPolys=\"POLYS\">";
  auto vtp = [&](const std::string& polys, const std::string& attrs)
  {
    return head + attrs + ">\n<PolyData>\n" + replaced(piece, "POLYS", polys) +
      "\n</Piece>\n</PolyData>\n</VTKFile>\n";
  };
  EXPECT_EQ(vtpProblem(file("ok.vtp", vtp("1", ""))), "");
  EXPECT_NE(vtpProblem(file("neg.vtp", vtp("-1", ""))).find("NumberOfPolys='-1' is not a non"),
    std::string::npos);
  EXPECT_NE(vtpProblem(file("text.vtp", vtp("1e3", ""))).find("is not a non-negative integer"),
    std::string::npos);
  EXPECT_NE(vtpProblem(file("big.vtp", vtp("2147483648", " compressor=\"vtkZLibDataCompressor\"")))
              .find("is more than a file of"),
    std::string::npos);
  // 1,000 cells need more than a 200-byte uncompressed file, not more than a compressed one.
  EXPECT_NE(vtpProblem(file("many.vtp", vtp("1000", ""))).find("can hold"), std::string::npos);
  EXPECT_EQ(
    vtpProblem(file("manyz.vtp", vtp("1000", " compressor=\"vtkZLibDataCompressor\""))), "");
}
