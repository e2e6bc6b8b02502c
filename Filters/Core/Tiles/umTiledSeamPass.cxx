// The seam pass of the tiled pipeline, one window after another (finishTiledPipeline() of
// umTiledPipelineStages.h). A window is a tile shifted by half: the square around one tile
// corner, which holds the cross of the two seams through that corner. It is read from the tile
// results on disk (the bands of the 2 reach x 2 reach tiles around the corner,
// TiledPipelineOptions::seamWindowReach), zipped, and its own faces (centroid inside the window)
// decimated with every vertex it shares with another window or a tile piece locked; then it is
// written out and dropped. The zip of a window sees reach - 1/2 tiles beyond its border, so two
// windows zip the stretch of seam they share alike as long as no gap loop (between two welds,
// metres long where the two solves disagree) crosses the border and runs out of the view: a
// reach of 1 (the four tiles of the corner) was measured to leave cracks on 3.5 m tiles, 2 not.
#include "umTiledPipelineStages.h"

#include "umTileBytes.h"
#include "umTileMeshIO.h"
#include "umTileSeam.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <unordered_map>

namespace um
{
namespace tiles
{
namespace
{
using Clock = std::chrono::steady_clock;

// A vertex of a tile result, named the same in every window that reads it: (tile, index in the
// tile's seam part). Vertices made by a window's decimation are its own and get no key.
using Key = std::uint64_t;
const Key NoKey = std::numeric_limits<Key>::max();
Key keyOf(int tile, std::int32_t v)
{
  return (static_cast<Key>(tile) << 32) | static_cast<std::uint32_t>(v);
}
int tileOfKey(Key k)
{
  return static_cast<int>(k >> 32);
}

using Sorted = std::array<Key, 3>;
Sorted sortedKeys(const Tri& t, const std::vector<Key>& key)
{
  Sorted s{ key[t[0]], key[t[1]], key[t[2]] };
  std::sort(s.begin(), s.end());
  return s;
}

// The centroid summed in key order, so two windows that hold the same face put it in the same
// window bit for bit.
Vec3 centroid(const Tri& t, const std::vector<Vec3>& p, const std::vector<Key>& key)
{
  std::array<std::int32_t, 3> v{ t[0], t[1], t[2] };
  std::sort(v.begin(), v.end(), [&](std::int32_t a, std::int32_t b) { return key[a] < key[b]; });
  return (p[v[0]] + p[v[1]] + p[v[2]]) / 3.0;
}

struct Rect
{
  double x0, x1, y0, y1;
  bool holds(const Vec3& c) const { return c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1; }
};

bool onCommonSeamPlane(const Tiling& t, const Vec3& p, const Vec3& q)
{
  double px = 0, py = 0, qx = 0, qy = 0;
  const int a = seamPlanes(t, p, &px, &py), b = seamPlanes(t, q, &qx, &qy);
  return ((a & b & 1) && px == qx) || ((a & b & 2) && py == qy);
}

std::uint64_t edgeKey(std::int32_t a, std::int32_t b)
{
  if (a > b)
    std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

// Faces and vertices one tile's output mesh gets from the windows, until the tile is written.
struct TileSeamFaces
{
  std::vector<Vec3> points;
  std::vector<Key> key; // NoKey: a vertex of one window only (private)
  std::vector<Tri> triangles;
};

// One window before its decimation, which alone needs the budget (and so the windows before
// it): its own faces, then the faces of others that share a vertex with them (locked context).
// Any process can make it; the process that writes the outputs decimates it in window order.
struct PreparedWindow
{
  TriangleMesh mesh;
  std::vector<Key> key;
  std::vector<std::uint8_t> locked, feature;
  std::int64_t ownFaces = 0, facesBeforeZip = 0;
  std::uint64_t loadedFaces = 0;
  ZipReport zip;
  double residentMiB = 0, cpuRead = 0, cpuZip = 0;
  std::vector<std::pair<std::int32_t, std::string>> pieces; // tiles read: their piece files
};

const std::uint32_t PreparedMagic = 0x554d5057; // "UMPW"

void writePrepared(const std::string& path, const PreparedWindow& p)
{
  ByteWriter w;
  w.put(PreparedMagic);
  w.putVector(p.mesh.points);
  w.putVector(p.mesh.triangles);
  w.putVector(p.key);
  w.putVector(p.locked);
  w.putVector(p.feature);
  w.put(p.ownFaces);
  w.put(p.facesBeforeZip);
  w.put(p.loadedFaces);
  w.put(p.zip);
  for (double v : { p.residentMiB, p.cpuRead, p.cpuZip })
    w.put(v);
  w.put<std::uint64_t>(p.pieces.size());
  for (const auto& piece : p.pieces)
  {
    w.put(piece.first);
    w.putString(piece.second);
  }
  writeBytes(path, w.Bytes);
}

PreparedWindow readPrepared(const std::string& path)
{
  ByteReader in = readByteFile(path, PreparedMagic, "a prepared seam window");
  PreparedWindow p;
  p.mesh.points = in.getVector<Vec3>();
  p.mesh.triangles = in.getVector<Tri>();
  p.key = in.getVector<Key>();
  p.locked = in.getVector<std::uint8_t>();
  p.feature = in.getVector<std::uint8_t>();
  p.ownFaces = in.get<std::int64_t>();
  p.facesBeforeZip = in.get<std::int64_t>();
  p.loadedFaces = in.get<std::uint64_t>();
  p.zip = in.get<ZipReport>();
  p.residentMiB = in.get<double>();
  p.cpuRead = in.get<double>();
  p.cpuZip = in.get<double>();
  const auto pieces = in.get<std::uint64_t>();
  for (std::uint64_t q = 0; q < pieces; ++q) // a count past the end throws at its first get
  {
    const auto k = in.get<std::int32_t>();
    p.pieces.emplace_back(k, in.getString());
  }
  in.expectEnd();
  const std::size_t nv = p.mesh.points.size();
  if (p.key.size() != nv || p.locked.size() != nv || p.feature.size() != nv || p.ownFaces < 0 ||
    static_cast<std::size_t>(p.ownFaces) > p.mesh.triangles.size())
    throw Error("'" + path + "': inconsistent prepared seam window");
  for (const Tri& t : p.mesh.triangles)
    for (std::int32_t v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw Error("'" + path + "': face index out of range");
  return p;
}

// One window's result: its own faces after the decimation.
struct WindowOut
{
  std::vector<Vec3> points;
  std::vector<Key> key; // NoKey for vertices the decimation made
  std::vector<Tri> triangles;
  std::int64_t facesBefore = 0, facesBeforeZip = 0;
  std::size_t seamBoundaryEdges = 0;
  std::size_t loadedFaces = 0;
  double residentMiB = 0;
  double cpuRead = 0, cpuZip = 0, cpuDecimate = 0;
  ZipReport zip;
};

// A tile result as the windows use it, read once and kept while a later window reads it.
struct CachedTile
{
  bool ran = false;
  std::string pieceFile;
  SeamPart part;
  std::vector<std::int32_t> used;   // the part's vertices that a face uses, in order
  std::vector<std::int32_t> rankOf; // per part vertex, its place in `used`
  std::vector<char> ringFace;       // per face: one of the part's ring (context) faces
  std::vector<Vec3> centroid;       // per face, centroid() with the part's keys
};

CachedTile loadTile(const std::string& file, int k)
{
  CachedTile c;
  TileRun r = readTileRun(file);
  if (r.status != TileRun::Run)
    return c;
  c.ran = true;
  c.pieceFile = std::move(r.pieceFile);
  c.part = std::move(r.seam);
  const SeamPart& part = c.part;
  std::vector<Key> partKey(part.mesh.points.size());
  for (std::size_t v = 0; v < partKey.size(); ++v)
    partKey[v] = keyOf(k, static_cast<std::int32_t>(v));
  std::set<Sorted> context;
  for (const Tri& f : part.context)
    context.insert(sortedKeys(f, partKey));
  c.rankOf.assign(part.mesh.points.size(), -1);
  for (const Tri& f : part.mesh.triangles)
    for (std::int32_t v : f)
      c.rankOf[v] = -2; // used
  for (std::size_t v = 0; v < c.rankOf.size(); ++v)
    if (c.rankOf[v] == -2)
    {
      c.rankOf[v] = static_cast<std::int32_t>(c.used.size());
      c.used.push_back(static_cast<std::int32_t>(v));
    }
  c.ringFace.reserve(part.mesh.triangles.size());
  c.centroid.reserve(part.mesh.triangles.size());
  for (const Tri& f : part.mesh.triangles)
  {
    c.ringFace.push_back(context.count(sortedKeys(f, partKey)) ? 1 : 0);
    c.centroid.push_back(centroid(f, part.mesh.points, partKey));
  }
  return c;
}

class SeamPass
{
public:
  SeamPass(
    const TiledPlan& plan, const std::vector<std::string>& runFiles, const TiledPipelineOptions& o)
    : Plan(plan)
    , T(plan.split.tiling)
    , RunFiles(runFiles)
    , O(o)
  {
  }

  // The window around corner (a, b), a in [0, nx], b in [0, ny], up to its decimation. Windows
  // are prepared in row order: the tiles no later row reads are dropped from the cache.
  PreparedWindow prepare(int a, int b)
  {
    const double inf = std::numeric_limits<double>::infinity(), half = 0.5 * this->T.size;
    const bool whole = this->O.seamWindowReach <= 0; // one window: the scene
    const Rect own{ a == 0 || whole ? -inf : this->T.planeX(a) - half,
      a == this->T.nx || whole ? inf : this->T.planeX(a) + half,
      b == 0 || whole ? -inf : this->T.planeY(b) - half,
      b == this->T.ny || whole ? inf : this->T.planeY(b) + half };

    // 1. The tiles' band and ring faces, whole, in tile order (the zip's ties go by index,
    // so two windows order the vertices of the tiles they share alike).
    PreparedWindow w;
    double c0 = cpuSeconds();
    TriangleMesh mesh;
    std::vector<int> tile;
    std::vector<std::uint8_t> locked, feature;
    std::vector<Key> key;
    std::set<Sorted> ring; // the tiles' ring faces (belong to the pieces)
    const int reach = whole ? std::max(this->T.nx, this->T.ny) : this->O.seamWindowReach;
    const int i0 = std::max(0, a - reach), i1 = std::min(this->T.nx, a + reach);
    const int j0 = std::max(0, b - reach), j1 = std::min(this->T.ny, b + reach);
    for (auto it = this->Cache.begin(); it != this->Cache.end();)
      it = it->first / this->T.nx < j0 ? this->Cache.erase(it) : std::next(it);
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i)
      {
        const int k = this->T.index(i, j);
        if (this->RunFiles[k].empty())
          continue;
        auto found = this->Cache.find(k);
        if (found == this->Cache.end())
          found = this->Cache.emplace(k, loadTile(this->RunFiles[k], k)).first;
        const CachedTile& c = found->second;
        if (!c.ran)
          continue;
        w.pieces.emplace_back(k, c.pieceFile);
        const SeamPart& part = c.part;
        // The part's vertices in its own order (the zip's ties then go as in one window).
        const auto base = static_cast<std::int32_t>(mesh.points.size());
        for (std::int32_t v : c.used)
        {
          mesh.points.push_back(part.mesh.points[v]);
          tile.push_back(k);
          locked.push_back(part.locked[v]);
          feature.push_back(part.feature[v]);
          key.push_back(keyOf(k, v));
        }
        for (std::size_t f = 0; f < part.mesh.triangles.size(); ++f)
        {
          const Tri& t = part.mesh.triangles[f];
          if (c.ringFace[f])
          {
            Sorted s{ keyOf(k, t[0]), keyOf(k, t[1]), keyOf(k, t[2]) };
            std::sort(s.begin(), s.end());
            ring.insert(s);
          }
          else if (own.holds(c.centroid[f]))
            ++w.facesBeforeZip;
          mesh.triangles.push_back(
            { base + c.rankOf[t[0]], base + c.rankOf[t[1]], base + c.rankOf[t[2]] });
        }
      }
    // The other windows of this row and the next rows may read the tiles above this row.
    w.loadedFaces = mesh.triangles.size();
    w.cpuRead = cpuSeconds() - c0;
    if (mesh.triangles.empty())
      return w;
    c0 = cpuSeconds();

    // 2. Zip. A welded vertex is named by the least key of its group.
    // The zip sees the seams between the tiles read only: their outer sides have no partner
    // here, and their chains would join the gap loops at the far corners (and be filled or
    // trimmed); there they are borders, as the scene's own.
    Tiling view = this->T;
    view.nx = i1 - i0;
    view.ny = j1 - j0;
    view.originX = this->T.planeX(i0);
    view.originY = this->T.planeY(j0);
    ZipOptions zo;
    zo.weldTolerance = this->Plan.weldTolerance;
    std::vector<std::int32_t> newIndex;
    const std::vector<Key> before = key;
    w.zip = zipSeams(mesh, tile, view, zo, { &locked, &feature }, &newIndex);
    key.assign(mesh.points.size(), NoKey);
    for (std::size_t v = 0; v < newIndex.size(); ++v)
      key[newIndex[v]] = std::min(key[newIndex[v]], before[v]);
    w.cpuZip = cpuSeconds() - c0;

    // 3. Own faces (centroid in the window, not a ring face); the faces of others that share a
    // vertex with them come along as locked context.
    const std::size_t nv = mesh.points.size();
    std::vector<char> isOwn(mesh.triangles.size(), 0);
    std::vector<std::uint8_t> usedByOwn(nv, 0);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    {
      const Tri& t = mesh.triangles[f];
      isOwn[f] = own.holds(centroid(t, mesh.points, key)) && !ring.count(sortedKeys(t, key));
      if (isOwn[f])
        for (std::int32_t v : t)
          usedByOwn[v] = 1;
    }
    TriangleMesh& d = w.mesh;
    std::vector<Key>& dKey = w.key;
    std::vector<std::uint8_t>&dLocked = w.locked, &dFeature = w.feature;
    std::vector<std::int32_t> toD(nv, -1);
    auto mapVertex = [&](std::int32_t v)
    {
      if (toD[v] < 0)
      {
        toD[v] = static_cast<std::int32_t>(d.points.size());
        d.points.push_back(mesh.points[v]);
        dKey.push_back(key[v]);
        dLocked.push_back(locked[v]);
        dFeature.push_back(feature[v]);
      }
      return toD[v];
    };
    for (int pass = 0; pass < 2; ++pass) // own faces first, then the context
      for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      {
        const Tri& t = mesh.triangles[f];
        const bool touches = usedByOwn[t[0]] || usedByOwn[t[1]] || usedByOwn[t[2]];
        if ((pass == 0) != static_cast<bool>(isOwn[f]) || !touches)
          continue;
        Tri g{ mapVertex(t[0]), mapVertex(t[1]), mapVertex(t[2]) };
        if (pass == 1)
          for (std::int32_t v : g)
            dLocked[v] = 1;
        else
          ++w.ownFaces;
        d.triangles.push_back(g);
      }
    for (std::size_t v = 0; v < d.points.size(); ++v)
      if (dLocked[v] && dKey[v] == NoKey)
        throw Error("tiled pipeline: a seam window lost a vertex name (internal error)");
    w.residentMiB = residentMiB(); // the window's zip mesh and decimation input still held
    return w;
  }

  // The prepared window decimated; want(own band faces before the zip) gives the faces it may
  // keep.
  WindowOut finish(const PreparedWindow& p, const std::function<std::int64_t(std::int64_t)>& want)
  {
    WindowOut w;
    w.facesBeforeZip = p.facesBeforeZip;
    w.loadedFaces = p.loadedFaces;
    w.zip = p.zip;
    w.cpuRead = p.cpuRead;
    w.cpuZip = p.cpuZip;
    w.residentMiB = p.residentMiB;
    if (p.mesh.triangles.empty())
      return w;
    const TriangleMesh& d = p.mesh;
    const std::vector<Key>& dKey = p.key;
    const std::vector<std::uint8_t>& dLocked = p.locked;
    const std::int64_t own_ = p.ownFaces;
    w.facesBefore = own_;
    const auto contextFaces = static_cast<std::int64_t>(d.triangles.size()) - own_;
    std::set<Sorted> contextKeys;
    for (std::size_t f = static_cast<std::size_t>(own_); f < d.triangles.size(); ++f)
      contextKeys.insert(sortedKeys(d.triangles[f], dKey));

    // 4. Decimate the own faces to the window's share of the budget.
    const std::int64_t target = want(w.facesBeforeZip);
    TriangleMesh out;
    std::vector<Key> outKey;
    if (target >= 0 && target < own_)
    {
      DecimateOptions opt = this->O.decimate;
      opt.targetFaces = target + contextFaces;
      opt.lockedMask = dLocked;
      setDecimateFeatures(opt, d, this->O.features ? p.feature : std::vector<std::uint8_t>());
      const double c0 = cpuSeconds();
      DecimateResult dec = decimate(d, opt);
      w.cpuDecimate = cpuSeconds() - c0;
      outKey.assign(dec.mesh.points.size(), NoKey);
      std::vector<char> found(d.points.size(), 0);
      for (std::size_t v = 0; v < dec.mesh.points.size(); ++v)
        if (dec.sourceA[v] == dec.sourceB[v] && dec.mesh.points[v] == d.points[dec.sourceA[v]])
        {
          // Only locked vertices are named outside the window (an unlocked one is used by own
          // faces alone).
          if (dLocked[dec.sourceA[v]])
            outKey[v] = dKey[dec.sourceA[v]];
          found[dec.sourceA[v]] = 1;
        }
      for (std::size_t v = 0; v < d.points.size(); ++v)
        if (dLocked[v] && !found[v])
          throw Error("tiled pipeline: the seam pass lost a locked vertex (internal error)");
      out = std::move(dec.mesh);
    }
    else
    {
      out = d;
      outKey = dKey;
      for (std::size_t v = 0; v < outKey.size(); ++v)
        if (!dLocked[v])
          outKey[v] = NoKey;
    }

    // 5. Drop the context again; count the seam boundary edges of the own faces.
    std::unordered_map<std::uint64_t, int> uses;
    for (const Tri& t : out.triangles)
      for (int q = 0; q < 3; ++q)
        ++uses[edgeKey(t[q], t[(q + 1) % 3])];
    std::vector<std::int32_t> toW(out.points.size(), -1);
    for (const Tri& t : out.triangles)
    {
      const Sorted s = sortedKeys(t, outKey);
      if (s[2] != NoKey && contextKeys.erase(s))
        continue;
      Tri g;
      for (int q = 0; q < 3; ++q)
      {
        if (uses[edgeKey(t[q], t[(q + 1) % 3])] == 1 &&
          onCommonSeamPlane(this->T, out.points[t[q]], out.points[t[(q + 1) % 3]]))
          ++w.seamBoundaryEdges;
        std::int32_t& l = toW[t[q]];
        if (l < 0)
        {
          l = static_cast<std::int32_t>(w.points.size());
          w.points.push_back(out.points[t[q]]);
          w.key.push_back(outKey[t[q]]);
        }
        g[q] = l;
      }
      w.triangles.push_back(g);
    }
    if (!contextKeys.empty())
      throw Error("tiled pipeline: the seam pass changed a context face (internal error)");
    w.residentMiB = std::max(w.residentMiB, residentMiB());
    return w;
  }

private:
  const TiledPlan& Plan;
  const Tiling& T;
  const std::vector<std::string>& RunFiles;
  const TiledPipelineOptions& O;
  std::map<int, CachedTile> Cache; // the tiles read by this row of windows or the last
};

void addZip(ZipReport& sum, const ZipReport& z)
{
  sum.seamVertices += z.seamVertices;
  sum.welded += z.welded;
  sum.loops += z.loops;
  sum.gapTriangles += z.gapTriangles;
  sum.openChains += z.openChains;
  sum.unfilledLoops += z.unfilledLoops;
  sum.openSeamEdges += z.openSeamEdges;
  sum.duplicateFaces += z.duplicateFaces;
  sum.trimmedFaces += z.trimmedFaces;
}
} // namespace

std::string preparedWindowFile(const TiledPipelineOptions& o, int window)
{
  return o.scratchDir + "/window_" + std::to_string(window) + ".prep";
}

std::vector<int> assignSeamWindows(const TiledPlan& plan, const TiledPipelineOptions& o, int n,
  const std::vector<std::int64_t>& tileCost)
{
  const Tiling& t = plan.split.tiling;
  const bool whole = o.seamWindowReach <= 0;
  const int reach = whole ? std::max(t.nx, t.ny) : o.seamWindowReach;
  const int wx = whole ? 1 : t.nx + 1, wy = whole ? 1 : t.ny + 1;
  // A window's zip costs about its tiles' band faces (or their points, which they grow with).
  const std::vector<std::int64_t>& weight =
    tileCost.size() == static_cast<std::size_t>(t.count()) ? tileCost : plan.split.pointsInTile;
  std::vector<double> cost(static_cast<std::size_t>(wx) * wy, 0);
  double total = 0;
  for (int b = 0; b < wy; ++b)
    for (int a = 0; a < wx; ++a)
    {
      double c = 1;
      for (int j = std::max(0, b - reach); j < std::min(t.ny, b + reach); ++j)
        for (int i = std::max(0, a - reach); i < std::min(t.nx, a + reach); ++i)
          c += static_cast<double>(weight[t.index(i, j)]);
      cost[static_cast<std::size_t>(b) * wx + a] = c;
      total += c;
    }
  // Runs of windows in row order (a process then reads each of its tiles once), cut where the
  // cost so far passes a process's share. Process 0 also decimates and writes every window
  // (about a tenth of the preparing, measured on the 1M and 3M districts): its share is a
  // tenth smaller, and its run comes first, so it decimates its own while the others prepare.
  std::vector<int> owner(cost.size(), 0);
  if (n <= 1)
    return owner;
  const double first = 0.9 / n;
  double before = 0;
  for (std::size_t w = 0; w < cost.size(); ++w)
  {
    const double middle = (before + 0.5 * cost[w]) / total;
    owner[w] = middle < first
      ? 0
      : std::min(n - 1, 1 + static_cast<int>(std::floor((middle - first) / (1 - first) * (n - 1))));
    before += cost[w];
  }
  return owner;
}

void prepareSeamWindows(const TiledPlan& plan, const std::vector<std::string>& runFiles,
  const TiledPipelineOptions& o, const std::vector<int>& owner, int process)
{
  const Tiling& t = plan.split.tiling;
  const bool whole = o.seamWindowReach <= 0;
  const int wx = whole ? 1 : t.nx + 1, wy = whole ? 1 : t.ny + 1;
  if (owner.size() != static_cast<std::size_t>(wx) * wy ||
    runFiles.size() != static_cast<std::size_t>(t.count()))
    throw Error("tiled pipeline: one owner per seam window expected (internal error)");
  SeamPass pass(plan, runFiles, o);
  for (int b = 0, w = 0; b < wy; ++b)
    for (int a = 0; a < wx; ++a, ++w)
      if (owner[w] == process)
        writePrepared(preparedWindowFile(o, w), pass.prepare(a, b));
}

void finishTiledPipeline(const TiledPlan& plan, const std::vector<std::string>& runFiles,
  const TileTotals& totals, const TiledPipelineOptions& o, TiledPipelineReport& r,
  const std::vector<int>& windowOwner, const std::function<void()>& othersPrepared)
{
  const Tiling& t = plan.split.tiling;
  r.tilesRun = totals.tilesRun;
  r.tilesSkipped = totals.tilesSkipped;
  r.croppedFaces = totals.croppedFaces;
  r.tileFaces = totals.tileFaces;
  r.interiorFaces = totals.interiorFaces;
  if (r.tilesRun == 0)
    throw Error("tiled pipeline: no tile could be reconstructed (" +
      std::to_string(plan.split.points) + " points; every tile has fewer than " +
      std::to_string(o.minTilePoints) + " or no faces)");
  if (runFiles.size() != static_cast<std::size_t>(t.count()))
    throw Error("tiled pipeline: one tile result per tile expected (internal error)");
  r.targetFaces = o.targetFaces >= 0
    ? o.targetFaces
    : static_cast<std::int64_t>(std::llround(o.keep * static_cast<double>(r.croppedFaces)));

  // The budget of the bands, shared over the windows in their order: each gets the faces still
  // owed in proportion of its band faces (before the zip) among those not yet seen, so what one
  // window's zip added or its decimation could not remove is made up by the next ones. A window
  // is decimated whenever it holds more than its share (the zip adds faces even where the tiles
  // already met the budget).
  const std::int64_t bandBefore = r.tileFaces - r.interiorFaces;
  const std::int64_t bandTarget = std::max<std::int64_t>(0, r.targetFaces - r.interiorFaces);
  std::int64_t seenBeforeZip = 0, achieved = 0;

  std::unique_ptr<PlyStreamWriter> merged;
  if (!o.merged.empty())
    merged.reset(new PlyStreamWriter(o.merged));
  // Shared vertices (window borders, piece rims) -> merged index, dropped with their tile.
  std::unordered_map<Key, std::int64_t> named;
  std::vector<std::vector<Key>> namesOfTile(t.count());
  std::int64_t vertices = 0;
  auto indexOf = [&](Key k, const Vec3& p)
  {
    auto it = named.find(k);
    if (it != named.end())
      return it->second;
    const std::int64_t id = merged ? merged->addVertex(p) : vertices;
    ++vertices;
    named.emplace(k, id);
    namesOfTile[tileOfKey(k)].push_back(k);
    return id;
  };
  auto addPrivate = [&](const Vec3& p)
  {
    const std::int64_t id = merged ? merged->addVertex(p) : vertices;
    ++vertices;
    return id;
  };
  std::vector<TileSeamFaces> tileSeams(o.tileDir.empty() ? 0 : t.count());

  SeamPass pass(plan, runFiles, o);
  std::vector<std::string> pieceFile(t.count());
  r.bandFacesBefore = r.bandFacesAfter = 0;
  r.finalFaces = 0;
  r.zip = ZipReport();
  r.seamWindows = 0;
  r.largestWindowFaces = 0;
  r.seamResidentMiB = 0;
  r.secondsSeams = r.secondsWrite = 0;
  r.cpuSeamRead = r.cpuSeamZip = r.cpuSeamDecimate = 0;
  auto want = [&](std::int64_t ownBeforeZip) -> std::int64_t
  {
    const std::int64_t owed = std::max<std::int64_t>(0, bandTarget - achieved);
    const std::int64_t remaining = bandBefore - seenBeforeZip;
    if (remaining <= ownBeforeZip)
      return owed;
    return std::llround(static_cast<double>(owed) * static_cast<double>(ownBeforeZip) /
      static_cast<double>(remaining));
  };
  // Tile k is written (piece, per-tile mesh) after the last row of windows that reads it.
  const bool whole = o.seamWindowReach <= 0;
  const int reach = whole ? t.ny : o.seamWindowReach;
  const int windowsX = whole ? 0 : t.nx, windowsY = whole ? 0 : t.ny;
  auto finishTile = [&](int k)
  {
    const int i = k % t.nx, j = k / t.nx;
    Piece piece;
    if (!pieceFile[k].empty())
    {
      piece = readPiece(pieceFile[k]);
      std::remove(pieceFile[k].c_str());
    }
    if (!runFiles[k].empty())
      std::remove(runFiles[k].c_str());
    std::vector<std::int64_t> id(piece.mesh.points.size());
    for (std::size_t v = 0; v < id.size(); ++v)
      id[v] = piece.tag[v] >= 0 ? indexOf(keyOf(k, piece.tag[v]), piece.mesh.points[v])
                                : addPrivate(piece.mesh.points[v]);
    if (merged)
      for (const Tri& f : piece.mesh.triangles)
        merged->addFace(id[f[0]], id[f[1]], id[f[2]]);
    r.finalFaces += static_cast<std::int64_t>(piece.mesh.triangles.size());
    if (!o.tileDir.empty())
    {
      TileSeamFaces& s = tileSeams[k];
      if (!piece.mesh.triangles.empty() || !s.triangles.empty())
      {
        TriangleMesh out = piece.mesh;
        std::unordered_map<Key, std::int32_t> local;
        for (std::size_t v = 0; v < piece.tag.size(); ++v)
          if (piece.tag[v] >= 0)
            local.emplace(keyOf(k, piece.tag[v]), static_cast<std::int32_t>(v));
        std::vector<std::int32_t> at(s.points.size(), -1);
        for (std::size_t v = 0; v < s.points.size(); ++v)
        {
          auto it = local.find(s.key[v]);
          if (it != local.end())
            at[v] = it->second;
          else
          {
            at[v] = static_cast<std::int32_t>(out.points.size());
            out.points.push_back(s.points[v]);
            local.emplace(s.key[v], at[v]);
          }
        }
        for (const Tri& f : s.triangles)
          out.triangles.push_back({ at[f[0]], at[f[1]], at[f[2]] });
        writePly(o.tileDir + "/tile_" + std::to_string(i) + "_" + std::to_string(j) + ".ply", out);
      }
      s = TileSeamFaces();
    }
    for (Key n : namesOfTile[k])
      named.erase(n);
    namesOfTile[k] = std::vector<Key>();
  };

  std::uint64_t window = 0;
  bool waited = false;
  for (int b = 0; b <= windowsY; ++b)
    for (int a = 0; a <= windowsX; ++a, ++window)
    {
      auto t0 = Clock::now();
      PreparedWindow p;
      if (windowOwner.empty() || windowOwner.at(window) == 0)
        p = pass.prepare(a, b);
      else
      {
        // Every window so far was this process's: no tile result it removed is read by
        // another (a tile goes after the last row of windows that reads it).
        if (!waited && othersPrepared)
          othersPrepared();
        waited = true;
        const std::string file = preparedWindowFile(o, static_cast<int>(window));
        p = readPrepared(file);
        std::remove(file.c_str());
      }
      for (const auto& piece : p.pieces)
        pieceFile[piece.first] = piece.second;
      const WindowOut w = pass.finish(p, want);
      p = PreparedWindow();
      r.secondsSeams += secondsSince(t0);
      t0 = Clock::now();
      ++r.seamWindows;
      r.largestWindowFaces =
        std::max(r.largestWindowFaces, static_cast<std::int64_t>(w.loadedFaces));
      r.seamResidentMiB = std::max(r.seamResidentMiB, w.residentMiB);
      seenBeforeZip += w.facesBeforeZip;
      achieved += static_cast<std::int64_t>(w.triangles.size());
      r.bandFacesBefore += w.facesBefore;
      r.bandFacesAfter += static_cast<std::int64_t>(w.triangles.size());
      addZip(r.zip, w.zip);
      r.cpuSeamRead += w.cpuRead;
      r.cpuSeamZip += w.cpuZip;
      r.cpuSeamDecimate += w.cpuDecimate;
      r.zip.seamBoundaryEdges += w.seamBoundaryEdges;
      std::vector<std::int64_t> id(w.points.size());
      for (std::size_t v = 0; v < id.size(); ++v)
        id[v] = w.key[v] != NoKey ? indexOf(w.key[v], w.points[v]) : addPrivate(w.points[v]);
      if (merged)
        for (const Tri& f : w.triangles)
          merged->addFace(id[f[0]], id[f[1]], id[f[2]]);
      r.finalFaces += static_cast<std::int64_t>(w.triangles.size());
      if (!o.tileDir.empty())
      {
        // Per tile: the window's faces whose centroid lies in its core; the window's own
        // vertices get names of their own there (high bit set), so its faces stay joined.
        std::vector<std::array<std::int32_t, 2>> at(w.points.size(), { -1, -1 });
        for (const Tri& f : w.triangles)
        {
          const Vec3 c = (w.points[f[0]] + w.points[f[1]] + w.points[f[2]]) / 3.0;
          const int k = t.coreTile(c.x(), c.y());
          TileSeamFaces& s = tileSeams[k];
          Tri g;
          for (int q = 0; q < 3; ++q)
          {
            auto& slot = at[f[q]];
            if (slot[0] != k)
            {
              slot = { k, static_cast<std::int32_t>(s.points.size()) };
              s.points.push_back(w.points[f[q]]);
              s.key.push_back(w.key[f[q]] != NoKey
                  ? w.key[f[q]]
                  : (Key(1) << 63) | (window << 32) | static_cast<std::uint32_t>(f[q]));
            }
            g[q] = slot[1];
          }
          s.triangles.push_back(g);
        }
      }
      r.secondsWrite += secondsSince(t0);
      if (a < windowsX)
        continue;
      // The row of windows is done: the tiles no later window reads are written.
      t0 = Clock::now();
      for (int j = 0; j < t.ny; ++j)
        if (whole || std::min(t.ny, j + reach) == b)
          for (int i = 0; i < t.nx; ++i)
            finishTile(t.index(i, j));
      r.secondsWrite += secondsSince(t0);
    }
  r.finalVertices = vertices;
  if (merged)
    merged->finish();
}
} // namespace tiles
} // namespace um
