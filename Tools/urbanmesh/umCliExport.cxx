// The export command: levels by makeLevels(), their Hausdorff errors against the input, one
// .glb per level (origin dropped, kept in the tileset's root transform) and tileset.json.
#include "umCliExport.h"

#include "umCliCommands.h"
#include "umCliDiagnostics.h"
#include "umCliFormats.h"
#include "umCliIO.h"
#include "umCliOptions.h"
#include "umCliProgress.h"

#include "umGlb.h"
#include "umGlbReader.h"
#include "umHausdorff.h"
#include "umKdTree.h"
#include "umTileset.h"
#include "umTriangleBVH.h"

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkDoubleArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnsignedCharArray.h"
#include "vtkPolyData.h"
#include "vtkTriangleFilter.h"

#include <algorithm>
#include <array>
#include <memory>
#include <cstdio>
#include <iostream>
#include <sys/stat.h>

namespace umCli
{
namespace
{
um::TriangleMesh toMesh(vtkPolyData* data)
{
  vtkSmartPointer<vtkPolyData> tris = data;
  if (data->GetNumberOfStrips() > 0 || data->GetPolys()->GetMaxCellSize() > 3)
  {
    vtkNew<vtkTriangleFilter> t;
    t->SetInputData(data);
    t->PassVertsOff();
    t->PassLinesOff();
    t->Update();
    tris = t->GetOutput();
  }
  um::TriangleMesh m;
  m.points.resize(tris->GetNumberOfPoints());
  for (vtkIdType i = 0; i < tris->GetNumberOfPoints(); ++i)
  {
    tris->GetPoint(i, m.points[i].data());
  }
  vtkCellArray* polys = tris->GetPolys();
  vtkIdType npts;
  const vtkIdType* ids;
  for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
  {
    if (npts == 3)
    {
      m.triangles.push_back({ static_cast<std::int32_t>(ids[0]), static_cast<std::int32_t>(ids[1]),
        static_cast<std::int32_t>(ids[2]) });
    }
  }
  return m;
}

// A 3-component point array named `name` holding `values` (one per point).
template <typename ArrayT, typename T>
vtkSmartPointer<ArrayT> pointArray(const char* name, const std::vector<std::array<T, 3>>& values)
{
  auto a = vtkSmartPointer<ArrayT>::New();
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    a->SetTypedTuple(static_cast<vtkIdType>(i), values[i].data());
  }
  return a;
}

// `extras`: null, or the glb's normals and colours (each empty or one per point), written with
// the points so that the PLY of a level holds what its glb holds (a like-for-like size).
vtkSmartPointer<vtkPolyData> toPolyData(
  const um::TriangleMesh& m, int pointType, const um::GlbMesh* extras = nullptr)
{
  vtkNew<vtkPoints> points;
  points->SetDataType(pointType);
  points->SetNumberOfPoints(static_cast<vtkIdType>(m.points.size()));
  for (std::size_t i = 0; i < m.points.size(); ++i)
  {
    points->SetPoint(static_cast<vtkIdType>(i), m.points[i].data());
  }
  vtkNew<vtkCellArray> polys;
  for (const um::Tri& t : m.triangles)
  {
    const vtkIdType ids[3] = { t[0], t[1], t[2] };
    polys->InsertNextCell(3, ids);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetPolys(polys);
  if (extras && extras->normals.size() == m.points.size())
  {
    pd->GetPointData()->SetNormals(pointArray<vtkFloatArray>("Normals", extras->normals));
  }
  if (extras && extras->colors.size() == m.points.size())
  {
    pd->GetPointData()->AddArray(pointArray<vtkUnsignedCharArray>("RGB", extras->colors));
  }
  return pd;
}

// The largest distance from a point of `from` to its nearest point of `to` (of `toPoints`), and
// the largest single-coordinate difference of those pairs: Draco bounds each coordinate by half
// its step, the distance only by sqrt(3) times that, so both are reported.
struct NearestError
{
  double distance = 0;
  double coordinate = 0;
};
NearestError maxNearest(
  const std::vector<um::Vec3>& from, const um::KdTree& to, const std::vector<um::Vec3>& toPoints)
{
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  NearestError worst;
  for (const um::Vec3& p : from)
  {
    to.knn(p, 1, idx, d2);
    if (d2.empty())
    {
      return { INFINITY, INFINITY };
    }
    worst.distance = std::max(worst.distance, std::sqrt(d2[0]));
    worst.coordinate = std::max(worst.coordinate, (p - toPoints[idx[0]]).cwiseAbs().maxCoeff());
  }
  return worst;
}

long long fileSize(const std::string& path)
{
  struct stat st;
  return stat(path.c_str(), &st) == 0 ? static_cast<long long>(st.st_size) : -1;
}

/// Each level point's colour: the colour of the nearest input point (decimation moves points).
std::vector<std::array<std::uint8_t, 3>> nearestColors(const um::KdTree& inputTree,
  const std::vector<std::array<std::uint8_t, 3>>& colors, const std::vector<um::Vec3>& points)
{
  std::vector<std::array<std::uint8_t, 3>> out(points.size());
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    inputTree.knn(points[i], 1, idx, d2);
    out[i] = idx.empty() ? std::array<std::uint8_t, 3>{ 128, 128, 128 } : colors[idx[0]];
  }
  return out;
}
} // namespace

