// Test helper: the coordinates of a binary little-endian PLY scan (the shared scans), and the
// scan as a LAS cloud with the synthetic attributes of the interop tools.
#pragma once

#include "umLas.h"
#include "umPlyScalar.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace umLasTest
{
/// x y z of a binary little-endian PLY (float or double; other vertex properties skipped).
inline std::vector<double> readPlyXyz(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    throw std::runtime_error("cannot open " + path);
  }
  std::string line;
  std::size_t count = 0, stride = 0;
  int offs[3] = { -1, -1, -1 };
  bool dbl[3] = {};
  bool inVertex = false, binaryLE = false;
  while (std::getline(in, line) && line != "end_header")
  {
    std::istringstream s(line);
    std::string w, type, name;
    s >> w;
    if (w == "format")
    {
      s >> type;
      binaryLE = type == "binary_little_endian";
    }
    else if (w == "element")
    {
      s >> name;
      inVertex = name == "vertex";
      if (inVertex)
      {
        s >> count;
      }
    }
    else if (w == "property" && inVertex)
    {
      s >> type >> name;
      const int size = um::plyTypeSize(type);
      if (size == 0)
      {
        throw std::runtime_error(path + ": unknown PLY property type '" + type + "'");
      }
      const int axis = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
      if (axis >= 0)
      {
        offs[axis] = int(stride);
        dbl[axis] = size == 8;
      }
      stride += size;
    }
  }
  if (!binaryLE || offs[0] < 0 || offs[1] < 0 || offs[2] < 0 || count == 0)
  {
    throw std::runtime_error(path + ": not a binary little-endian PLY with x y z");
  }
  std::vector<char> rec(stride);
  std::vector<double> xyz;
  for (std::size_t i = 0; i < count && in.read(rec.data(), std::streamsize(stride)); ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      if (dbl[a])
      {
        double v;
        std::memcpy(&v, rec.data() + offs[a], 8);
        xyz.push_back(v);
      }
      else
      {
        float v;
        std::memcpy(&v, rec.data() + offs[a], 4);
        xyz.push_back(v);
      }
    }
  }
  if (xyz.size() != 3 * count)
  {
    throw std::runtime_error(path + ": truncated PLY");
  }
  return xyz;
}

/// The points of the PLY scan `ply` in file order, with synthetic attributes: class 1 for every
/// 13th point, 2 below the lowest metre, 6 otherwise; intensity, returns (1-3 of 3), GPS time
/// and RGB from the index.
inline um::las::PointCloud scanCloud(const std::string& ply)
{
  um::las::PointCloud pc;
  const std::vector<double> xyz = readPlyXyz(ply);
  pc.xyz.assign(xyz.begin(), xyz.end());
  const std::size_t n = pc.size();
  double zlo = 1e300;
  for (std::size_t i = 0; i < n; ++i)
  {
    zlo = std::min(zlo, pc.xyz[3 * i + 2]);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    pc.classification.push_back(std::uint8_t(i % 13 == 0 ? 1
        : pc.xyz[3 * i + 2] < zlo + 1.0                  ? 2
                                                         : 6));
    pc.intensity.push_back(std::uint16_t((i * 37) % 65536));
    pc.returnNumber.push_back(std::uint8_t(1 + i % 3));
    pc.numberOfReturns.push_back(3);
    pc.gpsTime.push_back(100000.0 + 0.001 * double(i));
    for (int k = 0; k < 3; ++k)
    {
      pc.rgb.push_back(std::uint16_t((i * (k + 3) * 257) % 65536));
    }
  }
  return pc;
}
} // namespace umLasTest
