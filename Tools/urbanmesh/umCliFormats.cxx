#include "umCliFormats.h"

#include <cstdio>

namespace umCli
{
const std::vector<Format>& formats()
{
  // extension, summary, read, write, writes faces, writes every point array
  static const std::vector<Format> table = {
    { ".ply", "PLY; written binary (--ascii: text) with normals and RGB", readPly, writePly, true,
      false },
    { ".obj", "Wavefront OBJ (vtkOBJReader, vtkOBJWriter)", readObj, writeObj, true, false },
    { ".off", "ASCII OFF (also COFF/NOFF/CNOFF headers)", readOff, writeOff, true, false },
    { ".vtp", "VTK XML polydata, every array (--ascii: text)", readVtp, writeVtp, true, true },
    { ".vtk", "legacy VTK polydata, every array (--ascii: text)", readLegacyVtk, writeLegacyVtk,
      true, true },
    { ".xyz", "text cloud x y z [nx ny nz]; written with normals if any", readTextCloud, writeXyz,
      false, false },
    { ".txt", "text cloud, Semantic3D x y z intensity r g b", readTextCloud, nullptr, false,
      false },
    { ".pts", "text cloud, Leica PTS (a point count line, then as .txt)", readTextCloud, nullptr,
      false, false },
    { ".asc", "text cloud, as .txt", readTextCloud, nullptr, false, false },
    { ".las", "LiDAR LAS 1.0-1.4, formats 0-10 (--classes); written 1.2 (0-3) or 1.4 (6-7)",
      readLas, writeLas, false, false },
    { ".laz", "compressed LAS (LASzip), formats 0-3, 6-8 (--classes); written as .las", readLas,
      writeLaz, false, false },
    { ".glb", "glTF 2.0 binary, Draco-compressed when built with it; coordinates kept (export)",
      nullptr, writeGlbFile, true, false },
  };
  return table;
}

const Format* findFormat(const std::string& extension)
{
  for (const Format& f : formats())
  {
    if (extension == f.extension)
    {
      return &f;
    }
  }
  return nullptr;
}

std::string extensionList(Listed which)
{
  std::string list;
  for (const Format& f : formats())
  {
    const bool listed = which == Listed::Readable ? f.read != nullptr
      : which == Listed::Writable                 ? f.write != nullptr
      : which == Listed::WritableMesh             ? f.write != nullptr && f.writesFaces
                                                  : f.write != nullptr && f.writesAllArrays;
    if (listed)
    {
      list += (list.empty() ? "" : " ") + std::string(f.extension);
    }
  }
  return list;
}

std::string formatsHelp()
{
  std::string text = "Formats (chosen by extension):\n";
  char line[256];
  for (const Format& f : formats())
  {
    std::snprintf(line, sizeof(line), "  %-5s %-5s %-6s %s\n", f.extension, f.read ? "read" : "",
      f.write ? "write" : "", f.summary);
    text += line;
  }
  text += "Text clouds are read by their column count: 3 (x y z), 4 (+ intensity), 6 (+ nx ny nz)\n"
          "or 7 (Semantic3D: x y z intensity r g b).\n";
  return text;
}
} // namespace umCli