namespace
{
/// An "RGB" point array as sRGB bytes: unsigned char as is; wider types (LAS: 16 bits a channel)
/// divided by 257, unless every value fits a byte (8-bit colours stored in 16 bits).
std::vector<std::array<std::uint8_t, 3>> rgbBytes(vtkPolyData* data)
{
  std::vector<std::array<std::uint8_t, 3>> out;
  vtkDataArray* rgb = data->GetPointData()->GetArray("RGB");
  if (!rgb || rgb->GetNumberOfComponents() < 3 ||
    rgb->GetNumberOfTuples() != data->GetNumberOfPoints())
  {
    return out;
  }
  double scale = 1;
  if (!vtkUnsignedCharArray::SafeDownCast(rgb))
  {
    double hi = 0;
    for (int k = 0; k < 3; ++k)
    {
      hi = std::max(hi, rgb->GetRange(k)[1]);
    }
    scale = hi > 255 ? 1.0 / 257 : 1.0;
  }
  out.resize(static_cast<std::size_t>(rgb->GetNumberOfTuples()));
  for (vtkIdType i = 0; i < rgb->GetNumberOfTuples(); ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      out[i][k] = static_cast<std::uint8_t>(
        std::clamp(std::lround(rgb->GetComponent(i, k) * scale), 0L, 255L));
    }
  }
  return out;
}
} // namespace

WebInput webInputFrom(vtkPolyData* data)
{
  WebInput w;
  w.pointType = data->GetPoints() ? data->GetPoints()->GetDataType() : VTK_FLOAT;
  w.hasNormals = data->GetPointData()->GetNormals() != nullptr;
  w.colors = rgbBytes(data);
  // The triangle filter keeps point order: the colours stay aligned.
  w.mesh = toMesh(data);
  return w;
}

WebInput webColorSource(vtkPolyData* data)
{
  WebInput w;
  w.colors = rgbBytes(data);
  if (!w.colors.empty())
  {
    w.mesh.points.resize(w.colors.size());
    for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
    {
      data->GetPoint(i, w.mesh.points[i].data());
    }
  }
  return w;
}

void addWebOptions(Options& o, const std::string& p, const std::string& lodDefault)
{
  o.add(p + "lod", "F,F,...", lodDefault,
    "fractions of the faces to keep, one level each (1: the mesh itself)");
  o.flag(p + "draco", "Draco-compress the glb files (KHR_draco_mesh_compression)");
  o.add(p + "tolerance", "M", "0.001",
    "largest position error Draco may make (float32 rounding included), in the mesh's units");
  o.add(p + "draco-speed", "S", "3", "Draco encoder speed 0 (smallest files) ... 10 (fastest)");
  o.add(p + "normals", "MODE", "auto",
    "vertex normals computed on each level: auto (when the input has normals), on, off");
  o.add(
    p + "normal-bits", "B", "10", "Draco quantisation of the normals (octahedral, 4 ... 16 bits)");
  o.flag(
    p + "no-colors", "leave out the input's RGB colours (kept by default, nearest input point)");
  o.add(p + "shift", "X,Y,Z", "0,0,0",
    "added to the input's coordinates first (put a recentred scan back at its grid position)");
  o.add(p + "epsg", "N", "0",
    "projected CRS of the input (28992 RD New, 326xx UTM): put the tileset on the globe");
  o.flag(p + "free-seams",
    "district tileset: decimate parents without locking the seams they share with neighbours "
    "(smaller errors, cracks between neighbouring tiles)");
  o.flag(p + "ply",
    "also write each level as binary PLY (lodK.ply, with the glb's normals and colours), "
    "e.g. to compare sizes");
  o.flag(p + "verify",
    "read every glb back (own reader, Draco's decoder) and print its largest position error, "
    "as a distance and in a single coordinate");
}

