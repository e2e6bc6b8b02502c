#include "umTileSplit.h"

#include "umLas.h"
#include "umPlyScalar.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

namespace um
{
namespace tiles
{
namespace
{
std::string lower(std::string s)
{
  for (char& c : s)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

std::string extension(const std::string& path)
{
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return "";
  }
  return lower(path.substr(dot));
}

struct FileCloser
{
  void operator()(std::FILE* f) const
  {
    if (f)
    {
      std::fclose(f);
    }
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

FilePtr openOrThrow(const std::string& path, const char* mode)
{
  FilePtr f(std::fopen(path.c_str(), mode));
  if (!f)
  {
    throw Error("'" + path + "': cannot open (" + std::strerror(errno) + ")");
  }
  return f;
}

struct Emitter
{
  const PointChunkSink& sink;
  std::size_t chunk;
  std::int64_t skipped = 0;
  std::vector<TilePoint> buffer;
  void add(double x, double y, double z, double nx, double ny, double nz)
  {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    {
      ++skipped;
      return;
    }
    TilePoint p{ x, y, z, static_cast<float>(nx), static_cast<float>(ny), static_cast<float>(nz) };
    buffer.push_back(p);
    if (buffer.size() >= chunk)
    {
      flush();
    }
  }
  void flush()
  {
    if (!buffer.empty())
    {
      sink(buffer);
      buffer.clear();
    }
  }
};

PointFileInfo streamPly(const std::string& path, Emitter& out)
{
  FilePtr f = openOrThrow(path, "rb");
  PointFileInfo info;
  std::string line;
  auto readLine = [&]() -> bool
  {
    line.clear();
    int c;
    while ((c = std::fgetc(f.get())) != EOF && c != '\n')
    {
      if (c != '\r')
      {
        line.push_back(static_cast<char>(c));
      }
      if (line.size() > 4096)
      {
        return false;
      }
    }
    return c != EOF || !line.empty();
  };
  if (!readLine() || line != "ply")
  {
    throw Error("'" + path + "': not a PLY file (no 'ply' magic line)");
  }
  std::string format;
  std::int64_t vertices = -1;
  bool vertexFirst = true, inVertex = false, sawElement = false;
  std::vector<std::pair<std::string, std::string>> props; // (type, name)
  while (true)
  {
    if (!readLine())
    {
      throw Error("'" + path + "': truncated PLY header (no end_header)");
    }
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "end_header")
    {
      break;
    }
    if (word == "format")
    {
      ls >> format;
    }
    else if (word == "element")
    {
      std::string name;
      long long n = -1;
      ls >> name >> n;
      inVertex = name == "vertex";
      if (inVertex)
      {
        if (sawElement)
        {
          vertexFirst = false;
        }
        vertices = n;
      }
      sawElement = true;
    }
    else if (word == "property" && inVertex)
    {
      std::string type, name;
      ls >> type;
      if (type == "list")
      {
        throw Error("'" + path + "': a list property in the vertex element is not supported");
      }
      ls >> name;
      if (plyTypeSize(type) == 0)
      {
        throw Error("'" + path + "': unknown PLY type '" + type + "'");
      }
      props.emplace_back(type, name);
    }
  }
  if (vertices < 0 || !vertexFirst)
  {
    throw Error("'" + path + "': the PLY has no vertex element first");
  }
  int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1;
  std::vector<int> offset(props.size());
  int stride = 0;
  for (std::size_t k = 0; k < props.size(); ++k)
  {
    const std::string& n = props[k].second;
    offset[k] = stride;
    stride += plyTypeSize(props[k].first);
    int* slot = n == "x" ? &ix
      : n == "y"         ? &iy
      : n == "z"         ? &iz
      : n == "nx"        ? &inx
      : n == "ny"        ? &iny
      : n == "nz"        ? &inz
                         : nullptr;
    if (slot)
    {
      *slot = static_cast<int>(k);
    }
  }
  if (ix < 0 || iy < 0 || iz < 0)
  {
    throw Error("'" + path + "': the PLY vertices have no x, y, z");
  }
  info.hasNormals = inx >= 0 && iny >= 0 && inz >= 0;
  info.declaredPoints = vertices;
  if (format == "binary_little_endian")
  {
    std::vector<PlyScalar> scalar;
    for (const auto& prop : props)
      scalar.push_back(plyScalarOf(prop.first));
    const std::size_t per = 1 << 14;
    std::vector<unsigned char> buf(per * static_cast<std::size_t>(stride));
    std::int64_t left = vertices;
    while (left > 0)
    {
      const std::size_t n = static_cast<std::size_t>(std::min<std::int64_t>(left, per));
      if (std::fread(buf.data(), static_cast<std::size_t>(stride), n, f.get()) != n)
      {
        throw Error("'" + path + "': truncated: the file ends inside the vertex data (" +
          std::to_string(vertices) + " declared)");
      }
      for (std::size_t i = 0; i < n; ++i)
      {
        const unsigned char* r = buf.data() + i * static_cast<std::size_t>(stride);
        auto v = [&](int k) { return plyValue(r + offset[k], scalar[k]); };
        if (info.hasNormals)
          out.add(v(ix), v(iy), v(iz), v(inx), v(iny), v(inz));
        else
          out.add(v(ix), v(iy), v(iz), 0, 0, 0);
      }
      left -= static_cast<std::int64_t>(n);
    }
  }
  else if (format == "ascii")
  {
    std::vector<double> vals(props.size());
    for (std::int64_t i = 0; i < vertices; ++i)
    {
      if (!readLine())
      {
        throw Error("'" + path + "': truncated: " + std::to_string(i) + " of " +
          std::to_string(vertices) + " vertices");
      }
      std::istringstream ls(line);
      for (double& d : vals)
      {
        if (!(ls >> d))
        {
          throw Error("'" + path + "': vertex " + std::to_string(i) + " has too few values");
        }
      }
      if (info.hasNormals)
        out.add(vals[ix], vals[iy], vals[iz], vals[inx], vals[iny], vals[inz]);
      else
        out.add(vals[ix], vals[iy], vals[iz], 0, 0, 0);
    }
  }
  else
  {
    throw Error(
      "'" + path + "': PLY format '" + format + "' is not supported (binary_little_endian, ascii)");
  }
  out.flush();
  return info;
}

PointFileInfo streamText(const std::string& path, Emitter& out)
{
  std::ifstream in(path);
  if (!in)
  {
    throw Error("'" + path + "': cannot open");
  }
  PointFileInfo info;
  int columns = -1;
  std::string line;
  std::int64_t lineNo = 0;
  std::vector<double> vals;
  while (std::getline(in, line))
  {
    ++lineNo;
    for (char& c : line)
    {
      if (c == ',' || c == ';' || c == '\t')
        c = ' ';
    }
    std::istringstream ls(line);
    vals.clear();
    double d;
    while (ls >> d)
    {
      vals.push_back(d);
    }
    if (vals.empty())
    {
      continue; // blank or comment/header line
    }
    if (vals.size() < 3)
    {
      throw Error("'" + path + "': line " + std::to_string(lineNo) + " has fewer than 3 numbers");
    }
    if (columns < 0)
    {
      columns = static_cast<int>(vals.size());
      info.hasNormals = columns >= 6;
    }
    if (info.hasNormals && vals.size() >= 6)
      out.add(vals[0], vals[1], vals[2], vals[3], vals[4], vals[5]);
    else
      out.add(vals[0], vals[1], vals[2], 0, 0, 0);
  }
  out.flush();
  return info;
}

/// The point count and, when the header has an extent, the bounds a LAS header declares.
void takeHeader(PointFileInfo& info, const las::Header& h)
{
  info.declaredPoints = static_cast<std::int64_t>(h.pointCount);
  if (h.max[0] > h.min[0] || h.max[1] > h.min[1])
  {
    info.hasBounds = true;
    info.bounds.add(h.min[0], h.min[1], h.min[2]);
    info.bounds.add(h.max[0], h.max[1], h.max[2]);
  }
}

PointFileInfo streamLasFile(const std::string& path, Emitter& out)
{
  PointFileInfo info;
  las::ReadOptions ro;
  const las::Header h = las::streamLas(path, ro,
    [&](const las::PointCloud& c)
    {
      const std::size_t n = c.size();
      for (std::size_t i = 0; i < n; ++i)
      {
        out.add(c.xyz[3 * i], c.xyz[3 * i + 1], c.xyz[3 * i + 2], 0, 0, 0);
      }
    });
  out.flush();
  takeHeader(info, h);
  return info;
}

PointFileInfo lasHeaderInfo(const std::string& path)
{
  PointFileInfo info;
  const las::Header h = las::readLasHeader(path);
  if (h.compressed)
  {
    throw Error(las::lazNotSupportedMessage(path));
  }
  takeHeader(info, h);
  return info;
}
} // namespace

PointFileInfo streamPoints(const std::string& path, const PointChunkSink& sink,
  std::size_t chunkPoints, std::int64_t* skipped)
{
  Emitter out{ sink, std::max<std::size_t>(1, chunkPoints) };
  out.buffer.reserve(out.chunk);
  const std::string ext = extension(path);
  PointFileInfo info;
  if (ext == ".ply")
    info = streamPly(path, out);
  else if (ext == ".xyz" || ext == ".txt" || ext == ".pts" || ext == ".csv")
    info = streamText(path, out);
  else if (ext == ".las" || ext == ".laz")
    info = streamLasFile(path, out);
  else
    throw Error("'" + path + "': unsupported point file extension '" + ext +
      "' (tiling reads .ply, .xyz/.txt/.pts, .las)");
  if (skipped)
  {
    *skipped = out.skipped;
  }
  return info;
}

SplitResult splitIntoTiles(const std::string& input, const std::string& scratchDir,
  const TilingOptions& options, const ProgressCallback& progress)
{
  SplitResult r;
  const std::string ext = extension(input);
  PointFileInfo head;
  if (ext == ".las" || ext == ".laz")
  {
    head = lasHeaderInfo(input);
  }
  std::int64_t count = 0;
  if (head.hasBounds)
  {
    r.bounds = head.bounds;
    r.passes = 1;
  }
  else
  {
    // Pass 1: bounds and count only.
    head = streamPoints(input,
      [&](const std::vector<TilePoint>& c)
      {
        for (const TilePoint& p : c)
        {
          r.bounds.add(p.x, p.y, p.z);
        }
        count += static_cast<std::int64_t>(c.size());
        reportProgress(progress, 0);
      });
    r.passes = 2;
    if (count == 0)
    {
      throw Error("'" + input + "': no finite points");
    }
  }
  const std::int64_t forBudget = count > 0 ? count : head.declaredPoints;
  r.tiling = makeTiling(r.bounds, forBudget, options);
  const Tiling& t = r.tiling;
  const int n = t.count();
  r.pointsInTile.assign(n, 0);
  r.pointsInCore.assign(n, 0);
  r.files.assign(n, "");
  std::vector<std::vector<TilePoint>> pending(n);
  // Buffers are flushed by appending and closing, so the number of open files
  // stays at one whatever the number of tiles.
  const std::size_t flushAt = 4096;
  auto flush = [&](int k)
  {
    if (pending[k].empty())
      return;
    if (r.files[k].empty())
    {
      r.files[k] =
        scratchDir + "/tile_" + std::to_string(k % t.nx) + "_" + std::to_string(k / t.nx) + ".bin";
      FilePtr f = openOrThrow(r.files[k], "wb"); // truncate a leftover
    }
    FilePtr f = openOrThrow(r.files[k], "ab");
    if (std::fwrite(pending[k].data(), sizeof(TilePoint), pending[k].size(), f.get()) !=
        pending[k].size() ||
      std::fflush(f.get()) != 0)
    {
      throw Error("'" + r.files[k] + "': write failed (" + std::strerror(errno) + ")");
    }
    pending[k].clear();
  };
  std::vector<int> hits;
  std::int64_t done = 0;
  std::int64_t skipped = 0;
  head = streamPoints(
    input,
    [&](const std::vector<TilePoint>& c)
    {
      for (const TilePoint& p : c)
      {
        t.tilesWithMargin(p.x, p.y, hits);
        for (int k : hits)
        {
          pending[k].push_back(p);
          ++r.pointsInTile[k];
          if (pending[k].size() >= flushAt)
            flush(k);
        }
        ++r.pointsInCore[t.coreTile(p.x, p.y)];
      }
      done += static_cast<std::int64_t>(c.size());
      if (forBudget > 0)
        reportProgress(progress, std::min(1.0, static_cast<double>(done) / forBudget));
    },
    1 << 16, &skipped);
  for (int k = 0; k < n; ++k)
  {
    flush(k);
  }
  r.points = done;
  r.skipped = skipped;
  r.hasNormals = head.hasNormals;
  if (done == 0)
  {
    throw Error("'" + input + "': no finite points");
  }
  return r;
}

std::vector<TilePoint> readTileFile(const std::string& path)
{
  FilePtr f = openOrThrow(path, "rb");
  std::fseek(f.get(), 0, SEEK_END);
  const long bytes = std::ftell(f.get());
  std::fseek(f.get(), 0, SEEK_SET);
  if (bytes < 0 || bytes % static_cast<long>(sizeof(TilePoint)) != 0)
  {
    throw Error("'" + path + "': not a tile scratch file (size " + std::to_string(bytes) + ")");
  }
  std::vector<TilePoint> pts(static_cast<std::size_t>(bytes) / sizeof(TilePoint));
  if (std::fread(pts.data(), sizeof(TilePoint), pts.size(), f.get()) != pts.size())
  {
    throw Error("'" + path + "': short read");
  }
  return pts;
}
} // namespace tiles
} // namespace um
