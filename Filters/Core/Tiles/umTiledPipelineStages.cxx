#include "umTiledPipelineStages.h"

#include "umDecimateFeatureEdges.h"
#include "umTileBytes.h"
#include "umTileCrop.h"
#include "umTileMeshIO.h"
#include "umTileSeam.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>

namespace um
{
namespace tiles
{
void setDecimateFeatures(
  DecimateOptions& d, const TriangleMesh& mesh, const std::vector<std::uint8_t>& mask)
{
  d.featureMask = mask;
  if (d.penalty == FeaturePenalty::Lines)
  {
    d.featureEdges = mask.empty() ? std::vector<std::array<std::int32_t, 2>>()
                                  : dihedralFeatureEdges(mesh, mask, FeatureEdgeOptions());
    // The mask stays: the LINES collapses ignore it, the final fit's feature weight reads it.
  }
}

namespace
{
using Clock = std::chrono::steady_clock;

std::string tileName(int i, int j)
{
  return "tile_" + std::to_string(i) + "_" + std::to_string(j);
}

double defaultBand(double cell, const TiledPipelineOptions& o)
{
  return o.bandWidth > 0 ? o.bandWidth
                         : cell * std::max(4.0, 3.0 / std::sqrt(o.targetFaces >= 0 ? 0.1 : o.keep));
}

const std::uint32_t TileRunMagic = 0x554d5452; // "UMTR"
const std::uint32_t SplitMagic = 0x554d5350;   // "UMSP"
} // namespace

void checkTiledOptions(const TiledPipelineOptions& o)
{
  if (!(o.keep > 0 && o.keep <= 1) && o.targetFaces < 0)
    throw Error("tiled pipeline: keep must be in (0, 1]");
  if (o.tiling.tileSize > 0)
  {
    // The band check of planTiles(), before a pass over the input.
    const double size = o.tiling.tileSize,
                 margin = o.tiling.margin < 0 ? 0.1 * size : o.tiling.margin;
    const double cell = (size + 2 * margin) * o.poisson.scale / std::pow(2.0, o.poisson.depth);
    const double band = defaultBand(cell, o);
    if (band * 2 >= size)
      throw Error("tiled pipeline: the seam band (" + std::to_string(band) +
        " each side) does not fit a tile of " + std::to_string(size) +
        ": use larger tiles or a finer depth");
  }
}

TiledPlan planTiles(const SplitResult& split, const TiledPipelineOptions& o,
  const std::function<void(const std::string&)>& log)
{
  TiledPlan p;
  p.split = split;
  const Tiling& t = split.tiling;
  p.cube = (t.size + 2 * t.margin) * o.poisson.scale;
  p.cellSize = p.cube / std::pow(2.0, o.poisson.depth);
  p.poisson = o.poisson;
  if (o.alignLattice)
  {
    // cell = size / k, k even (so the cut planes at 0 and size are lattice planes), and the
    // cube 2^depth cells, at least as large as the tile with its margins times scale.
    const double res = std::pow(2.0, o.poisson.depth);
    auto k = static_cast<long>(std::floor(t.size * res / p.cube));
    k -= k % 2;
    const double alignedCube = k >= 2 ? res * t.size / static_cast<double>(k) : 0;
    if (k >= 2 && split.bounds.maxZ - split.bounds.minZ < 0.98 * alignedCube)
    {
      p.cube = alignedCube;
      p.cellSize = t.size / static_cast<double>(k);
      p.poisson.cubeSize = p.cube;
      // The same centre for every tile in its own coordinates: the lattices coincide globally.
      p.poisson.cubeCentre =
        Vec3(0.5 * t.size, 0.5 * t.size, 0.5 * (split.bounds.minZ + split.bounds.maxZ));
      p.latticeAligned = true;
    }
    else if (log)
    {
      log("tiles: the Poisson lattice is not aligned across tiles (the scene is taller than a "
          "tile's cube, or the depth is too small)");
    }
  }
  p.bandWidth = defaultBand(p.cellSize, o);
  p.weldTolerance = o.weldTolerance > 0 ? o.weldTolerance : 0.5 * p.cellSize;
  if (p.bandWidth * 2 >= t.size)
    throw Error("tiled pipeline: the seam band (" + std::to_string(p.bandWidth) +
      " m each side) does not fit a tile of " + std::to_string(t.size) +
      " m: use larger tiles or a finer depth");
  return p;
}

TileRun runTile(const TiledPlan& plan, int k, const TiledPipelineOptions& o)
{
  TileRun r;
  const SplitResult& split = plan.split;
  const Tiling& t = split.tiling;
  const int i = k % t.nx, j = k / t.nx;
  const std::int64_t n = split.pointsInTile[k];
  if (split.files[k].empty() || n < o.minTilePoints)
  {
    r.status = TileRun::SkippedFewPoints;
    return r;
  }
  const auto tt = Clock::now();
  const double ox = t.planeX(i), oy = t.planeY(j);
  std::vector<Vec3> points, normals;
  {
    const std::vector<TilePoint> raw = readTileFile(split.files[k]);
    points.reserve(raw.size());
    for (const TilePoint& p : raw)
    {
      points.emplace_back(p.x - ox, p.y - oy, p.z);
      if (split.hasNormals && o.useInputNormals)
        normals.emplace_back(p.nx, p.ny, p.nz);
    }
  }
  std::remove(split.files[k].c_str());
  auto tp = Clock::now();
  if (normals.empty())
    normals = estimateNormals(points, o.normals);
  else if (o.repairNormals)
    orientNormals(points, normals, o.normals);
  PoissonResult rec = reconstructScreenedPoisson(points, normals, plan.poisson);
  if (plan.latticeAligned)
  {
    // Lattice vertices on a cut plane come back within rounding of it: put them on it.
    const double eps = 1e-9 * plan.cube;
    for (Vec3& p : rec.mesh.points)
      for (int a = 0; a < 2; ++a)
        for (double c : { 0.0, t.size })
          if (std::abs(p[a] - c) < eps)
            p[a] = c;
  }
  if (o.trimDistance > 0)
    trimBySampleDistance(rec, o.trimDistance);
  points = {};
  normals = {};
  CropResult crop = cropToRectangle(rec.mesh, 0, t.size, 0, t.size);
  rec = PoissonResult();
  r.secondsPoisson = secondsSince(tp);
  const auto cropped = static_cast<std::int64_t>(crop.mesh.triangles.size());
  if (cropped == 0)
  {
    r.status = TileRun::SkippedNoFaces;
    r.seconds = secondsSince(tt);
    return r;
  }
  r.croppedFaces = cropped;
  // Seam sides of this tile (the scene's outer border is no seam).
  const bool left = i > 0, right = i<t.nx - 1, bottom = j> 0, top = j < t.ny - 1;
  const double inf = std::numeric_limits<double>::infinity();
  auto seamDistance = [&](const Vec3& p)
  {
    return std::min({ left ? p.x() : inf, right ? t.size - p.x() : inf, bottom ? p.y() : inf,
      top ? t.size - p.y() : inf });
  };
  const std::size_t nv = crop.mesh.points.size();
  DecimateOptions d = o.decimate;
  d.lockedMask.assign(nv, 0);
  for (std::size_t v = 0; v < nv; ++v)
  {
    const std::uint8_t b = crop.onPlane[v];
    d.lockedMask[v] = ((b & OnMinX) && left) || ((b & OnMaxX) && right) ||
        ((b & OnMinY) && bottom) || ((b & OnMaxY) && top) ||
        (o.decimateBandOnce && seamDistance(crop.mesh.points[v]) < plan.bandWidth)
      ? 1
      : 0;
  }
  // With the band locked, its faces stay whole here and the seam pass decimates them once, both
  // sides present, to the band's share of the budget; the tile spends its share on the rest.
  // (Decimated here as well, around locked seam vertices, the band came to the seam pass at
  // about the tile's density plus dense seams, and the interior paid for them.) A face with two
  // locked vertices stays too (their edge never collapses): one per edge of the band's rim.
  std::int64_t wholeFaces = 0;
  if (o.decimateBandOnce)
    for (const Tri& tri : crop.mesh.triangles)
      wholeFaces += d.lockedMask[tri[0]] + d.lockedMask[tri[1]] + d.lockedMask[tri[2]] >= 2;
  tp = Clock::now();
  std::vector<std::uint8_t> isFeature;
  if (o.features && nv >= 10)
    isFeature = computeStructureTensorFeatures(crop.mesh.points, o.featureOptions).isFeature;
  r.secondsFeatures = secondsSince(tp);
  tp = Clock::now();
  setDecimateFeatures(d, crop.mesh, isFeature);
  // The fraction of the faces this tile keeps: the global one, or an absolute target shared by
  // the points of the cores.
  const double keepHere = o.targetFaces < 0
    ? o.keep
    : static_cast<double>(o.targetFaces) * static_cast<double>(split.pointsInCore[k]) /
      static_cast<double>(split.points) / static_cast<double>(cropped);
  d.targetFaces = wholeFaces +
    static_cast<std::int64_t>(std::llround(keepHere * static_cast<double>(cropped - wholeFaces)));
  DecimateResult dec = decimate(crop.mesh, d);
  r.secondsDecimate = secondsSince(tp);
  const std::size_t ov = dec.mesh.points.size();
  std::vector<std::uint8_t> feat(ov, 0);
  if (!isFeature.empty())
    for (std::size_t v = 0; v < ov; ++v)
      feat[v] = isFeature[dec.sourceA[v]] | isFeature[dec.sourceB[v]];
  r.tileFaces = static_cast<std::int64_t>(dec.mesh.triangles.size());

  // Band: faces with a vertex closer than bandWidth to a seam side.
  std::vector<std::uint8_t> inBand(ov);
  for (std::size_t v = 0; v < ov; ++v)
    inBand[v] = seamDistance(dec.mesh.points[v]) < plan.bandWidth;
  std::vector<std::uint8_t> usedByBand(ov, 0), usedByInterior(ov, 0);
  std::vector<char> faceInBand(dec.mesh.triangles.size());
  for (std::size_t f = 0; f < dec.mesh.triangles.size(); ++f)
  {
    const Tri& tri = dec.mesh.triangles[f];
    faceInBand[f] = inBand[tri[0]] || inBand[tri[1]] || inBand[tri[2]];
    for (std::int32_t v : tri)
      (faceInBand[f] ? usedByBand : usedByInterior)[v] = 1;
  }
  // The ring: interior faces at the band's rim go to the seam pass too, all their vertices
  // locked, as context: the decimator's link condition then sees both sides of the rim and
  // never makes a band face that repeats an interior one. They are written from the piece.
  std::vector<char> faceInRing(dec.mesh.triangles.size(), 0);
  std::vector<std::uint8_t> inRing(ov, 0);
  for (std::size_t f = 0; f < dec.mesh.triangles.size(); ++f)
  {
    const Tri& tri = dec.mesh.triangles[f];
    if (faceInBand[f])
      continue;
    for (std::int32_t v : tri)
      faceInRing[f] = faceInRing[f] || (usedByBand[v] && usedByInterior[v]);
    if (faceInRing[f])
      for (std::int32_t v : tri)
        inRing[v] = 1;
  }
  const Vec3 shift(ox, oy, 0);
  std::vector<std::int32_t> seamId(ov, -1), pieceId(ov, -1);
  SeamPart& seam = r.seam;
  Piece piece;
  for (std::size_t v = 0; v < ov; ++v)
  {
    const Vec3 g = dec.mesh.points[v] + shift;
    if (usedByBand[v] || inRing[v])
    {
      seamId[v] = static_cast<std::int32_t>(seam.mesh.points.size());
      seam.mesh.points.push_back(g);
      seam.locked.push_back(inRing[v]); // shared with the piece: never moves
      seam.feature.push_back(feat[v]);
    }
    if (usedByInterior[v])
    {
      pieceId[v] = static_cast<std::int32_t>(piece.mesh.points.size());
      piece.mesh.points.push_back(g);
      piece.tag.push_back(seamId[v]); // local to the part; appendSeamPart() shifts it
    }
  }
  for (std::size_t f = 0; f < dec.mesh.triangles.size(); ++f)
  {
    const Tri& tri = dec.mesh.triangles[f];
    if (faceInBand[f] || faceInRing[f])
      seam.mesh.triangles.push_back({ seamId[tri[0]], seamId[tri[1]], seamId[tri[2]] });
    if (faceInRing[f])
      seam.context.push_back(seam.mesh.triangles.back());
    if (!faceInBand[f])
      piece.mesh.triangles.push_back({ pieceId[tri[0]], pieceId[tri[1]], pieceId[tri[2]] });
  }
  r.interiorFaces = static_cast<std::int64_t>(piece.mesh.triangles.size());
  r.pieceFile = o.scratchDir + "/" + tileName(i, j) + ".piece";
  writePiece(r.pieceFile, piece);
  r.status = TileRun::Run;
  r.seconds = secondsSince(tt);
  return r;
}

std::vector<int> assignTiles(const SplitResult& split, int processes)
{
  const int count = split.tiling.count();
  processes = std::max(1, processes);
  std::vector<int> order(count), owner(count, 0);
  for (int k = 0; k < count; ++k)
    order[k] = k;
  std::stable_sort(order.begin(), order.end(),
    [&](int a, int b) { return split.pointsInTile[a] > split.pointsInTile[b]; });
  std::vector<std::int64_t> load(processes, 0);
  for (int k : order)
  {
    const int p = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
    owner[k] = p;
    load[p] += split.pointsInTile[k];
  }
  return owner;
}

std::string describeTileRun(const TiledPlan& plan, int k, const TileRun& r)
{
  const Tiling& t = plan.split.tiling;
  const int i = k % t.nx, j = k / t.nx;
  std::ostringstream s;
  s << "tile (" << i << "," << j << "): " << plan.split.pointsInTile[k] << " points, "
    << r.croppedFaces << " faces in the core -> " << r.tileFaces << " (" << r.interiorFaces
    << " interior), " << std::fixed;
  s.precision(1);
  s << r.seconds << " s, peak " << peakResidentMiB() << " MiB";
  return s.str();
}

void writeTileRun(const std::string& path, const TileRun& r)
{
  ByteWriter w;
  w.put(TileRunMagic);
  w.put(r.status);
  w.put(r.croppedFaces);
  w.put(r.tileFaces);
  w.put(r.interiorFaces);
  w.putString(r.pieceFile);
  w.putVector(r.seam.mesh.points);
  w.putVector(r.seam.mesh.triangles);
  w.putVector(r.seam.locked);
  w.putVector(r.seam.feature);
  w.putVector(r.seam.context);
  for (double s : { r.secondsPoisson, r.secondsFeatures, r.secondsDecimate, r.seconds })
    w.put(s);
  writeBytes(path, w.Bytes);
}

TileRun readTileRun(const std::string& path)
{
  ByteReader in = readByteFile(path, TileRunMagic, "a tile result");
  TileRun r;
  r.status = in.get<std::int32_t>();
  r.croppedFaces = in.get<std::int64_t>();
  r.tileFaces = in.get<std::int64_t>();
  r.interiorFaces = in.get<std::int64_t>();
  r.pieceFile = in.getString();
  r.seam.mesh.points = in.getVector<Vec3>();
  r.seam.mesh.triangles = in.getVector<Tri>();
  r.seam.locked = in.getVector<std::uint8_t>();
  r.seam.feature = in.getVector<std::uint8_t>();
  r.seam.context = in.getVector<Tri>();
  r.secondsPoisson = in.get<double>();
  r.secondsFeatures = in.get<double>();
  r.secondsDecimate = in.get<double>();
  r.seconds = in.get<double>();
  in.expectEnd();
  const auto nv = static_cast<std::int32_t>(r.seam.mesh.points.size());
  if (r.seam.locked.size() != r.seam.mesh.points.size() ||
    r.seam.feature.size() != r.seam.mesh.points.size())
    throw Error("'" + path + "': inconsistent tile result");
  for (const auto* faces : { &r.seam.mesh.triangles, &r.seam.context })
    for (const Tri& tri : *faces)
      for (std::int32_t v : tri)
        if (v < 0 || v >= nv)
          throw Error("'" + path + "': face index out of range");
  return r;
}

std::string serializeSplit(const SplitResult& s)
{
  ByteWriter w;
  w.put(SplitMagic);
  w.put(s.tiling);
  w.put(s.bounds);
  w.put<std::uint8_t>(s.hasNormals);
  w.put(s.points);
  w.put(s.skipped);
  w.put<std::int32_t>(s.passes);
  w.putVector(s.pointsInTile);
  w.putVector(s.pointsInCore);
  w.put<std::uint64_t>(s.files.size());
  for (const std::string& f : s.files)
    w.putString(f);
  return w.Bytes;
}

SplitResult deserializeSplit(const std::string& bytes)
{
  ByteReader in(bytes, "split");
  in.expectMagic(SplitMagic, "a serialized split");
  SplitResult s;
  s.tiling = in.get<Tiling>();
  s.bounds = in.get<Bounds2>();
  s.hasNormals = in.get<std::uint8_t>() != 0;
  s.points = in.get<std::int64_t>();
  s.skipped = in.get<std::int64_t>();
  s.passes = in.get<std::int32_t>();
  s.pointsInTile = in.getVector<std::int64_t>();
  s.pointsInCore = in.getVector<std::int64_t>();
  const auto files = in.get<std::uint64_t>();
  const auto count = static_cast<std::uint64_t>(s.tiling.count());
  if (files != count || s.pointsInTile.size() != count || s.pointsInCore.size() != count)
    throw Error("split: inconsistent tile counts");
  for (std::uint64_t k = 0; k < files; ++k)
    s.files.push_back(in.getString());
  in.expectEnd();
  return s;
}

} // namespace tiles
} // namespace um