WebSettings readWebSettings(const Options& o, const std::string& p)
{
  WebSettings s;
  s.keep = o.numbers(p + "lod", 1e-6, 1.0);
  if (s.keep.empty())
  {
    throw UsageError("--" + p + "lod needs at least one fraction");
  }
  // Finest first, so the tree is built from the leaf up; duplicates would make empty levels.
  std::sort(s.keep.begin(), s.keep.end(), std::greater<double>());
  if (std::adjacent_find(s.keep.begin(), s.keep.end()) != s.keep.end())
  {
    throw UsageError("--" + p + "lod lists a fraction twice");
  }
  s.draco = o.isSet(p + "draco");
  if (s.draco && !um::glbHasDraco())
  {
    throw RunError("--" + p +
      "draco: this urbanmesh was built without Draco (install libdraco-dev and rebuild)");
  }
  s.tolerance = o.number(p + "tolerance", 1e-9, 1e6);
  s.dracoSpeed = o.integer(p + "draco-speed", 0, 10);
  s.normals = o.str(p + "normals");
  if (s.normals != "auto" && s.normals != "on" && s.normals != "off")
  {
    throw UsageError(
      "--" + p + "normals must be auto, on or off (got " + inQuotes(s.normals) + ")");
  }
  s.normalBits = o.integer(p + "normal-bits", 4, 16);
  s.colors = !o.isSet(p + "no-colors");
  const std::vector<double> shiftList = o.numbers(p + "shift", -1e9, 1e9);
  if (shiftList.size() != 3)
  {
    throw UsageError("--" + p + "shift needs three numbers X,Y,Z");
  }
  s.shift = um::Vec3(shiftList[0], shiftList[1], shiftList[2]);
  s.epsg = o.integer(p + "epsg", 0, 999999);
  if (s.epsg && !um::tilesetHasProj())
  {
    throw RunError(
      "--" + p + "epsg: this urbanmesh was built without PROJ (install libproj-dev and rebuild)");
  }
  if (s.epsg)
  {
    try
    {
      um::checkEpsg(s.epsg);
    }
    catch (const um::Error& e)
    {
      throw RunError("--" + p + "epsg: " + e.what());
    }
  }
  s.freeSeams = o.isSet(p + "free-seams");
  s.ply = o.isSet(p + "ply");
  s.verify = o.isSet(p + "verify");
  s.threads = o.integer("threads", 0, 1024);
  return s;
}

std::string prepareWebFolder(std::string dir)
{
  while (dir.size() > 1 && dir.back() == '/')
  {
    dir.pop_back();
  }
  struct stat st;
  if (stat(dir.c_str(), &st) == 0)
  {
    if (!S_ISDIR(st.st_mode))
    {
      throw RunError("output folder " + inQuotes(dir) + " exists and is not a folder");
    }
  }
  else if (mkdir(dir.c_str(), 0777) != 0)
  {
    throw RunError(
      "cannot create the output folder " + inQuotes(dir) + " (does its parent exist?)");
  }
  return dir;
}

