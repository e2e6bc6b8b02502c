// The format table of the urbanmesh tool (umCliFormats.h) against what the tool does: every row
// is read and written by the functions it names and through the extension dispatch, and every
// extension is listed in `urbanmesh --help`, in convert's help and in the "unsupported" errors.
// A reader reachable by an extension that the help does not list (as `.asc` once was) fails here.
#include "umCliFormats.h"
#include "umCliIO.h"
#include "umCliOptions.h"

#include "vtkCellArray.h"
#include "vtkFieldData.h"
#include "vtkStringArray.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <string>

namespace fs = std::filesystem;
using namespace umCli;

namespace
{
/// A unit cube of 12 triangles with outward-ish normals and RGB colours.
vtkSmartPointer<vtkPolyData> cube()
{
  const double p[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  const vtkIdType quads[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 },
    { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
  vtkNew<vtkPoints> points;
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetName("RGB");
  rgb->SetNumberOfComponents(3);
  for (int i = 0; i < 8; ++i)
  {
    points->InsertNextPoint(p[i]);
    normals->InsertNextTuple3(p[i][0] - 0.5, p[i][1] - 0.5, p[i][2] - 0.5);
    rgb->InsertNextTuple3(30 * i, 255 - 30 * i, 7);
  }
  vtkNew<vtkCellArray> polys;
  for (const auto& q : quads)
  {
    const vtkIdType a[3] = { q[0], q[1], q[2] };
    const vtkIdType b[3] = { q[0], q[2], q[3] };
    polys->InsertNextCell(3, a);
    polys->InsertNextCell(3, b);
  }
  auto data = vtkSmartPointer<vtkPolyData>::New();
  data->SetPoints(points);
  data->SetPolys(polys);
  data->GetPointData()->SetNormals(normals);
  data->GetPointData()->AddArray(rgb);
  return data;
}

fs::path scratch()
{
  const fs::path dir = fs::current_path() / "formats-test";
  fs::create_directories(dir);
  return dir;
}

std::string run(const std::string& arguments)
{
  std::string output;
  std::FILE* pipe =
    popen((std::string("\"") + URBANMESH_EXE + "\" " + arguments + " 2>&1").c_str(), "r");
  if (!pipe)
  {
    return output;
  }
  char buffer[4096];
  std::size_t got;
  while ((got = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0)
  {
    output.append(buffer, got);
  }
  pclose(pipe);
  return output;
}

/// True when `text` holds `ext` as a word of a list: after a space or '(' and before a space,
/// ')' or the end of a line (".ply" is not found in ".ply2").
bool lists(const std::string& text, const std::string& ext)
{
  for (std::size_t at = text.find(ext); at != std::string::npos; at = text.find(ext, at + 1))
  {
    const char before = at > 0 ? text[at - 1] : ' ';
    const std::size_t end = at + ext.size();
    const char after = end < text.size() ? text[end] : '\n';
    if ((before == ' ' || before == '(') && (after == ' ' || after == ')' || after == '\n'))
    {
      return true;
    }
  }
  return false;
}

std::string errorOf(const std::function<void()>& f)
{
  try
  {
    f();
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  return "";
}
} // namespace

TEST(umCliFormats, TableIsWellFormed)
{
  std::set<std::string> seen;
  ASSERT_FALSE(formats().empty());
  for (const Format& f : formats())
  {
    const std::string ext = f.extension;
    EXPECT_EQ(ext, extensionOf("x" + ext)) << ext << " is not a lower-case extension with its dot";
    EXPECT_TRUE(seen.insert(ext).second) << ext << " has two rows";
    EXPECT_TRUE(f.read || f.write) << ext << " is neither read nor written";
    EXPECT_FALSE(std::string(f.summary).empty()) << ext;
    EXPECT_EQ(findFormat(ext), &f);
  }
  EXPECT_EQ(findFormat(".stl"), nullptr);
}

TEST(umCliFormats, EveryWriterWritesAndEveryReaderReadsItBack)
{
  const auto mesh = cube();
  for (const Format& f : formats())
  {
    if (!f.write)
    {
      continue;
    }
    for (bool ascii : { false, true })
    {
      const std::string path =
        (scratch() / (std::string("cube") + (ascii ? "_a" : "") + f.extension)).string();
      fs::remove(path);
      ASSERT_EQ(errorOf([&] { writePolyData(mesh, path, ascii); }), "") << path;
      ASSERT_TRUE(fs::exists(path)) << path;
      if (!f.read)
      {
        continue;
      }
      // Through the named reader and through the dispatch by extension: the same data.
      const auto direct = f.read(path);
      const auto dispatched = readPolyData(path);
      EXPECT_EQ(direct->GetNumberOfPoints(), 8) << path;
      EXPECT_EQ(dispatched->GetNumberOfPoints(), 8) << path;
      EXPECT_EQ(countTriangles(dispatched), f.writesFaces ? 12 : 0) << path;
      if (f.writesAllArrays)
      {
        EXPECT_NE(dispatched->GetPointData()->GetArray("RGB"), nullptr) << path;
      }
    }
  }
}

TEST(umCliFormats, EveryReadOnlyFormatIsRead)
{
  for (const Format& f : formats())
  {
    if (!f.read || f.write || std::string(f.extension) == ".laz")
    {
      continue; // .laz (binary, refused with a message) is tested by the cli.las tests
    }
    // Every read-only row is a text cloud: 7 columns (Semantic3D), with the .pts count line.
    const std::string path = (scratch() / (std::string("cloud") + f.extension)).string();
    {
      std::ofstream out(path);
      out << "3\n";
      out << "0 0 0 10 255 0 0\n1 0 0 20 0 255 0\n0 1 0.5 30 0 0 255\n";
    }
    const auto direct = f.read(path);
    const auto dispatched = readPolyData(path);
    EXPECT_EQ(direct->GetNumberOfPoints(), 3) << path;
    EXPECT_EQ(dispatched->GetNumberOfPoints(), 3) << path;
    EXPECT_NE(dispatched->GetPointData()->GetArray("RGB"), nullptr) << path;
  }
}

TEST(umCliFormats, EveryExtensionIsInTheHelpAndTheErrors)
{
  const std::string help = run("--help");
  const std::string convertHelp = run("convert --help");
  ASSERT_NE(help.find("Commands:"), std::string::npos) << "could not run " << URBANMESH_EXE;
  const std::string unknown = (scratch() / "mesh.stl").string();
  {
    std::ofstream out(unknown);
    out << "solid x\nendsolid x\n";
  }
  const std::string readError = errorOf([&] { readPolyData(unknown); });
  const std::string writeError = errorOf([&] { checkOutputPath(unknown); });
  EXPECT_NE(readError.find("unsupported input extension '.stl'"), std::string::npos) << readError;
  EXPECT_NE(writeError.find("unsupported output extension '.stl'"), std::string::npos)
    << writeError;
  for (const Format& f : formats())
  {
    const std::string ext = f.extension;
    EXPECT_TRUE(lists(help, ext)) << ext << " missing in --help";
    EXPECT_TRUE(lists(formatsHelp(), ext)) << ext;
    if (f.read)
    {
      EXPECT_TRUE(lists(readError, ext)) << ext << " missing in " << readError;
    }
    if (f.write)
    {
      EXPECT_TRUE(lists(writeError, ext)) << ext << " missing in " << writeError;
      EXPECT_TRUE(lists(convertHelp, ext)) << ext << " missing in convert --help";
    }
  }
}

TEST(umCliFormats, ExtensionsOutsideTheTableAreRefused)
{
  // Extensions a user may try: each is either a row of the table or refused as unsupported,
  // never read by a reader the table does not name.
  for (const char* ext : { ".stl", ".las", ".laz", ".e57", ".pcd", ".csv", ".ptx", ".gltf", ".glb",
         ".asc", ".pts", ".txt", ".xyzn", ".ply2" })
  {
    const std::string path = (scratch() / (std::string("probe") + ext)).string();
    {
      std::ofstream out(path);
      out << "0 0 0\n1 0 0\n0 1 0\n";
    }
    const std::string error = errorOf([&] { readPolyData(path); });
    const Format* f = findFormat(ext);
    if (f && f->read && (std::string(ext) == ".las" || std::string(ext) == ".laz"))
    {
      // binary LAS: the table's reader refuses a text file by its signature
      EXPECT_NE(error.find("no 'LASF' signature"), std::string::npos) << ext << ": " << error;
    }
    else if (f && f->read)
    {
      EXPECT_EQ(error, "") << ext;
    }
    else
    {
      EXPECT_NE(error.find("unsupported input extension"), std::string::npos)
        << ext << ": " << error;
    }
  }
}

TEST(umCliFormats, ReadmeMatchesTheTable)
{
  // Rows "| `.ext` | yes|no | yes|no | ... |" of Tools/urbanmesh/README.md.
  std::ifstream in(URBANMESH_CLI_README);
  ASSERT_TRUE(in) << URBANMESH_CLI_README;
  std::set<std::string> readme, table;
  std::string line;
  while (std::getline(in, line))
  {
    if (line.rfind("| `.", 0) != 0)
    {
      continue;
    }
    const std::size_t close = line.find('`', 3);
    std::string cells = line.substr(close + 1);
    const std::string ext = line.substr(3, close - 3);
    const bool read = cells.find("| yes |", 0) == 1;
    cells = cells.substr(cells.find('|', 2));
    const bool write = cells.find("| yes |", 0) == 0;
    readme.insert(ext + (read ? " read" : "") + (write ? " write" : ""));
  }
  for (const Format& f : formats())
  {
    table.insert(std::string(f.extension) + (f.read ? " read" : "") + (f.write ? " write" : ""));
  }
  EXPECT_EQ(readme, table);
}

// The export's --epsg default: the EPSG code of a LAS reader's field data CRS.
TEST(CliCrs, EpsgOfTheLasCrs)
{
  auto withCrs = [](const std::string& text)
  {
    auto data = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkStringArray> crs;
    crs->SetName("CRS");
    crs->InsertNextValue(text);
    data->GetFieldData()->AddArray(crs);
    return epsgOfCrs(data);
  };
  EXPECT_EQ(withCrs("EPSG:28992"), 28992);
  EXPECT_EQ(withCrs("EPSG:28992+5709"), 28992);
  // WKT1: the projected CRS's own AUTHORITY, not its datum's or unit's.
  EXPECT_EQ(
    withCrs("PROJCS[\"Amersfoort / RD New\",GEOGCS[\"Amersfoort\",DATUM[\"Amersfoort\","
            "AUTHORITY[\"EPSG\",\"6289\"]],AUTHORITY[\"EPSG\",\"4289\"]],"
            "UNIT[\"metre\",1,AUTHORITY[\"EPSG\",\"9001\"]],AUTHORITY[\"EPSG\",\"28992\"]]"),
    28992);
  EXPECT_EQ(withCrs("PROJCRS[\"WGS 84 / UTM zone 31N\",BASEGEOGCRS[\"WGS 84\",ID[\"EPSG\",4326]],"
                    "ID[\"EPSG\",32631]]"),
    32631);
  EXPECT_EQ(withCrs("GEOGCS[\"WGS 84\",AUTHORITY[\"EPSG\",\"4326\"]]"), 0); // not projected
  EXPECT_EQ(withCrs("GeoTIFF keys: 1024=1 3072=tag34737"), 0);
  EXPECT_EQ(withCrs(""), 0);
  EXPECT_EQ(epsgOfCrs(vtkSmartPointer<vtkPolyData>::New()), 0); // no CRS array
}
