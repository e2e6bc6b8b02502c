// tileset.json writing and the boxes; the CRS part is in umTilesetProj.cxx.
#include "umTileset.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace um
{
namespace
{
using nlohmann::json;

bool finite(const TileBox& b)
{
  return b.center.allFinite() && b.halfAxes.allFinite();
}

json tileJson(const Tile& t, bool root, const TilesetOptions& options)
{
  if (!std::isfinite(t.geometricError) || t.geometricError < 0)
  {
    throw Error("tileset: a geometric error is negative or not finite");
  }
  if (!finite(t.box))
  {
    throw Error("tileset: a bounding box is not finite");
  }
  json box = json::array();
  for (int k = 0; k < 3; ++k)
  {
    box.push_back(t.box.center[k]);
  }
  for (int c = 0; c < 3; ++c)
  {
    for (int k = 0; k < 3; ++k)
    {
      box.push_back(t.box.halfAxes(k, c));
    }
  }
  json j = { { "boundingVolume", { { "box", box } } }, { "geometricError", t.geometricError } };
  if (root)
  {
    j["refine"] = "REPLACE";
    if (options.rootTransform != identityTransform())
    {
      j["transform"] = options.rootTransform;
    }
  }
  if (!t.contentUri.empty())
  {
    j["content"] = { { "uri", t.contentUri } };
  }
  if (!t.children.empty())
  {
    json children = json::array();
    for (const Tile& c : t.children)
    {
      if (c.geometricError > t.geometricError)
      {
        throw Error("tileset: a child's geometric error (" + std::to_string(c.geometricError) +
          ") exceeds its parent's (" + std::to_string(t.geometricError) + ")");
      }
      children.push_back(tileJson(c, false, options));
    }
    j["children"] = children;
  }
  return j;
}
} // namespace

TileBox boxAround(const std::vector<Vec3>& points, const Vec3& origin)
{
  TileBox b;
  if (points.empty())
  {
    return b;
  }
  Vec3 lo = points[0] - origin, hi = lo;
  for (const Vec3& p : points)
  {
    lo = lo.cwiseMin(p - origin);
    hi = hi.cwiseMax(p - origin);
  }
  b.center = 0.5 * (lo + hi);
  const Vec3 half = (0.5 * (hi - lo)).cwiseMax(Vec3::Constant(0.001));
  b.halfAxes = half.asDiagonal();
  return b;
}

Transform4 identityTransform()
{
  return { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
}

Transform4 translationTransform(const Vec3& t)
{
  Transform4 m = identityTransform();
  m[12] = t.x();
  m[13] = t.y();
  m[14] = t.z();
  return m;
}

std::string tilesetJson(const Tile& root, const TilesetOptions& options)
{
  double error = options.geometricError;
  if (!(error > 0))
  {
    error = 2.0 * root.box.halfAxes.colwise().norm().norm();
  }
  if (error < root.geometricError)
  {
    error = root.geometricError;
  }
  json doc = { { "asset", { { "version", "1.1" }, { "generator", options.generator } } },
    { "geometricError", error }, { "root", tileJson(root, true, options) } };
  return doc.dump(1);
}

void writeTileset(const Tile& root, const TilesetOptions& options, const std::string& path)
{
  const std::string text = tilesetJson(root, options);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    if (!f)
    {
      throw Error("tileset: cannot write '" + path + "'");
    }
    f << text << '\n';
    f.close();
    if (!f)
    {
      std::remove(tmp.c_str());
      throw Error("tileset: writing '" + path + "' failed (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    throw Error("tileset: cannot rename the temporary to '" + path + "'");
  }
}
} // namespace um
