#include "umTiledPipeline.h"

#include "umDecimateFeatureEdges.h"
#include "umTileCrop.h"
#include "umTileMeshIO.h"
#include "umTileSeam.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <string>

namespace um
{
namespace tiles
{
namespace
{
// The feature rule of one decimation: Lines gets the mesh's own crease lines (edges sharper than
// 30 degrees between marked vertices, as vtkFeaturePreservingDecimate derives them), the other
// penalties the mask itself.
void setFeatures(DecimateOptions& d, const TriangleMesh& mesh, const std::vector<std::uint8_t>& mask)
{
  d.featureMask = mask;
  if (d.penalty == FeaturePenalty::Lines)
  {
    d.featureEdges = mask.empty() ? std::vector<std::array<std::int32_t, 2>>()
                                  : dihedralFeatureEdges(mesh, mask, FeatureEdgeOptions());
    d.featureMask.clear();
  }
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t)
{
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct SeamMesh
{
  TriangleMesh mesh;
  std::vector<int> tile;
  std::vector<std::uint8_t> locked, feature;
  std::vector<Tri> context; ///< ring faces (also in the pieces), indices before the zip
};

std::string tileName(int i, int j)
{
  return "tile_" + std::to_string(i) + "_" + std::to_string(j);
}
} // namespace

double peakResidentMiB()
{
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
  {
    if (line.rfind("VmHWM:", 0) == 0)
    {
      std::istringstream s(line.substr(6));
      double kb = 0;
      s >> kb;
      return kb / 1024.0;
    }
  }
  return 0;
}

TiledPipelineReport runTiledPipeline(const std::string& input, const TiledPipelineOptions& o)
{
  auto log = [&](const std::string& s)
  {
    if (o.log)
      o.log(s);
  };
  if (!(o.keep > 0 && o.keep <= 1) && o.targetFaces < 0)
    throw Error("tiled pipeline: keep must be in (0, 1]");
  TiledPipelineReport r;
  if (o.tiling.tileSize > 0)
  {
    // The band check of below, before a pass over the input.
    const double size = o.tiling.tileSize,
                 margin = o.tiling.margin < 0 ? 0.1 * size : o.tiling.margin;
    const double cell = (size + 2 * margin) * o.poisson.scale / std::pow(2.0, o.poisson.depth);
    const double band = o.bandWidth > 0
      ? o.bandWidth
      : cell * std::max(4.0, 3.0 / std::sqrt(o.targetFaces >= 0 ? 0.1 : o.keep));
    if (band * 2 >= size)
      throw Error("tiled pipeline: the seam band (" + std::to_string(band) +
        " each side) does not fit a tile of " + std::to_string(size) +
        ": use larger tiles or a finer depth");
  }
  auto t0 = Clock::now();
  r.split = splitIntoTiles(input, o.scratchDir, o.tiling);
  r.secondsSplit = since(t0);
  const Tiling& t = r.split.tiling;
  {
    std::ostringstream s;
    s << "split: " << r.split.points << " points into " << t.nx << " x " << t.ny << " tiles of "
      << t.size << " m (margin " << t.margin << " m, origin " << std::fixed << t.originX << ", "
      << t.originY << "), " << r.split.passes << " read(s) of the input";
    log(s.str());
  }
  double cube = (t.size + 2 * t.margin) * o.poisson.scale;
  r.cellSize = cube / std::pow(2.0, o.poisson.depth);
  PoissonOptions poisson = o.poisson;
  if (o.alignLattice)
  {
    // cell = size / k, k even (so the cut planes at 0 and size are lattice planes), and the
    // cube 2^depth cells, at least as large as the tile with its margins times scale.
    const double res = std::pow(2.0, o.poisson.depth);
    auto k = static_cast<long>(std::floor(t.size * res / cube));
    k -= k % 2;
    const double alignedCube = k >= 2 ? res * t.size / static_cast<double>(k) : 0;
    if (k >= 2 && r.split.bounds.maxZ - r.split.bounds.minZ < 0.98 * alignedCube)
    {
      cube = alignedCube;
      r.cellSize = t.size / static_cast<double>(k);
      poisson.cubeSize = cube;
      // The same centre for every tile in its own coordinates: the lattices coincide globally.
      poisson.cubeCentre =
        Vec3(0.5 * t.size, 0.5 * t.size, 0.5 * (r.split.bounds.minZ + r.split.bounds.maxZ));
      r.latticeAligned = true;
    }
    else
    {
      log("tiles: the Poisson lattice is not aligned across tiles (the scene is taller than a "
          "tile's cube, or the depth is too small)");
    }
  }
  const double keepForTiles = o.targetFaces >= 0 ? -1 : o.keep;
  r.bandWidth = o.bandWidth > 0
    ? o.bandWidth
    : r.cellSize * std::max(4.0, 3.0 / std::sqrt(o.targetFaces >= 0 ? 0.1 : o.keep));
  r.weldTolerance = o.weldTolerance > 0 ? o.weldTolerance : 0.5 * r.cellSize;
  if (r.bandWidth * 2 >= t.size)
    throw Error("tiled pipeline: the seam band (" + std::to_string(r.bandWidth) +
      " m each side) does not fit a tile of " + std::to_string(t.size) +
      " m: use larger tiles or a finer depth");

  // Per tile.
  SeamMesh seam;
  std::vector<std::string> pieceFiles(t.count());
  t0 = Clock::now();
  std::int64_t pointsSeen = 0;
  for (int k = 0; k < t.count(); ++k)
  {
    const int i = k % t.nx, j = k / t.nx;
    const std::int64_t n = r.split.pointsInTile[k];
    r.largestTilePoints = std::max(r.largestTilePoints, n);
    if (r.split.files[k].empty() || n < o.minTilePoints)
    {
      if (n > 0 && r.tilesSkipped < 10)
        log("tile (" + std::to_string(i) + "," + std::to_string(j) + "): skipped, " +
          std::to_string(n) + " points (fewer than " + std::to_string(o.minTilePoints) +
          " with the margin)");
      ++r.tilesSkipped;
      continue;
    }
    const auto tt = Clock::now();
    const double ox = t.planeX(i), oy = t.planeY(j);
    std::vector<Vec3> points, normals;
    {
      const std::vector<TilePoint> raw = readTileFile(r.split.files[k]);
      points.reserve(raw.size());
      for (const TilePoint& p : raw)
      {
        points.emplace_back(p.x - ox, p.y - oy, p.z);
        if (r.split.hasNormals && o.useInputNormals)
          normals.emplace_back(p.nx, p.ny, p.nz);
      }
    }
    std::remove(r.split.files[k].c_str());
    auto tp = Clock::now();
    if (normals.empty())
      normals = estimateNormals(points, o.normals);
    else if (o.repairNormals)
      orientNormals(points, normals, o.normals);
    PoissonResult rec = reconstructScreenedPoisson(points, normals, poisson);
    if (r.latticeAligned)
    {
      // Lattice vertices on a cut plane come back within rounding of it: put them on it.
      const double eps = 1e-9 * cube;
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
    r.secondsPoisson += since(tp);
    const auto cropped = static_cast<std::int64_t>(crop.mesh.triangles.size());
    if (cropped == 0)
    {
      log("tile (" + std::to_string(i) + "," + std::to_string(j) + "): no faces inside the core");
      ++r.tilesSkipped;
      continue;
    }
    r.croppedFaces += cropped;
    pointsSeen += r.split.pointsInCore[k];
    // Seam sides of this tile (the scene's outer border is no seam).
    const bool left = i > 0, right = i<t.nx - 1, bottom = j> 0, top = j < t.ny - 1;
    const std::size_t nv = crop.mesh.points.size();
    DecimateOptions d = o.decimate;
    d.lockedMask.assign(nv, 0);
    for (std::size_t v = 0; v < nv; ++v)
    {
      const std::uint8_t b = crop.onPlane[v];
      d.lockedMask[v] = ((b & OnMinX) && left) || ((b & OnMaxX) && right) ||
          ((b & OnMinY) && bottom) || ((b & OnMaxY) && top)
        ? 1
        : 0;
    }
    tp = Clock::now();
    std::vector<std::uint8_t> isFeature;
    if (o.features && nv >= 10)
      isFeature = computeStructureTensorFeatures(crop.mesh.points, o.featureOptions).isFeature;
    r.secondsFeatures += since(tp);
    tp = Clock::now();
    setFeatures(d, crop.mesh, isFeature);
    d.targetFaces = keepForTiles > 0
      ? static_cast<std::int64_t>(std::llround(keepForTiles * static_cast<double>(cropped)))
      : -1;
    if (keepForTiles <= 0)
    {
      // An absolute target: share it by the points of the cores.
      d.targetFaces = static_cast<std::int64_t>(std::llround(static_cast<double>(o.targetFaces) *
        static_cast<double>(r.split.pointsInCore[k]) / static_cast<double>(r.split.points)));
    }
    DecimateResult dec = decimate(crop.mesh, d);
    r.secondsDecimate += since(tp);
    const std::size_t ov = dec.mesh.points.size();
    std::vector<std::uint8_t> feat(ov, 0);
    if (!isFeature.empty())
      for (std::size_t v = 0; v < ov; ++v)
        feat[v] = isFeature[dec.sourceA[v]] | isFeature[dec.sourceB[v]];
    r.tileFaces += static_cast<std::int64_t>(dec.mesh.triangles.size());

    // Band: faces with a vertex closer than bandWidth to a seam side.
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<std::uint8_t> inBand(ov);
    for (std::size_t v = 0; v < ov; ++v)
    {
      const Vec3& p = dec.mesh.points[v];
      const double dist = std::min({ left ? p.x() : inf, right ? t.size - p.x() : inf,
        bottom ? p.y() : inf, top ? t.size - p.y() : inf });
      inBand[v] = dist < r.bandWidth;
    }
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
    Piece piece;
    for (std::size_t v = 0; v < ov; ++v)
    {
      const Vec3 g = dec.mesh.points[v] + shift;
      if (usedByBand[v] || inRing[v])
      {
        seamId[v] = static_cast<std::int32_t>(seam.mesh.points.size());
        seam.mesh.points.push_back(g);
        seam.tile.push_back(k);
        seam.locked.push_back(inRing[v]); // shared with the piece: never moves
        seam.feature.push_back(feat[v]);
      }
      if (usedByInterior[v])
      {
        pieceId[v] = static_cast<std::int32_t>(piece.mesh.points.size());
        piece.mesh.points.push_back(g);
        piece.tag.push_back(seamId[v]);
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
    r.interiorFaces += static_cast<std::int64_t>(piece.mesh.triangles.size());
    pieceFiles[k] = o.scratchDir + "/" + tileName(i, j) + ".piece";
    writePiece(pieceFiles[k], piece);
    ++r.tilesRun;
    std::ostringstream s;
    s << "tile (" << i << "," << j << "): " << n << " points, " << cropped
      << " faces in the core -> " << dec.mesh.triangles.size() << " ("
      << piece.mesh.triangles.size() << " interior), " << std::fixed;
    s.precision(1);
    s << since(tt) << " s, peak " << peakResidentMiB() << " MiB";
    log(s.str());
  }
  r.secondsTiles = since(t0);
  if (r.tilesSkipped >= 10)
    log(std::to_string(r.tilesSkipped) + " tiles skipped in all (empty or too few points)");
  if (r.tilesRun == 0)
    throw Error("tiled pipeline: no tile could be reconstructed (" +
      std::to_string(r.split.points) + " points; every tile has fewer than " +
      std::to_string(o.minTilePoints) + " or no faces)");

  // Seam pass: zip, then re-decimate the bands to the global budget.
  t0 = Clock::now();
  ZipOptions zo;
  zo.weldTolerance = r.weldTolerance;
  std::vector<std::int32_t> zipIndex;
  r.zip = zipSeams(seam.mesh, seam.tile, t, zo, { &seam.locked, &seam.feature }, &zipIndex);
  r.bandFacesBefore = static_cast<std::int64_t>(seam.mesh.triangles.size());
  r.targetFaces = o.targetFaces >= 0
    ? o.targetFaces
    : static_cast<std::int64_t>(std::llround(o.keep * static_cast<double>(r.croppedFaces)));
  const auto contextFaces = static_cast<std::int64_t>(seam.context.size());
  r.bandFacesBefore -= contextFaces;
  const std::int64_t bandTarget =
    std::max<std::int64_t>(0, r.targetFaces - r.interiorFaces) + contextFaces;
  TriangleMesh seamOut;
  std::vector<std::int32_t> seamToOut(seam.mesh.points.size(), -1);
  if (bandTarget < r.bandFacesBefore + contextFaces && !seam.mesh.triangles.empty())
  {
    DecimateOptions d = o.decimate;
    d.targetFaces = bandTarget;
    d.lockedMask = seam.locked;
    setFeatures(d, seam.mesh, o.features ? seam.feature : std::vector<std::uint8_t>());
    DecimateResult dec = decimate(seam.mesh, d);
    for (std::size_t v = 0; v < dec.mesh.points.size(); ++v)
      if (dec.sourceA[v] == dec.sourceB[v] &&
        dec.mesh.points[v] == seam.mesh.points[dec.sourceA[v]])
        seamToOut[dec.sourceA[v]] = static_cast<std::int32_t>(v);
    seamOut = std::move(dec.mesh);
  }
  else
  {
    seamOut = seam.mesh;
    for (std::size_t v = 0; v < seamToOut.size(); ++v)
      seamToOut[v] = static_cast<std::int32_t>(v);
  }
  for (std::size_t v = 0; v < seam.locked.size(); ++v)
    if (seam.locked[v] && seamToOut[v] < 0)
      throw Error("tiled pipeline: the seam pass lost a locked rim vertex "
                  "(internal error)");
  {
    // Drop the context faces again (their vertices were locked, so they came through as they were).
    std::set<std::array<std::int32_t, 3>> context;
    for (const Tri& f : seam.context)
    {
      std::array<std::int32_t, 3> key{ seamToOut[zipIndex[f[0]]], seamToOut[zipIndex[f[1]]],
        seamToOut[zipIndex[f[2]]] };
      std::sort(key.begin(), key.end());
      context.insert(key);
    }
    std::vector<Tri> kept;
    kept.reserve(seamOut.triangles.size());
    for (const Tri& f : seamOut.triangles)
    {
      std::array<std::int32_t, 3> key{ f[0], f[1], f[2] };
      std::sort(key.begin(), key.end());
      auto it = context.find(key);
      if (it != context.end())
        context.erase(it);
      else
        kept.push_back(f);
    }
    if (!context.empty())
      throw Error("tiled pipeline: the seam pass changed a context face (internal error)");
    seamOut.triangles.swap(kept);
  }
  r.bandFacesAfter = static_cast<std::int64_t>(seamOut.triangles.size());
  r.secondsSeams = since(t0);
  seam.mesh = TriangleMesh();

  // Outputs: the merged mesh streamed (seam faces first, then each piece, rim
  // vertices shared), and per tile its piece plus the seam faces whose centroid
  // lies in its core.
  t0 = Clock::now();
  std::vector<std::vector<std::int32_t>> seamFacesOf(o.tileDir.empty() ? 0 : t.count());
  if (!o.tileDir.empty())
    for (std::size_t f = 0; f < seamOut.triangles.size(); ++f)
    {
      const Tri& tri = seamOut.triangles[f];
      const Vec3 c = (seamOut.points[tri[0]] + seamOut.points[tri[1]] + seamOut.points[tri[2]]) / 3;
      seamFacesOf[t.coreTile(c.x(), c.y())].push_back(static_cast<std::int32_t>(f));
    }
  std::unique_ptr<PlyStreamWriter> merged;
  if (!o.merged.empty())
  {
    merged.reset(new PlyStreamWriter(o.merged));
    for (const Vec3& p : seamOut.points)
      merged->addVertex(p);
    for (const Tri& tri : seamOut.triangles)
      merged->addFace(tri[0], tri[1], tri[2]);
  }
  r.finalFaces = static_cast<std::int64_t>(seamOut.triangles.size());
  r.finalVertices = static_cast<std::int64_t>(seamOut.points.size());
  for (int k = 0; k < t.count(); ++k)
  {
    const int i = k % t.nx, j = k / t.nx;
    Piece piece;
    if (!pieceFiles[k].empty())
    {
      piece = readPiece(pieceFiles[k]);
      std::remove(pieceFiles[k].c_str());
    }
    // Piece vertex -> seam output vertex (rim) or -1.
    std::vector<std::int32_t> rim(piece.mesh.points.size(), -1);
    for (std::size_t v = 0; v < rim.size(); ++v)
      if (piece.tag[v] >= 0)
        rim[v] = seamToOut[zipIndex[piece.tag[v]]];
    if (merged)
    {
      std::vector<std::int64_t> id(piece.mesh.points.size());
      for (std::size_t v = 0; v < id.size(); ++v)
        id[v] = rim[v] >= 0 ? rim[v] : merged->addVertex(piece.mesh.points[v]);
      for (const Tri& tri : piece.mesh.triangles)
        merged->addFace(id[tri[0]], id[tri[1]], id[tri[2]]);
    }
    r.finalFaces += static_cast<std::int64_t>(piece.mesh.triangles.size());
    for (std::int32_t x : rim)
      r.finalVertices += x < 0;
    if (!o.tileDir.empty() && (!piece.mesh.triangles.empty() || !seamFacesOf[k].empty()))
    {
      TriangleMesh out = piece.mesh;
      std::vector<std::int32_t> local(seamOut.points.size(), -1);
      for (std::size_t v = 0; v < rim.size(); ++v)
        if (rim[v] >= 0)
          local[rim[v]] = static_cast<std::int32_t>(v);
      for (std::int32_t f : seamFacesOf[k])
      {
        Tri tri = seamOut.triangles[f];
        for (std::int32_t& v : tri)
        {
          if (local[v] < 0)
          {
            local[v] = static_cast<std::int32_t>(out.points.size());
            out.points.push_back(seamOut.points[v]);
          }
          v = local[v];
        }
        out.triangles.push_back(tri);
      }
      writePly(o.tileDir + "/" + tileName(i, j) + ".ply", out);
    }
  }
  if (merged)
  {
    merged->finish();
  }
  r.secondsWrite = since(t0);
  return r;
}
} // namespace tiles
} // namespace um
