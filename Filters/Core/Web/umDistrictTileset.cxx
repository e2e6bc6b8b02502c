// The district quadtree: weld, decimate with the outer seams locked, measure, write.
#include "umDistrictTileset.h"

#include "umHausdorff.h"
#include "umTriangleBVH.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>

namespace um
{
namespace
{
/// Integer cell of a point on a grid of `cell`: points within `cell` of each other are in the
/// same or neighbouring cells.
struct CellKey
{
  std::int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CellHash
{
  std::size_t operator()(const CellKey& k) const
  {
    return static_cast<std::size_t>(k.x * 73856093LL ^ k.y * 19349663LL ^ k.z * 83492791LL);
  }
};

/// A set of points found again within a tolerance (first one inserted wins).
class PointIndex
{
public:
  explicit PointIndex(double tolerance)
    : Tol(std::max(tolerance, 1e-12))
  {
  }
  CellKey key(const Vec3& p) const
  {
    return { static_cast<std::int64_t>(std::floor(p.x() / Tol)),
      static_cast<std::int64_t>(std::floor(p.y() / Tol)),
      static_cast<std::int64_t>(std::floor(p.z() / Tol)) };
  }
  /// The id of a stored point within the tolerance of p, or -1.
  std::int64_t find(const Vec3& p) const
  {
    const CellKey c = key(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz)
        {
          auto it = Cells.find({ c.x + dx, c.y + dy, c.z + dz });
          if (it == Cells.end())
            continue;
          for (const auto& e : it->second)
            if ((Points[e] - p).norm() <= Tol)
              return Ids[e];
        }
    return -1;
  }
  void insert(const Vec3& p, std::int64_t id)
  {
    Cells[key(p)].push_back(Points.size());
    Points.push_back(p);
    Ids.push_back(id);
  }

private:
  double Tol;
  std::unordered_map<CellKey, std::vector<std::size_t>, CellHash> Cells;
  std::vector<Vec3> Points;
  std::vector<std::int64_t> Ids;
};

/// The children's meshes as one, vertices of different children within `tolerance` welded;
/// faces that collapse in the weld are dropped.
TriangleMesh weld(const std::vector<const TriangleMesh*>& parts, double tolerance)
{
  TriangleMesh out;
  PointIndex index(tolerance);
  for (const TriangleMesh* m : parts)
  {
    std::vector<std::int32_t> map(m->points.size());
    for (std::size_t v = 0; v < m->points.size(); ++v)
    {
      const std::int64_t found = index.find(m->points[v]);
      if (found >= 0)
      {
        map[v] = static_cast<std::int32_t>(found);
        continue;
      }
      map[v] = static_cast<std::int32_t>(out.points.size());
      index.insert(m->points[v], map[v]);
      out.points.push_back(m->points[v]);
    }
    for (const Tri& t : m->triangles)
    {
      const Tri w = { map[t[0]], map[t[1]], map[t[2]] };
      if (w[0] != w[1] && w[1] != w[2] && w[0] != w[2])
        out.triangles.push_back(w);
    }
  }
  return out;
}

TriangleMesh concatenate(const std::vector<const TriangleMesh*>& parts)
{
  TriangleMesh out;
  for (const TriangleMesh* m : parts)
  {
    const auto base = static_cast<std::int32_t>(out.points.size());
    out.points.insert(out.points.end(), m->points.begin(), m->points.end());
    for (const Tri& t : m->triangles)
      out.triangles.push_back({ t[0] + base, t[1] + base, t[2] + base });
  }
  return out;
}

/// Axis-aligned box of points (minus the origin) and of other boxes.
TileBox unionBox(const std::vector<Vec3>& points, const Vec3& origin,
  const std::vector<const TileBox*>& boxes, double minHalf)
{
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : points)
  {
    lo = lo.cwiseMin(p - origin);
    hi = hi.cwiseMax(p - origin);
  }
  for (const TileBox* b : boxes)
  {
    const Vec3 half = b->halfAxes.cwiseAbs().rowwise().sum();
    lo = lo.cwiseMin(b->center - half);
    hi = hi.cwiseMax(b->center + half);
  }
  TileBox box;
  box.center = 0.5 * (lo + hi);
  const Vec3 half = (0.5 * (hi - lo)).cwiseMax(Vec3::Constant(minHalf));
  box.halfAxes = half.asDiagonal();
  return box;
}

/// Mean edge length of an equilateral triangulation of the mesh's area with `faces` triangles.
double meanEdgeAt(const TriangleMesh& m, std::int64_t faces)
{
  double area = 0;
  for (const Tri& t : m.triangles)
    area += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
  return std::sqrt(
    4 * area / (std::sqrt(3.0) * static_cast<double>(std::max<std::int64_t>(faces, 1))));
}

/// Drops the faces of the connected pieces (faces joined through shared vertices) whose
/// bounding-box diagonal is below `minDiagonal`; points stay (indices unchanged). Returns the
/// number of faces dropped (none when every piece is small).
std::size_t dropSmallPieces(TriangleMesh& m, double minDiagonal)
{
  std::vector<std::int32_t> parent(m.points.size());
  for (std::size_t v = 0; v < parent.size(); ++v)
    parent[v] = static_cast<std::int32_t>(v);
  const auto root = [&](std::int32_t v)
  {
    while (parent[v] != v)
      v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Tri& t : m.triangles)
  {
    parent[root(t[0])] = root(t[1]);
    parent[root(t[1])] = root(t[2]);
  }
  std::vector<Vec3> lo(m.points.size(), Vec3::Constant(1e300)),
    hi(m.points.size(), Vec3::Constant(-1e300));
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t r = root(t[0]);
      lo[r] = lo[r].cwiseMin(m.points[t[k]]);
      hi[r] = hi[r].cwiseMax(m.points[t[k]]);
    }
  std::vector<Tri> kept;
  kept.reserve(m.triangles.size());
  for (const Tri& t : m.triangles)
  {
    const std::int32_t r = root(t[0]);
    if ((hi[r] - lo[r]).norm() >= minDiagonal)
      kept.push_back(t);
  }
  if (kept.empty())
    return 0; // a node of small pieces only keeps them (it must show something)
  const std::size_t dropped = m.triangles.size() - kept.size();
  m.triangles = std::move(kept);
  return dropped;
}

struct Node
{
  int level = 0, i = 0, j = 0;
  TriangleMesh mesh;
  std::vector<std::size_t> leaves;   // indices into the leaf list
  std::vector<std::size_t> children; // indices into the previous level's nodes
  Tile tile;                         // box, error, uri; children filled at the end
  std::size_t report = 0;            // index into DistrictResult::nodes
};
} // namespace