void exportWeb(const WebInput& in, const WebSettings& s, const std::string& dir,
  std::vector<StageRecord>& records, const um::TriangleMesh* reference, const WebInput* colorSource)
{
  const um::TriangleMesh& input = in.mesh;
  const um::TriangleMesh& ref = reference ? *reference : input;
  const std::vector<double>& keep = s.keep;
  const int threads = s.threads;
  const int pointType = in.pointType;
  const bool draco = s.draco;
  const double tolerance = s.tolerance;
  const int dracoSpeed = s.dracoSpeed;
  const um::Vec3 shift = s.shift;
  const int epsg = s.epsg;
  if (input.triangles.empty())
  {
    throw RunError("nothing to export: the mesh has no faces");
  }
  StageMeter decimateMeter("decimate");
  std::vector<um::TriangleMesh> levels;
  try
  {
    levels = makeLevels(input, keep, defaultExportDecimateOptions(threads));
  }
  catch (const um::Error& e)
  {
    throw RunError(std::string("decimation failed: ") + e.what());
  }
  records.push_back(decimateMeter.stop(std::to_string(levels.size()) + " levels"));

  // Geometric errors: the symmetric vertex-sampled Hausdorff distance of each level to the input.
  StageMeter errorMeter("errors");
  std::vector<double> errors(levels.size(), 0.0);
  {
    const um::TriangleBVH inputBVH(ref, 4, threads);
    um::DistanceOptions d;
    d.threads = threads;
    for (std::size_t i = 0; i < levels.size(); ++i)
    {
      const double toInput = um::oneSidedDistance(levels[i], inputBVH, d).stats.max;
      const double fromInput = um::oneSidedDistance(ref, levels[i], d).stats.max;
      errors[i] = std::max(toInput, fromInput);
    }
  }
  records.push_back(errorMeter.stop());

  // Write: the scene's origin (input bbox centre) leaves the glbs and goes into the transform.
  StageMeter writeMeter("write");
  // Decimated and measured unshifted (the same meshes either way); the files get the shift.
  um::Vec3 lo = input.points[0], hi = lo;
  for (const um::Vec3& p : input.points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const um::Vec3 origin = 0.5 * (lo + hi) + shift;
  std::vector<um::TriangleMesh> unshifted;
  if (s.ply)
  {
    unshifted = levels;
  }
  const bool withNormals = s.normals == "on" || (s.normals == "auto" && in.hasNormals);
  std::unique_ptr<um::KdTree> colorTree;
  std::vector<std::vector<um::Vec3>> unshiftedPoints(levels.size());
  const WebInput* colors = !in.colors.empty()     ? &in
    : colorSource && !colorSource->colors.empty() ? colorSource
                                                  : nullptr;
  if (s.colors && colors)
  {
    colorTree = std::make_unique<um::KdTree>(colors->mesh.points);
    for (std::size_t i = 0; i < levels.size(); ++i)
    {
      unshiftedPoints[i] = levels[i].points;
    }
  }
  for (um::TriangleMesh& level : levels)
  {
    for (um::Vec3& p : level.points)
    {
      p += shift;
    }
  }
  um::GlbOptions g;
  g.draco = draco;
  g.positionTolerance = tolerance;
  g.dracoSpeed = dracoSpeed;
  g.dracoNormalBits = s.normalBits;
  g.originMode = um::GlbOrigin::Dropped;
  g.origin = origin;
  g.generator = "UrbanMesh urbanmesh export";
  const std::size_t n = levels.size();
  std::vector<std::string> names(n);
  std::vector<long long> glbBytes(n), plyBytes(n, -1);
  std::vector<double> decodedError(n, -1), decodedAxisError(n, -1);
  um::Tile root;
  um::TilesetOptions t;
  t.generator = g.generator;
  try
  {
    // Before any file is written: a CRS PROJ does not know leaves nothing behind.
    t.rootTransform = epsg ? um::localFrameToEcef(epsg, origin) : um::translationTransform(origin);
  }
  catch (const um::Error& e)
  {
    throw RunError(std::string("--epsg: ") + e.what());
  }
  try
  {
    // Level k of the files is keep[n-1-k]: lod0 the coarsest.
    um::Tile* parent = nullptr;
    for (std::size_t k = 0; k < n; ++k)
    {
      const std::size_t i = n - 1 - k;
      names[i] = "lod" + std::to_string(k);
      um::GlbMesh mesh;
      mesh.mesh = levels[i];
      if (withNormals)
      {
        mesh.normals = um::vertexNormals(levels[i]);
      }
      if (colorTree)
      {
        mesh.colors = nearestColors(*colorTree, colors->colors, unshiftedPoints[i]);
      }
      const um::GlbResult r = um::writeGlb(mesh, g, dir + "/" + names[i] + ".glb");
      glbBytes[i] = static_cast<long long>(r.bytes);
      um::Tile tile;
      // Around this level and every finer one: a child must lie inside its parent's box
      // (decimation moves points, so a coarser level's own box can miss a finer one's).
      std::vector<um::Vec3> corners;
      for (std::size_t j = 0; j <= i; ++j)
      {
        const um::TileBox b = um::boxAround(levels[j].points, origin);
        const um::Vec3 half = b.halfAxes.cwiseAbs().rowwise().sum();
        corners.push_back(b.center - half);
        corners.push_back(b.center + half);
      }
      tile.box = um::boxAround(corners);
      // A parent's error may not be below its child's (3D Tiles); measured errors almost always
      // grow with coarseness, the max() only guards the rare exception.
      tile.geometricError = errors[i];
      for (std::size_t j = 0; j < i; ++j)
      {
        tile.geometricError = std::max(tile.geometricError, errors[j]);
      }
      tile.contentUri = names[i] + ".glb";
      if (!parent)
      {
        root = tile;
        parent = &root;
      }
      else
      {
        parent->children.push_back(tile);
        parent = &parent->children.back();
      }
      if (s.ply)
      {
        const std::string ply = dir + "/" + names[i] + ".ply";
        writePolyData(toPolyData(unshifted[i], pointType, &mesh), ply, false);
        plyBytes[i] = fileSize(ply);
      }
      if (s.verify)
      {
        const um::glbread::ReadGlb back = um::glbread::readGlbFile(dir + "/" + names[i] + ".glb");
        std::vector<um::Vec3> world = back.points;
        for (um::Vec3& p : world)
        {
          p += origin;
        }
        // Against the points the triangles use (the glb leaves unused ones out).
        std::vector<char> used(levels[i].points.size(), 0);
        for (const um::Tri& tri : levels[i].triangles)
        {
          used[tri[0]] = used[tri[1]] = used[tri[2]] = 1;
        }
        std::vector<um::Vec3> usedPoints;
        for (std::size_t p = 0; p < used.size(); ++p)
        {
          if (used[p])
          {
            usedPoints.push_back(levels[i].points[p]);
          }
        }
        const um::KdTree levelTree(usedPoints), backTree(world);
        const NearestError a = maxNearest(world, levelTree, usedPoints);
        const NearestError b = maxNearest(usedPoints, backTree, world);
        decodedError[i] = std::max(a.distance, b.distance);
        decodedAxisError[i] = std::max(a.coordinate, b.coordinate);
        if (back.indices.size() != 3 * levels[i].triangles.size())
        {
          throw RunError(names[i] + ".glb reads back with " +
            std::to_string(back.indices.size() / 3) + " triangles instead of " +
            std::to_string(levels[i].triangles.size()));
        }
      }
    }
    um::writeTileset(root, t, dir + "/tileset.json");
  }
  catch (const um::Error& e)
  {
    throw RunError(e.what());
  }
  records.push_back(writeMeter.stop(dir + "/tileset.json"));

  std::printf("%-6s %8s %10s %12s %12s", "level", "keep", "faces", "error [m]", "glb [bytes]");
  if (s.ply)
  {
    std::printf(" %12s %7s", "ply [bytes]", "ply/glb");
  }
  if (s.verify)
  {
    std::printf(" %14s %16s", "decoded [m]", "decoded xyz [m]");
  }
  std::printf("\n");
  for (std::size_t k = 0; k < n; ++k)
  {
    const std::size_t i = n - 1 - k;
    std::printf("%-6s %8.4g %10s %12.4g %12lld", names[i].c_str(), keep[i],
      thousands(static_cast<long long>(levels[i].triangles.size())).c_str(), errors[i],
      glbBytes[i]);
    if (s.ply)
    {
      std::printf(" %12lld %7.2f", plyBytes[i], static_cast<double>(plyBytes[i]) / glbBytes[i]);
    }
    if (s.verify)
    {
      std::printf(" %14.3e %16.3e", decodedError[i], decodedAxisError[i]);
    }
    std::printf("\n");
  }
  std::cout << "origin: " << origin.x() << " " << origin.y() << " " << origin.z()
            << (epsg ? " (EPSG:" + std::to_string(epsg) + ", on the globe)"
                     : std::string(" (no CRS)"))
            << "\nwrote " << dir << "/tileset.json and " << n << " glb files"
            << (draco ? " (Draco)" : "") << (withNormals ? ", normals" : "")
            << (colorTree ? ", colours" : "") << "\n";
}

int commandExport(int argc, char** argv, int first)
{
  Options o("export",
    "urbanmesh export IN OUTDIR [--lod F,F,...] [--district] [--draco] [--epsg N] [options]",
    "Levels of detail of a mesh for the web: one glTF binary (.glb) per level and a 3D Tiles 1.1\n"
    "tileset.json in which each coarser level is the parent of the finer one (REPLACE), each with\n"
    "its geometric error: the Hausdorff distance (vertices both ways) of the level to the input.\n"
    "Positions are float32 about the input's bounding-box centre, which the root transform holds\n"
    "(--epsg: on the globe, through PROJ). Normals (computed on each level) when the input has\n"
    "them, RGB colours when it has an RGB array. Files: OUTDIR/lod0.glb (coarsest) ... and\n"
    "tileset.json. With --district, IN is a folder of tile meshes (pipeline --tile-size) and\n"
    "OUTDIR gets a quadtree: t<level>_<i>_<j>.glb (level 0: the tiles) and tileset.json.");
  addWebOptions(o, "", "0.1,0.03,0.01");
  o.flag("district",
    "IN is a folder of tile meshes tile_<i>_<j>.ply (pipeline --tile-size): write a quadtree "
    "tileset, the tiles as leaves, parents merged from their children and decimated to 1/4 "
    "(where the decimator stalls, to fewer faces without its topology rules if that is not less "
    "accurate: parents are for viewing)");
  o.addCommon(false);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  if (o.positional().size() != 2)
  {
    throw UsageError("urbanmesh export needs an input mesh and an output folder (got " +
      std::to_string(o.positional().size()) + " arguments; see urbanmesh export --help)");
  }
  WebSettings s = readWebSettings(o, "");
  const std::string in = o.positional()[0];
  std::vector<StageRecord> records;
  if (o.isSet("district"))
  {
    checkDistrictOptions(o, "");
    const std::string dir = prepareWebFolder(o.positional()[1]);
    exportDistrict(in, s, dir, records, o.isSet("quiet"));
    printStageTable(records.data(), static_cast<int>(records.size()));
    return 0;
  }
  if (o.isSet("free-seams"))
  {
    throw UsageError("--free-seams applies to a district tileset only (--district)");
  }
  const std::string dir = prepareWebFolder(o.positional()[1]);

  StageMeter readMeter("read");
  WebInput input;
  {
    vtkSmartPointer<vtkPolyData> data = readPolyData(in);
    if (!o.given("epsg") && epsgOfCrs(data) != 0)
    {
      // The CRS a LAS scan carried into the mesh (field data CRS) places it, unless --epsg says.
      const int fromInput = epsgOfCrs(data);
      try
      {
        um::checkEpsg(fromInput);
        s.epsg = fromInput;
        std::cout << "CRS: EPSG:" << s.epsg << " from the input (--epsg 0: not on the globe)\n";
      }
      catch (const um::Error& e)
      {
        std::cout << "CRS: the input's EPSG:" << fromInput << " is not used (" << e.what() << ")\n";
      }
    }
    input = webInputFrom(data);
  }
  if (input.mesh.triangles.empty())
  {
    throw RunError(inQuotes(in) + " has no faces: export needs a surface mesh");
  }
  records.push_back(
    readMeter.stop(thousands(static_cast<long long>(input.mesh.triangles.size())) + " faces"));
  exportWeb(input, s, dir, records);
  printStageTable(records.data(), static_cast<int>(records.size()));
  return 0;
}
} // namespace umCli
