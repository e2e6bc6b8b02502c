#include "umTileSeam.h"

#include "umKdTree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace um
{
namespace tiles
{
namespace
{
std::uint64_t edgeKey(std::int32_t a, std::int32_t b)
{
  if (a > b)
    std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

struct EdgeUse
{
  int count = 0;
  std::int32_t from = 0, to = 0; // as in the first face that used it
};

// Every edge once, by key, with its uses (a sorted array: no node per edge, as a hash map had).
std::vector<std::pair<std::uint64_t, EdgeUse>> edgeUses(const TriangleMesh& m)
{
  std::vector<std::pair<std::uint64_t, std::uint32_t>> half; // key, 3 * face + k
  half.reserve(m.triangles.size() * 3);
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      half.emplace_back(edgeKey(m.triangles[f][k], m.triangles[f][(k + 1) % 3]),
        static_cast<std::uint32_t>(3 * f + k));
  std::sort(half.begin(), half.end());
  std::vector<std::pair<std::uint64_t, EdgeUse>> e;
  e.reserve(half.size() / 2 + 1);
  for (std::size_t h = 0; h < half.size(); ++h)
  {
    if (h > 0 && half[h].first == half[h - 1].first)
    {
      ++e.back().second.count;
      continue;
    }
    const Tri& t = m.triangles[half[h].second / 3];
    const int k = static_cast<int>(half[h].second % 3);
    EdgeUse u;
    u.count = 1;
    u.from = t[k]; // as in the first face that used it
    u.to = t[(k + 1) % 3];
    e.emplace_back(half[h].first, u);
  }
  return e;
}

/// The seam planes of a vertex as plane values (NaN when not on one).
struct PlaneOf
{
  double x = std::numeric_limits<double>::quiet_NaN();
  double y = std::numeric_limits<double>::quiet_NaN();
  int bits = 0;
};

PlaneOf planeOf(const Tiling& t, const Vec3& p)
{
  PlaneOf r;
  r.bits = seamPlanes(t, p, &r.x, &r.y);
  return r;
}

bool commonPlane(const PlaneOf& a, const PlaneOf& b)
{
  return ((a.bits & 1) && (b.bits & 1) && a.x == b.x) ||
    ((a.bits & 2) && (b.bits & 2) && a.y == b.y);
}

// Removes the faces whose three vertices lie on one seam plane; returns how many.
std::size_t dropInPlaneFaces(TriangleMesh& mesh, const Tiling& tiling)
{
  std::vector<Tri> kept;
  kept.reserve(mesh.triangles.size());
  for (const Tri& t : mesh.triangles)
  {
    const PlaneOf a = planeOf(tiling, mesh.points[t[0]]), b = planeOf(tiling, mesh.points[t[1]]),
                  c = planeOf(tiling, mesh.points[t[2]]);
    const bool inX = (a.bits & 1) && (b.bits & 1) && (c.bits & 1) && a.x == b.x && b.x == c.x;
    const bool inY = (a.bits & 2) && (b.bits & 2) && (c.bits & 2) && a.y == b.y && b.y == c.y;
    if (!inX && !inY)
      kept.push_back(t);
  }
  const std::size_t dropped = mesh.triangles.size() - kept.size();
  mesh.triangles.swap(kept);
  return dropped;
}

// Ear clipping of one loop; new triangles go to `out`, their edges into
// `edges`.
bool fillLoop(const std::vector<std::int32_t>& loop, const std::vector<Vec3>& pts,
  std::unordered_set<std::uint64_t>& edges, std::vector<Tri>& out,
  std::set<std::array<std::int32_t, 3>>& made)
{
  std::vector<std::int32_t> v = loop;
  Vec3 n = Vec3::Zero();
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    const Vec3& a = pts[v[i]];
    const Vec3& b = pts[v[(i + 1) % v.size()]];
    n += a.cross(b);
  }
  if (n.norm() == 0)
    n = Vec3(0, 0, 1);
  n.normalize();
  Vec3 u = std::abs(n.x()) < 0.9 ? n.cross(Vec3(1, 0, 0)) : n.cross(Vec3(0, 1, 0));
  u.normalize();
  const Vec3 w = n.cross(u);
  auto p2 = [&](std::int32_t id) { return Eigen::Vector2d(pts[id].dot(u), pts[id].dot(w)); };
  auto cross2 = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b)
  { return a.x() * b.y() - a.y() * b.x(); };
  std::size_t start = 0;
  while (v.size() > 3)
  {
    const std::size_t m = v.size();
    const bool full = m <= 64;
    std::size_t best = m, fallback = m;
    double bestLen = 1e300, fallbackLen = 1e300;
    for (std::size_t s = 0; s < m; ++s)
    {
      const std::size_t i = (start + s) % m;
      const std::int32_t a = v[(i + m - 1) % m], b = v[i], c = v[(i + 1) % m];
      if (a == c || edges.count(edgeKey(a, c)))
        continue;
      std::array<std::int32_t, 3> tri{ a, b, c };
      std::sort(tri.begin(), tri.end());
      if (made.count(tri))
        continue;
      const double len = (pts[a] - pts[c]).squaredNorm();
      if (len < fallbackLen)
      {
        fallbackLen = len;
        fallback = i;
      }
      const Eigen::Vector2d A = p2(a), B = p2(b), C = p2(c);
      const double area = cross2(B - A, C - B);
      if (!(area > 0))
        continue;
      bool empty = true;
      for (std::size_t k = 0; k < m && empty; ++k)
      {
        const std::int32_t q = v[k];
        if (q == a || q == b || q == c || pts[q] == pts[a] || pts[q] == pts[b] || pts[q] == pts[c])
          continue;
        const Eigen::Vector2d Q = p2(q);
        if (cross2(B - A, Q - A) > 0 && cross2(C - B, Q - B) > 0 && cross2(A - C, Q - C) > 0)
          empty = false;
      }
      if (!empty)
        continue;
      if (len < bestLen)
      {
        bestLen = len;
        best = i;
      }
      if (!full)
        break;
    }
    const std::size_t i = best < m ? best : fallback;
    if (i >= m)
      return false; // every diagonal is already an edge: leave the rest open
    const std::int32_t a = v[(i + m - 1) % m], b = v[i], c = v[(i + 1) % m];
    std::array<std::int32_t, 3> key{ a, b, c };
    std::sort(key.begin(), key.end());
    made.insert(key);
    out.push_back(Tri{ a, b, c });
    edges.insert(edgeKey(a, b));
    edges.insert(edgeKey(b, c));
    edges.insert(edgeKey(a, c));
    v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
    start = i % v.size();
  }
  // The last three may close a triangle another loop made already (two gaps meeting at a tile
  // corner): never add a face twice.
  std::array<std::int32_t, 3> key{ v[0], v[1], v[2] };
  std::sort(key.begin(), key.end());
  if (!made.insert(key).second)
    return true;
  out.push_back(Tri{ v[0], v[1], v[2] });
  edges.insert(edgeKey(v[0], v[1]));
  edges.insert(edgeKey(v[1], v[2]));
  edges.insert(edgeKey(v[0], v[2]));
  return true;
}
} // namespace

int seamPlanes(const Tiling& t, const Vec3& p, double* x, double* y)
{
  int bits = 0;
  const long i = std::lround((p.x() - t.originX) / t.size);
  if (i >= 1 && i <= t.nx - 1 && p.x() == t.planeX(static_cast<int>(i)))
  {
    bits |= 1;
    if (x)
      *x = t.planeX(static_cast<int>(i));
  }
  const long j = std::lround((p.y() - t.originY) / t.size);
  if (j >= 1 && j <= t.ny - 1 && p.y() == t.planeY(static_cast<int>(j)))
  {
    bits |= 2;
    if (y)
      *y = t.planeY(static_cast<int>(j));
  }
  return bits;
}

std::size_t countSeamBoundaryEdges(const TriangleMesh& mesh, const Tiling& tiling)
{
  std::size_t n = 0;
  for (const auto& kv : edgeUses(mesh))
  {
    if (kv.second.count == 1 &&
      commonPlane(
        planeOf(tiling, mesh.points[kv.second.from]), planeOf(tiling, mesh.points[kv.second.to])))
      ++n;
  }
  return n;
}

ZipReport zipSeams(TriangleMesh& mesh, std::vector<int>& vertexTile, const Tiling& tiling,
  const ZipOptions& options, std::vector<std::vector<std::uint8_t>*> keep,
  std::vector<std::int32_t>* newIndex)
{
  ZipReport report;
  const std::size_t nv = mesh.points.size();
  if (vertexTile.size() != nv)
    throw Error("zipSeams: vertexTile has " + std::to_string(vertexTile.size()) + " entries for " +
      std::to_string(nv) + " vertices");

  // 0. Faces lying in a seam plane (a locked decimation makes them from three seam vertices, on
  // either side) are fins across the gap, not surface: they go, and the gap fill below makes
  // the plane's faces anew from both cuts, so no plane edge collects faces of both tiles.
  report.duplicateFaces += dropInPlaneFaces(mesh, tiling);
  // 1. Seam boundary vertices.
  std::vector<std::int32_t> seam;
  std::vector<PlaneOf> planes(nv);
  std::vector<int> seamDegree;
  {
    std::vector<char> isSeam(nv, 0);
    seamDegree.assign(nv, 0);
    for (const auto& kv : edgeUses(mesh))
    {
      const EdgeUse& e = kv.second;
      if (e.count != 1)
        continue;
      const PlaneOf a = planeOf(tiling, mesh.points[e.from]),
                    b = planeOf(tiling, mesh.points[e.to]);
      if (commonPlane(a, b))
      {
        isSeam[e.from] = isSeam[e.to] = 1;
        ++seamDegree[e.from];
        ++seamDegree[e.to];
        planes[e.from] = a;
        planes[e.to] = b;
      }
    }
    for (std::size_t i = 0; i < nv; ++i)
      if (isSeam[i])
        seam.push_back(static_cast<std::int32_t>(i));
  }
  report.seamVertices = seam.size();

  // 2. Weld mutual nearest neighbours across tiles.
  std::vector<std::int32_t> rep(nv);
  for (std::size_t i = 0; i < nv; ++i)
    rep[i] = static_cast<std::int32_t>(i);
  if (!seam.empty() && options.weldTolerance > 0)
  {
    std::vector<Vec3> sp(seam.size());
    for (std::size_t k = 0; k < seam.size(); ++k)
      sp[k] = mesh.points[seam[k]];
    KdTree tree(sp);
    // best[k]: per other tile, the nearest candidate (tile, index in seam,
    // squared distance)
    struct Cand
    {
      int tile;
      std::size_t k;
      double d2;
    };
    // Union-find over seam indices; each group remembers its tiles.
    std::vector<std::size_t> parent(seam.size());
    std::vector<std::vector<int>> groupTiles(seam.size());
    for (std::size_t k = 0; k < seam.size(); ++k)
    {
      parent[k] = k;
      groupTiles[k] = { vertexTile[seam[k]] };
    }
    auto find = [&](std::size_t k)
    {
      while (parent[k] != k)
      {
        parent[k] = parent[parent[k]];
        k = parent[k];
      }
      return k;
    };
    // Round 0: every seam vertex, the weld tolerance. Round 1: the chain ends
    // left alone (where a trimmed border meets the seam, jagged by a cell),
    // four times the tolerance.
    std::vector<std::size_t> members(seam.size(), 1);
    for (int round = 0; round < 2; ++round)
    {
      const double radius =
        round == 0 ? options.weldTolerance : options.endFactor * options.weldTolerance;
      auto active = [&](std::size_t k)
      { return round == 0 || (seamDegree[seam[k]] == 1 && members[find(k)] == 1); };
      std::vector<std::vector<Cand>> best(seam.size());
      std::vector<std::pair<std::uint32_t, double>> found;
      for (std::size_t k = 0; k < seam.size(); ++k)
      {
        if (!active(k))
          continue;
        tree.radius(sp[k], radius, found);
        for (const auto& f : found)
        {
          const std::size_t q = f.first;
          if (!active(q) || vertexTile[seam[q]] == vertexTile[seam[k]] ||
            !commonPlane(planes[seam[q]], planes[seam[k]]))
            continue;
          auto it = std::find_if(best[k].begin(), best[k].end(),
            [&](const Cand& c) { return c.tile == vertexTile[seam[q]]; });
          if (it == best[k].end())
            best[k].push_back({ vertexTile[seam[q]], q, f.second });
          else if (f.second < it->d2 || (f.second == it->d2 && q < it->k))
            *it = { vertexTile[seam[q]], q, f.second };
        }
      }
      for (std::size_t k = 0; k < seam.size(); ++k)
      {
        for (const Cand& c : best[k])
        {
          if (c.k < k)
            continue; // each pair once
          const auto& back = best[c.k];
          auto it = std::find_if(
            back.begin(), back.end(), [&](const Cand& b) { return b.tile == vertexTile[seam[k]]; });
          if (it == back.end() || it->k != k)
            continue;
          std::size_t ra = find(k), rb = find(c.k);
          if (ra == rb)
            continue;
          bool clash = false;
          for (int ta : groupTiles[ra])
            for (int tb : groupTiles[rb])
              clash = clash || ta == tb;
          if (clash)
            continue;
          if (rb < ra)
            std::swap(ra, rb);
          parent[rb] = ra;
          groupTiles[ra].insert(groupTiles[ra].end(), groupTiles[rb].begin(), groupTiles[rb].end());
          members[ra] += members[rb];
        }
      }
    }
    // Representative: the member on most planes, then the lowest index.
    std::vector<std::size_t> chosen(seam.size(), std::numeric_limits<std::size_t>::max());
    auto bitsOf = [&](std::size_t k)
    { return __builtin_popcount(static_cast<unsigned>(planes[seam[k]].bits)); };
    for (std::size_t k = 0; k < seam.size(); ++k)
    {
      const std::size_t r = find(k);
      if (chosen[r] == std::numeric_limits<std::size_t>::max() || bitsOf(k) > bitsOf(chosen[r]))
        chosen[r] = k;
    }
    for (std::size_t k = 0; k < seam.size(); ++k)
    {
      rep[seam[k]] = seam[chosen[find(k)]];
    }
  }
  // Compact.
  {
    std::vector<std::int32_t> newId(nv, -1);
    std::int32_t next = 0;
    for (std::size_t i = 0; i < nv; ++i)
      if (rep[i] == static_cast<std::int32_t>(i))
        newId[i] = next++;
    report.welded = nv - static_cast<std::size_t>(next);
    std::vector<Vec3> pts(static_cast<std::size_t>(next));
    std::vector<int> tiles(static_cast<std::size_t>(next));
    std::vector<std::vector<std::uint8_t>> kept(
      keep.size(), std::vector<std::uint8_t>(static_cast<std::size_t>(next)));
    std::vector<PlaneOf> pl(static_cast<std::size_t>(next));
    for (std::size_t i = 0; i < nv; ++i)
    {
      if (newId[i] < 0)
        continue;
      pts[newId[i]] = mesh.points[i];
      tiles[newId[i]] = vertexTile[i];
      pl[newId[i]] = planes[i];
      for (std::size_t a = 0; a < keep.size(); ++a)
        kept[a][newId[i]] = (*keep[a])[i];
    }
    // A welded vertex keeps a lock or feature flag if any member had it.
    for (std::size_t i = 0; i < nv; ++i)
      for (std::size_t a = 0; a < keep.size(); ++a)
        kept[a][newId[rep[i]]] = std::max(kept[a][newId[rep[i]]], (*keep[a])[i]);
    std::vector<Tri> tris;
    tris.reserve(mesh.triangles.size());
    for (Tri t : mesh.triangles)
    {
      for (std::int32_t& v : t)
        v = newId[rep[v]];
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        tris.push_back(t);
    }
    {
      // Two tiles may both have a face lying in the seam plane (a locked decimation can make
      // one from three seam vertices); welded, they coincide. Both go: the gap fill below then
      // closes what they covered once.
      std::vector<std::array<std::int32_t, 3>> sorted;
      sorted.reserve(tris.size());
      for (const Tri& t : tris)
      {
        std::array<std::int32_t, 3> key{ t[0], t[1], t[2] };
        std::sort(key.begin(), key.end());
        sorted.push_back(key);
      }
      std::vector<std::array<std::int32_t, 3>> byKey = sorted;
      std::sort(byKey.begin(), byKey.end());
      std::vector<Tri> unique;
      unique.reserve(tris.size());
      for (std::size_t f = 0; f < tris.size(); ++f)
      {
        const Tri& t = tris[f];
        const auto range = std::equal_range(byKey.begin(), byKey.end(), sorted[f]);
        if (range.second - range.first == 1)
          unique.push_back(t);
        else
          ++report.duplicateFaces;
      }
      tris.swap(unique);
    }
    if (newIndex)
    {
      newIndex->resize(nv);
      for (std::size_t i = 0; i < nv; ++i)
        (*newIndex)[i] = newId[rep[i]];
    }
    mesh.points.swap(pts);
    mesh.triangles.swap(tris);
    vertexTile.swap(tiles);
    for (std::size_t a = 0; a < keep.size(); ++a)
      keep[a]->swap(kept[a]);
    planes.swap(pl);
  }
  // A weld moves a vertex to its group's representative, which may lie on more planes (a
  // tile corner): a face of one tile can then lie in a seam plane although it did not before,
  // a fin that would give a third face to a plane edge. It goes too; the fill remakes it.
  report.duplicateFaces += dropInPlaneFaces(mesh, tiling);

  // 3. Loops of the remaining seam boundary edges, reversed. A weld between two
  // gaps leaves a vertex with two fans (one per tile) and two loop edges out of
  // it: each gap must be its own loop (a disk), so there the loop leaves by the
  // edge that is NOT the next boundary edge around the vertex's own fan. Where
  // more fans meet (tile corners) the next edge is the first met turning
  // clockwise from the way back, seen from the surface normal (the gap is on
  // the left of its loop).
  const auto uses = edgeUses(mesh);
  std::unordered_set<std::uint64_t> edges;
  edges.reserve(uses.size() * 2);
  std::unordered_map<std::uint64_t, std::int32_t> faceOf; // directed half-edge -> face
  faceOf.reserve(mesh.triangles.size() * 3);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
  {
    const Tri& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k)
      faceOf[(static_cast<std::uint64_t>(t[k]) << 32) |
        static_cast<std::uint32_t>(t[(k + 1) % 3])] = static_cast<std::int32_t>(f);
  }
  auto directed = [](std::int32_t a, std::int32_t b)
  { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); };
  std::vector<std::uint64_t> loopEdges; // v -> u for a boundary half-edge u -> v
  std::unordered_map<std::int32_t, std::vector<std::int32_t>> out;
  for (const auto& kv : uses)
  {
    edges.insert(kv.first);
    const EdgeUse& e = kv.second;
    if (e.count == 1 && commonPlane(planes[e.from], planes[e.to]))
    {
      loopEdges.push_back(directed(e.to, e.from));
      out[e.to].push_back(e.from);
    }
  }
  std::sort(loopEdges.begin(),
    loopEdges.end()); // deterministic whatever the hash map's order
  for (auto& kv : out)
    std::sort(kv.second.begin(), kv.second.end());
  // The boundary edge after u -> v around v's own fan (turning through the
  // faces).
  auto fanSuccessor = [&](std::int32_t u, std::int32_t v) -> std::int32_t
  {
    auto it = faceOf.find(directed(v, u));
    for (int guard = 0; it != faceOf.end() && guard < 4096; ++guard)
    {
      const Tri& t = mesh.triangles[it->second];
      const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
      const std::int32_t p = t[(k + 2) % 3]; // the half-edge p -> v ends at v
      auto twin = faceOf.find(directed(v, p));
      if (twin == faceOf.end())
        return p;
      it = twin;
    }
    return -1;
  };
  auto normalAt = [&](std::int32_t v)
  {
    Vec3 n = Vec3::Zero();
    for (const Tri& t : mesh.triangles) // rare (tile corners): a scan is acceptable
      if (t[0] == v || t[1] == v || t[2] == v)
        n += (mesh.points[t[1]] - mesh.points[t[0]]).cross(mesh.points[t[2]] - mesh.points[t[0]]);
    return n;
  };
  auto choose = [&](std::int32_t u, std::int32_t v, const std::vector<std::int32_t>& cands)
  {
    if (cands.size() == 1)
      return cands[0];
    const std::int32_t fan = fanSuccessor(u, v);
    if (cands.size() == 2 && (cands[0] == fan || cands[1] == fan))
      return cands[0] == fan ? cands[1] : cands[0];
    Vec3 n = normalAt(v);
    if (n.norm() == 0)
      n = Vec3(0, 0, 1);
    n.normalize();
    const Vec3 back = mesh.points[u] - mesh.points[v];
    Vec3 e1 = back - back.dot(n) * n;
    if (e1.norm() == 0)
      return cands[0];
    e1.normalize();
    const Vec3 e2 = n.cross(e1);
    std::int32_t best = cands[0];
    double bestTurn = 1e300;
    for (std::int32_t w : cands)
    {
      const Vec3 d = mesh.points[w] - mesh.points[v];
      double a = std::atan2(d.dot(e2), d.dot(e1)); // CCW from the way back
      double cw = a <= 0 ? -a : 2 * M_PI - a;      // clockwise turn from the way back
      if (w == u)
        cw = 2 * M_PI;
      if (cw < bestTurn)
      {
        bestTurn = cw;
        best = w;
      }
    }
    return best;
  };
  std::unordered_set<std::uint64_t> used;
  std::vector<Tri> added;
  std::set<std::array<std::int32_t, 3>> made; // every face, so none is added twice
  for (const Tri& t : mesh.triangles)
  {
    std::array<std::int32_t, 3> key{ t[0], t[1], t[2] };
    std::sort(key.begin(), key.end());
    made.insert(key);
  }
  for (std::uint64_t first : loopEdges)
  {
    if (used.count(first))
      continue;
    const auto s = static_cast<std::int32_t>(first >> 32);
    std::int32_t prev = s, cur = static_cast<std::int32_t>(first & 0xffffffffu);
    used.insert(first);
    std::vector<std::int32_t> loop{ s };
    bool closed = false;
    std::vector<std::int32_t> cands;
    while (loop.size() < 1000000)
    {
      if (cur == s)
      {
        closed = true;
        break;
      }
      loop.push_back(cur);
      cands.clear();
      auto it = out.find(cur);
      if (it != out.end())
        for (std::int32_t w : it->second)
          if (!used.count(directed(cur, w)))
            cands.push_back(w);
      if (cands.empty())
        break;
      const std::int32_t next = choose(prev, cur, cands);
      used.insert(directed(cur, next));
      prev = cur;
      cur = next;
    }
    if (!closed || loop.size() < 3)
    {
      ++report.openChains;
      continue;
    }
    const std::size_t before = added.size();
    if (fillLoop(loop, mesh.points, edges, added, made))
      ++report.loops;
    else
      ++report.unfilledLoops;
    report.gapTriangles += added.size() - before;
  }
  mesh.triangles.insert(mesh.triangles.end(), added.begin(), added.end());
  // The seam boundary edges (countSeamBoundaryEdges()), by key: counted, and trimmed at.
  auto openSeamEdges = [&]()
  {
    std::vector<std::uint64_t> open;
    for (const auto& kv : edgeUses(mesh))
      if (kv.second.count == 1 &&
        commonPlane(
          planeOf(tiling, mesh.points[kv.second.from]), planeOf(tiling, mesh.points[kv.second.to])))
        open.push_back(kv.first);
    return open;
  };
  std::vector<std::uint64_t> open = openSeamEdges();
  report.seamBoundaryEdges = open.size();
  report.openSeamEdges = report.seamBoundaryEdges;
  for (int pass = 0; pass < 1000 && options.trimUnmatched && report.seamBoundaryEdges > 0; ++pass)
  {
    auto isOpen = [&](std::int32_t a, std::int32_t b)
    { return std::binary_search(open.begin(), open.end(), edgeKey(a, b)); };
    std::vector<Tri> kept;
    kept.reserve(mesh.triangles.size());
    for (const Tri& t : mesh.triangles)
    {
      const bool drop = isOpen(t[0], t[1]) || isOpen(t[1], t[2]) || isOpen(t[2], t[0]);
      if (drop)
        ++report.trimmedFaces;
      else
        kept.push_back(t);
    }
    mesh.triangles.swap(kept);
    open = openSeamEdges();
    report.seamBoundaryEdges = open.size();
  }
  return report;
}
} // namespace tiles
} // namespace um
