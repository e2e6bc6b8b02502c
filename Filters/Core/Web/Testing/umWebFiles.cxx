// Writes the glb variants of the synthetic building (at RD coordinates) and a two-level tileset
// into a folder, with a manifest.json the node checks (gltf-validator, draco3dgltf) and the
// browser page read: for every glb its options, origin mode, tolerance and the expected world
// positions (<name>.expected.f64: x y z float64 little-endian, z up).
//   um_web_files <outdir>
#include "umGlb.h"
#include "umSyntheticBuilding.h"
#include "umTileset.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: um_web_files <outdir>\n";
    return 2;
  }
  const std::string dir = argv[1];
  try
  {
    um::GlbMesh m;
    m.mesh = um::makeSyntheticBuilding();
    const um::Vec3 shift(85123.456, 446789.012, 3.5);
    for (um::Vec3& p : m.mesh.points)
    {
      p += shift;
    }
    um::GlbMesh coloured = m;
    std::vector<double> height;
    for (const um::Vec3& p : m.mesh.points)
    {
      height.push_back(p.z());
      coloured.normals.push_back({ 0.f, 0.f, 1.f });
    }
    coloured.colors = um::scalarColors(height);

    nlohmann::json manifest = nlohmann::json::array();
    auto write = [&](const std::string& name, const um::GlbMesh& mesh, um::GlbOptions o)
    {
      const um::GlbResult r = um::writeGlb(mesh, o, dir + "/" + name + ".glb");
      std::ofstream f(dir + "/" + name + ".expected.f64", std::ios::binary);
      for (const um::Vec3& p : mesh.mesh.points)
      {
        f.write(reinterpret_cast<const char*>(p.data()), 3 * sizeof(double));
      }
      const double tol = o.draco ? o.positionTolerance : o.quantize ? 0.5 * r.positionStep : 1e-3;
      manifest.push_back(
        { { "glb", name + ".glb" }, { "expected", name + ".expected.f64" }, { "draco", o.draco },
          { "quantized", o.quantize }, { "originDropped", o.originMode == um::GlbOrigin::Dropped },
          { "origin", { r.origin.x(), r.origin.y(), r.origin.z() } }, { "tolerance", tol + 1e-5 },
          { "points", r.points }, { "triangles", r.triangles } });
    };
    um::GlbOptions plain;
    write("plain", m, plain);
    write("coloured", coloured, plain);
    um::GlbOptions q;
    q.quantize = true;
    write("quantized", coloured, q);
    if (um::glbHasDraco())
    {
      um::GlbOptions d;
      d.draco = true;
      d.positionTolerance = 0.001;
      write("draco", m, d);
      write("draco_coloured", coloured, d);
    }
    // A two-level tileset: the plain building as parent of the coloured one, origin in the
    // transform (and on the globe when PROJ is there), glbs with the origin dropped.
    um::GlbOptions t;
    t.originMode = um::GlbOrigin::Dropped;
    t.origin = shift;
    write("tile_parent", m, t);
    write("tile_child", coloured, t);
    um::Tile root;
    root.box = um::boxAround(m.mesh.points, shift);
    root.geometricError = 0.5;
    root.contentUri = "tile_parent.glb";
    um::Tile child = root;
    child.geometricError = 0;
    child.contentUri = "tile_child.glb";
    root.children.push_back(child);
    um::TilesetOptions to;
    to.rootTransform =
      um::tilesetHasProj() ? um::localFrameToEcef(28992, shift) : um::translationTransform(shift);
    um::writeTileset(root, to, dir + "/tileset.json");
    std::ofstream(dir + "/manifest.json") << manifest.dump(1) << '\n';
    std::cout << "wrote " << manifest.size() << " glb files and tileset.json to " << dir << '\n';
  }
  catch (const std::exception& e)
  {
    std::cerr << "um_web_files: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
