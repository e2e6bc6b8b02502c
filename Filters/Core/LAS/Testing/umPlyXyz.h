// Test helper: the coordinates of a binary little-endian PLY scan (the shared scans).
#pragma once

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
      const std::size_t size = (type == "double" || type == "float64") ? 8
        : (type == "float" || type == "float32" || type == "int" || type == "uint" ||
            type == "int32" || type == "uint32")
        ? 4
        : (type == "short" || type == "ushort" || type == "int16" || type == "uint16") ? 2
                                                                                       : 1;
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
} // namespace umLasTest
