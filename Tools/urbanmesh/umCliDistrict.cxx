// `urbanmesh export --district TILEDIR OUTDIR` and `pipeline --tile-size ... --tiles OUTDIR`: the
// per-tile meshes of a tiled run as a quadtree tileset (um::buildDistrictTileset).
#include "umCliExport.h"

#include "umCliFormats.h"
#include "umCliOptions.h"
#include "umCliProgress.h"

#include "umDistrictTileset.h"

#include <cstdio>
#include <iostream>

namespace umCli
{
void checkDistrictOptions(const Options& o, const std::string& p)
{
  for (const char* name : { "lod", "ply", "verify" })
  {
    if (o.given(p + name))
    {
      throw UsageError("--" + p + name +
        " does not apply to a district tileset (its levels are the quadtree's; see "
        "Documentation/WebExport.md)");
    }
  }
}

void exportDistrict(const std::string& tileDir, const WebSettings& s, const std::string& dir,
  std::vector<StageRecord>& records, bool quiet)
{
  StageMeter readMeter("read tiles");
  std::vector<um::DistrictLeaf> leaves;
  try
  {
    leaves = um::readDistrictTiles(tileDir);
  }
  catch (const um::Error& e)
  {
    throw RunError(e.what());
  }
  // A tile whose core held no surface (a gap between buildings) has nothing to show: left out.
  std::size_t faces = 0, empty = 0;
  std::vector<um::DistrictLeaf> kept;
  for (um::DistrictLeaf& l : leaves)
  {
    if (l.mesh.triangles.empty())
    {
      ++empty;
      continue;
    }
    faces += l.mesh.triangles.size();
    for (um::Vec3& p : l.mesh.points)
    {
      p += s.shift;
    }
    kept.push_back(std::move(l));
  }
  leaves = std::move(kept);
  if (leaves.empty())
  {
    throw RunError(
      "no tile of " + inQuotes(tileDir) + " has faces: a district needs surface meshes");
  }
  records.push_back(readMeter.stop(std::to_string(leaves.size()) + " tiles, " +
    thousands(static_cast<long long>(faces)) + " faces" +
    (empty ? ", " + std::to_string(empty) + " without faces left out" : std::string())));

  StageMeter buildMeter("district");
  um::DistrictOptions d;
  d.decimate = defaultExportDecimateOptions(s.threads);
  d.threads = s.threads;
  d.epsg = s.epsg;
  d.lockSeams = !s.freeSeams;
  d.normals = s.normals == "on";
  d.glb.draco = s.draco;
  d.glb.positionTolerance = s.tolerance;
  d.glb.dracoSpeed = s.dracoSpeed;
  d.glb.dracoNormalBits = s.normalBits;
  d.glb.generator = "UrbanMesh urbanmesh export --district";
  if (!quiet)
  {
    d.log = [](const std::string& line) { std::cout << line << std::endl; };
  }
  um::DistrictResult r;
  try
  {
    r = um::buildDistrictTileset(leaves, d, dir);
  }
  catch (const um::Error& e)
  {
    throw RunError(std::string("district tileset: ") + e.what());
  }
  records.push_back(buildMeter.stop(std::to_string(r.nodes.size()) + " tiles"));

  std::printf("%-5s %-9s %7s %10s %12s %12s %12s\n", "level", "cell", "leaves", "faces",
    "measured [m]", "error [m]", "glb [bytes]");
  for (auto it = r.nodes.rbegin(); it != r.nodes.rend(); ++it)
  {
    const std::string cell = std::to_string(it->i) + "," + std::to_string(it->j);
    std::printf("%-5d %-9s %7zu %10s %12.4g %12.4g %12zu\n", it->level, cell.c_str(),
      it->leavesCovered, thousands(static_cast<long long>(it->faces)).c_str(), it->measuredError,
      it->geometricError, it->bytes);
  }
  std::cout << "origin: " << r.origin.x() << " " << r.origin.y() << " " << r.origin.z()
            << (s.epsg ? " (EPSG:" + std::to_string(s.epsg) + ", on the globe)"
                       : std::string(" (no CRS)"))
            << "\nwrote " << dir << "/tileset.json and " << r.nodes.size()
            << " glb files (district: " << leaves.size() << " tiles, " << r.levels << " levels, "
            << thousands(static_cast<long long>(r.bytes)) << " bytes)"
            << (s.draco ? " (Draco)" : "") << (d.normals ? ", normals" : "") << "\n";
}
} // namespace umCli