DistrictResult buildDistrictTileset(
  const std::vector<DistrictLeaf>& leaves, const DistrictOptions& options, const std::string& dir)
{
  if (leaves.empty())
    throw Error("district tileset: no tiles");
  if (!(options.parentKeep > 0 && options.parentKeep < 1))
    throw Error("district tileset: parentKeep must be in (0, 1)");
  const auto say = [&](const std::string& s)
  {
    if (options.log)
      options.log(s);
  };
  std::map<std::pair<int, int>, std::size_t> cells;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  int maxCell = 0;
  for (std::size_t k = 0; k < leaves.size(); ++k)
  {
    const DistrictLeaf& l = leaves[k];
    if (l.i < 0 || l.j < 0)
      throw Error("district tileset: a tile has a negative cell");
    if (!cells.emplace(std::make_pair(l.i, l.j), k).second)
      throw Error("district tileset: tile (" + std::to_string(l.i) + ", " + std::to_string(l.j) +
        ") given twice");
    if (l.mesh.triangles.empty())
      throw Error("district tileset: tile (" + std::to_string(l.i) + ", " + std::to_string(l.j) +
        ") has no faces");
    for (const Vec3& p : l.mesh.points)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    maxCell = std::max({ maxCell, l.i, l.j });
  }
  DistrictResult result;
  result.origin = std::isnan(options.origin.x()) ? Vec3(0.5 * (lo + hi)) : options.origin;
  const Vec3 origin = result.origin;
  // Before any file: an unknown CRS leaves nothing behind.
  TilesetOptions tilesetOptions;
  tilesetOptions.generator = options.glb.generator;
  tilesetOptions.rootTransform =
    options.epsg > 0 ? localFrameToEcef(options.epsg, origin) : translationTransform(origin);
  int levels = 1;
  while ((1 << (levels - 1)) <= maxCell)
    ++levels;
  result.levels = levels;

  GlbOptions glb = options.glb;
  glb.originMode = GlbOrigin::Dropped;
  glb.origin = origin;
  DistanceOptions distance;
  distance.threads = options.threads;
  const double minHalf = 1e-3;

  auto writeNode = [&](Node& n)
  {
    DistrictNode r;
    r.level = n.level;
    r.i = n.i;
    r.j = n.j;
    r.faces = n.mesh.triangles.size();
    r.leavesCovered = n.leaves.size();
    r.uri = "t" + std::to_string(n.level) + "_" + std::to_string(n.i) + "_" + std::to_string(n.j) +
      ".glb";
    GlbMesh g;
    g.mesh = n.mesh;
    if (options.normals)
      g.normals = vertexNormals(n.mesh);
    r.bytes = writeGlb(g, glb, dir + "/" + r.uri).bytes;
    result.bytes += r.bytes;
    r.measuredError = n.tile.geometricError;
    n.tile.contentUri = r.uri;
    n.report = result.nodes.size();
    result.nodes.push_back(r);
  };

  // Level 0: the leaves as they are.
  std::vector<std::vector<Node>> tree(1);
  for (const auto& cell : cells)
  {
    Node n;
    n.i = cell.first.first;
    n.j = cell.first.second;
    n.mesh = leaves[cell.second].mesh;
    n.leaves = { cell.second };
    n.tile.box = unionBox(n.mesh.points, origin, {}, minHalf);
    writeNode(n);
    result.nodes.back().geometricError = 0;
    tree[0].push_back(std::move(n));
  }
  say(
    "district: " + std::to_string(leaves.size()) + " tiles, " + std::to_string(levels) + " levels");

  for (int level = 1; level < levels; ++level)
  {
    std::vector<Node>& below = tree[level - 1];
    std::map<std::pair<int, int>, std::vector<std::size_t>> groups;
    for (std::size_t c = 0; c < below.size(); ++c)
      groups[{ below[c].i >> 1, below[c].j >> 1 }].push_back(c);
    // Which parent each welded position belongs to: a vertex also used by another parent's
    // children lies on a seam between two parents of this level and is locked.
    PointIndex owner(options.weldTolerance);
    std::vector<int> ownerParent;
    {
      int p = 0;
      for (const auto& g : groups)
      {
        for (std::size_t c : g.second)
          for (const Vec3& v : below[c].mesh.points)
          {
            const std::int64_t id = owner.find(v);
            if (id < 0)
            {
              owner.insert(v, static_cast<std::int64_t>(ownerParent.size()));
              ownerParent.push_back(p);
            }
            else if (ownerParent[id] != p)
              ownerParent[id] = -1; // shared by two parents
          }
        ++p;
      }
    }
    std::vector<Node> nodes;
    int p = 0;
    for (const auto& g : groups)
    {
      Node n;
      n.level = level;
      n.i = g.first.first;
      n.j = g.first.second;
      n.children = g.second;
      std::vector<const TriangleMesh*> parts;
      std::size_t childFaces = 0;
      for (std::size_t c : g.second)
      {
        parts.push_back(&below[c].mesh);
        childFaces += below[c].mesh.triangles.size();
        n.leaves.insert(n.leaves.end(), below[c].leaves.begin(), below[c].leaves.end());
      }
      TriangleMesh merged = weld(parts, options.weldTolerance);
      DecimateOptions d = options.decimate;
      d.threads = options.threads;
      d.targetFaces = static_cast<std::int64_t>(std::llround(options.parentKeep * childFaces));
      std::size_t dropped = 0;
      if (options.dropPieces > 0)
        dropped = dropSmallPieces(merged, options.dropPieces * meanEdgeAt(merged, d.targetFaces));
      d.lockedMask.assign(merged.points.size(), 0);
      std::size_t locked = 0;
      for (std::size_t v = 0; v < merged.points.size(); ++v)
        if (options.lockSeams && ownerParent[owner.find(merged.points[v])] != p)
        {
          d.lockedMask[v] = 1;
          ++locked;
        }
      // Error against the leaves it covers, both ways.
      std::vector<const TriangleMesh*> covered;
      for (std::size_t l : n.leaves)
        covered.push_back(&leaves[l].mesh);
      const TriangleMesh leafUnion = concatenate(covered);
      const TriangleBVH leafBVH(leafUnion, 4, options.threads);
      const auto errorOf = [&](const TriangleMesh& m)
      {
        return std::max(oneSidedDistance(m, leafBVH, distance).stats.max,
          oneSidedDistance(leafUnion, m, distance).stats.max);
      };

      DecimateResult decimated = decimate(merged, d);
      double measured = errorOf(decimated.mesh);
      std::string retried;
      if (decimated.targetNotReached)
      {
        // A stalled run's last collapses are the ones the rules let through when nothing else
        // is left, and they move vertices far: retries, then the fewest faces within the error
        // budget (a quadtree level may double its children's error), else the most accurate.
        double childError = 0;
        for (std::size_t c : g.second)
          childError = std::max(childError, below[c].tile.geometricError);
        const double budget = options.stallErrorGrowth * childError;
        struct Candidate
        {
          DecimateResult result;
          double error;
          const char* what;
        };
        std::vector<Candidate> candidates;
        const std::size_t stalledFaces = decimated.mesh.triangles.size();
        candidates.push_back({ std::move(decimated), measured, "stalled" });
        const auto backedOff = static_cast<std::int64_t>(
          std::llround(options.stallBackoff * static_cast<double>(stalledFaces)));
        if (options.stallBackoff > 1 &&
          backedOff < static_cast<std::int64_t>(merged.triangles.size()))
        {
          DecimateOptions b = d;
          b.targetFaces = backedOff;
          DecimateResult r = decimate(merged, b);
          const double e = errorOf(r.mesh);
          candidates.push_back({ std::move(r), e, "backed off" });
        }
        if (options.relaxStalled)
        {
          DecimateOptions r = d;
          r.preventNonManifold = false;
          r.preserveTopology = false;
          DecimateResult x = decimate(merged, r);
          const double e = errorOf(x.mesh);
          candidates.push_back({ std::move(x), e, "relaxed" });
        }
        std::size_t best = 0;
        const auto faces = [&](std::size_t k)
        { return candidates[k].result.mesh.triangles.size(); };
        for (std::size_t k = 1; k < candidates.size(); ++k)
        {
          const bool inK = candidates[k].error <= budget, inBest = candidates[best].error <= budget;
          if (inK && inBest ? faces(k) < faces(best)
                            : inK ||
                (!inBest &&
                  (candidates[k].error < candidates[best].error ||
                    (candidates[k].error == candidates[best].error && faces(k) < faces(best)))))
            best = k;
        }
        retried = "; budget " + std::to_string(budget);
        for (const Candidate& c : candidates)
          retried += std::string("; ") + c.what + " " +
            std::to_string(c.result.mesh.triangles.size()) + " faces, error " +
            std::to_string(c.error);
        retried += std::string(", ") + candidates[best].what + " kept";
        decimated = std::move(candidates[best].result);
        measured = candidates[best].error;
      }
      n.mesh = std::move(decimated.mesh);
      ++p;
      double error = measured;
      std::vector<const TileBox*> childBoxes;
      for (std::size_t c : g.second)
      {
        error = std::max(error, below[c].tile.geometricError);
        childBoxes.push_back(&below[c].tile.box);
      }
      n.tile.box = unionBox(n.mesh.points, origin, childBoxes, minHalf);
      n.tile.geometricError = measured;
      writeNode(n);
      n.tile.geometricError = error;
      result.nodes.back().geometricError = error;
      say("district: level " + std::to_string(level) + " (" + std::to_string(n.i) + ", " +
        std::to_string(n.j) + "): " + std::to_string(g.second.size()) + " children, " +
        std::to_string(childFaces) + " -> " + std::to_string(n.mesh.triangles.size()) + " faces (" +
        std::to_string(locked) + " seam vertices locked, " + std::to_string(dropped) +
        " faces of small pieces dropped" + retried +
        (decimated.targetNotReached
            ? "; target not reached, rejected: link " + std::to_string(decimated.rejectedLink) +
              ", topology " + std::to_string(decimated.rejectedTopology) + ", normal " +
              std::to_string(decimated.rejectedNormal) + ", quality " +
              std::to_string(decimated.rejectedQuality)
            : std::string()) +
        "), error " + std::to_string(measured));
      nodes.push_back(std::move(n));
    }
    tree.push_back(std::move(nodes));
  }

  // The Tile tree, from the leaves up (children copied into their parents).
  for (int level = 1; level < levels; ++level)
    for (Node& n : tree[level])
      for (std::size_t c : n.children)
        n.tile.children.push_back(tree[level - 1][c].tile);
  if (tree.back().size() != 1)
    throw Error("district tileset: internal error, the quadtree has several roots");
  result.root = tree.back()[0].tile;
  writeTileset(result.root, tilesetOptions, dir + "/tileset.json");
  return result;
}
} // namespace um
