// Decimator steps before the greedy loop: input checks, working topology and quadrics (the
// boundary search is in umDecimateBoundary.cxx, virtual pairs in umDecimateVirtual.cxx, the
// initial costs and the queue in umDecimateInitialCosts.cxx). See umDecimator.h.
#include "umDecimator.h"
#include "umMeshNormals.h"

#include "umMorton.h"
#include "umParallel.h"
#include "umRadixSort.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#ifdef __GLIBC__
#include <malloc.h> // malloc_trim
#endif

namespace um
{
namespace detail
{
void Decimator::validateInput()
{
  if (In.points.empty() || In.triangles.empty())
  {
    throw Error("decimate: empty input mesh (" + std::to_string(In.points.size()) + " points, " +
      std::to_string(In.triangles.size()) + " triangles)");
  }
  if (In.points.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
    In.triangles.size() * 3 >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    throw Error("decimate: mesh too large for 32-bit indices");
  }
  if (!allFinite(In.points))
  {
    throw Error("decimate: input has NaN or infinite coordinates");
  }
  // The indices in fixed chunks: the triangle reported is the first bad one, whatever the
  // threads.
  const std::size_t grain = 65536;
  const std::size_t np = In.points.size(), nt = In.triangles.size();
  const auto n = static_cast<std::int64_t>(np);
  std::vector<std::size_t> firstBad(chunkCount(nt, grain), nt);
  parallelChunks(
    nt, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      for (std::size_t f = b; f < e; ++f)
      {
        const Tri& t = In.triangles[f];
        if (t[0] < 0 || t[0] >= n || t[1] < 0 || t[1] >= n || t[2] < 0 || t[2] >= n)
        {
          firstBad[chunk] = f;
          return;
        }
      }
    },
    Opt.threads);
  const std::size_t bad = *std::min_element(firstBad.begin(), firstBad.end());
  for (int k = 0; bad < nt && k < 3; ++k)
  {
    const std::int64_t v = In.triangles[bad][k];
    if (v < 0 || v >= n)
    {
      std::ostringstream s;
      s << "decimate: triangle " << bad << " has point index " << v << " out of range [0," << n
        << ")";
      throw Error(s.str());
    }
  }
  if (!Opt.featureMask.empty() && Opt.featureMask.size() != In.points.size())
  {
    throw Error("decimate: featureMask has " + std::to_string(Opt.featureMask.size()) +
      " entries, expected one per point (" + std::to_string(In.points.size()) + ")");
  }
  if (!Opt.lockedMask.empty() && Opt.lockedMask.size() != In.points.size())
  {
    throw Error("decimate: lockedMask has " + std::to_string(Opt.lockedMask.size()) +
      " entries, expected one per point (" + std::to_string(In.points.size()) + ")");
  }
  for (std::size_t i = 0; i < Opt.featureEdges.size(); ++i)
  {
    const auto& e = Opt.featureEdges[i];
    if (e[0] < 0 || e[0] >= n || e[1] < 0 || e[1] >= n)
    {
      throw Error("decimate: featureEdges[" + std::to_string(i) + "] has a point index out of " +
        "range [0," + std::to_string(n) + ")");
    }
  }
  if (Opt.penalty == FeaturePenalty::Lines && Opt.virtualPairDistance > 0)
  {
    throw Error("decimate: FeaturePenalty::Lines does not combine with virtual pairs");
  }
  if (!(Opt.featureEdgeWeight >= 0) || !std::isfinite(Opt.featureEdgeWeight))
  {
    throw Error("decimate: featureEdgeWeight must be finite and >= 0");
  }
  if (!(Opt.lineApexRadius >= 0) || !std::isfinite(Opt.lineApexRadius))
  {
    throw Error("decimate: lineApexRadius must be finite and >= 0");
  }
  if (!(Opt.targetReduction >= 0 && Opt.targetReduction < 1))
  {
    throw Error("decimate: targetReduction must be in [0,1)");
  }
  if (!std::isfinite(Opt.virtualPairDistance))
  {
    throw Error("decimate: virtualPairDistance must be finite");
  }
  if (Opt.virtualPairDistance > 0 && (Opt.preventNonManifold || Opt.preserveTopology))
  {
    // The link condition rejects every pair that is not an edge and preserveTopology forbids
    // joining components, which is all virtual pairs do.
    throw Error("decimate: virtual pairs (virtualPairDistance > 0) join separate parts: turn off "
                "both preventNonManifold and preserveTopology to use them");
  }
  if (!(Opt.areaWeighting >= 0 && Opt.areaWeighting <= 1))
  {
    throw Error("decimate: areaWeighting must be in [0,1]");
  }
  if (Opt.maxValence < 0)
  {
    throw Error("decimate: maxValence must be >= 0 (0: no limit)");
  }
  if (!std::isfinite(Opt.penaltyScale) || !std::isfinite(Opt.featureWeight) ||
    !std::isfinite(Opt.boundaryWeight) || Opt.boundaryWeight < 0 || Opt.featureWeight < 0)
  {
    throw Error(
      "decimate: penaltyScale, featureWeight, boundaryWeight must be finite (weights >= 0)");
  }
  const auto weightOk = [](double w) { return std::isfinite(w) && w >= 0; };
  if (!weightOk(Opt.ltVolumeWeight) || !weightOk(Opt.ltBoundaryWeight) ||
    !weightOk(Opt.ltShapeWeight))
  {
    throw Error("decimate: the Lindstrom-Turk weights must be finite and >= 0");
  }
  // The same range as the VTK property and the CLI: a caller of the core gets no unbounded run.
  if (Opt.fitIterations < 0 || Opt.fitIterations > 100)
  {
    throw Error("decimate: fitIterations must be in [0,100]");
  }
  if (!weightOk(Opt.fitFeatureWeight) || !weightOk(Opt.fitNormalWeight))
  {
    throw Error("decimate: fitFeatureWeight and fitNormalWeight must be finite and >= 0");
  }
}

void Decimator::buildTopology()
{
  const std::size_t nIn = In.points.size();
  // Referenced points only (0 in work), and their bounding box. Every thread stores the same
  // value (relaxed atomic stores), and min/max per chunk combined in chunk order are exact: the
  // result does not depend on the threads.
  const std::size_t scanGrain = 65536;
  ScratchVec<std::int32_t> work(nIn);
  parallelFor(
    nIn, [&](std::size_t v) { work[v] = -1; }, Opt.threads, scanGrain);
  parallelFor(
    In.triangles.size(),
    [&](std::size_t i)
    {
      const Tri& t = In.triangles[i];
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
      {
        for (int k = 0; k < 3; ++k)
        {
          relaxedStore(work[t[k]], 0);
        }
      }
    },
    Opt.threads, scanGrain);
  struct Box
  {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
    std::size_t n = 0;
  };
  std::vector<Box> boxes(chunkCount(nIn, scanGrain));
  parallelChunks(
    nIn, scanGrain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      Box& x = boxes[chunk];
      for (std::size_t v = b; v < e; ++v)
      {
        if (work[v] == 0)
        {
          x.lo = x.lo.cwiseMin(In.points[v]);
          x.hi = x.hi.cwiseMax(In.points[v]);
          ++x.n;
        }
      }
    },
    Opt.threads);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  std::size_t nRef = 0;
  for (const Box& x : boxes)
  {
    lo = lo.cwiseMin(x.lo);
    hi = hi.cwiseMax(x.hi);
    nRef += x.n;
  }
  if (nRef == 0)
  {
    throw Error("decimate: input has no non-degenerate triangle");
  }
  // Queue keys are floats and a collapse cost grows like (extent)^4 (an area times a squared
  // distance): beyond this extent late costs pass the float range (3.4e38), become inf and
  // read as blocked pairs, so the decimation would silently stop (a sphere of radius 1e18 was
  // returned undecimated). The offset does not matter: positions are taken about the centre.
  constexpr double kMaxExtent = 1e9;
  const double extent = (hi - lo).maxCoeff();
  if (!(extent <= kMaxExtent))
  {
    std::ostringstream msg;
    msg << "decimate: the mesh spans " << extent << " units, more than " << kMaxExtent
        << ": its collapse costs would overflow; scale the input down";
    throw Error(msg.str());
  }
  Center = 0.5 * (lo + hi);
  NV = nRef;

  // Working vertex order: Morton order of the positions (cache locality of the whole run);
  // ties by input index (the radix sort is stable and the points enter in index order), so the
  // order is deterministic.
  {
    packIndices(
      nIn, scanGrain, [&](std::size_t v) { return work[v] == 0; }, Orig, Opt.threads);
    ScratchVec<std::uint64_t> key(nRef);
    const double ext = std::max((hi - lo).maxCoeff(), 1e-300);
    const double scale = 2097151.0 / ext;
    parallelFor(
      nRef,
      [&](std::size_t i)
      {
        const Vec3 q = (In.points[Orig[i]] - lo) * scale;
        key[i] = spreadBits3(static_cast<std::uint64_t>(q.x())) |
          spreadBits3(static_cast<std::uint64_t>(q.y())) << 1 |
          spreadBits3(static_cast<std::uint64_t>(q.z())) << 2;
      },
      Opt.threads, 8192);
    radixSortByKey(key, Orig, Opt.threads);
    if (Opt.fitIterations > 0)
    {
      FitSamples.assign(Orig.begin(), Orig.begin() + nRef);
      if (Opt.fitNormalWeight > 0)
      {
        // The input's vertex normals (area weighted), before the triangles may be released; none
        // at a vertex whose faces turn more than 20 degrees from it: on a crease the mean normal
        // is neither side's, and it would round the crease (a cube's corners moved).
        const std::vector<Vec3> vn = areaWeightedVertexNormals(In);
        const double cosCrease = std::cos(20.0 * M_PI / 180.0);
        std::vector<std::uint8_t> crease(In.points.size(), 0);
        for (const Tri& t : In.triangles)
        {
          const Vec3 n = areaNormal(In.points, t);
          const double l = n.norm();
          if (!(l > 0))
          {
            continue;
          }
          for (int k = 0; k < 3; ++k)
          {
            if (n.dot(vn[t[k]]) < cosCrease * l)
            {
              crease[t[k]] = 1;
            }
          }
        }
        FitNormals.resize(nRef);
        for (std::size_t s = 0; s < nRef; ++s)
        {
          const std::int32_t o = FitSamples[s];
          FitNormals[s] = crease[o] ? Vec3::Zero() : vn[o];
        }
      }
    }
    parallelFor(
      nRef, [&](std::size_t i) { work[Orig[i]] = static_cast<std::int32_t>(i); }, Opt.threads,
      8192);
  }

  // Faces (with a repeated index dropped: they carry no surface) in order of their smallest
  // working vertex, ties in input order: a stable sort of (smallest vertex << 32 | triangle),
  // by the high half only (dropped triangles get the largest key and end up last).
  {
    const std::size_t nt = In.triangles.size();
    ScratchVec<std::uint64_t> order(nt);
    NF = parallelReduce(
      nt, 65536, std::size_t(0),
      [&](std::size_t b, std::size_t e)
      {
        std::size_t kept = 0;
        for (std::size_t i = b; i < e; ++i)
        {
          const Tri& t = In.triangles[i];
          std::uint64_t k = ~std::uint64_t(0);
          if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
          {
            const std::int32_t m = std::min(work[t[0]], std::min(work[t[1]], work[t[2]]));
            k = static_cast<std::uint64_t>(m) << 32 | i;
            ++kept;
          }
          order[i] = k;
        }
        return kept;
      },
      [](std::size_t acc, std::size_t kept) { return acc + kept; }, Opt.threads);
    radixSort(order, Opt.threads, 32);
    if (Cuts)
    {
      F.reserve(NF + 2 * MaxCuts); // the caps of handle cuts: no reallocation mid-run
    }
    F.resize(NF);
    // With the faces: their ancestor normals, and the mean face area of the quadric weights
    // (computeQuadrics()) from the same cross products, per-chunk sums added in chunk order
    // (independent of the threads). The corners are taken as the vertex records will hold
    // them (input point minus centre), so the products are those of the working positions.
    const std::size_t grain = 8192;
    const double areaSum = parallelReduce(
      NF, grain, 0.0,
      [&](std::size_t b, std::size_t e)
      {
        double sum = 0;
        for (std::size_t f = b; f < e; ++f)
        {
          const Tri& t = In.triangles[order[f] & 0xFFFFFFFFu];
          Face& fc = F[f];
          for (int k = 0; k < 3; ++k)
          {
            fc.v[k] = work[t[k]];
          }
          const Vec3 a = In.points[t[0]] - Center;
          const Vec3 c = ((In.points[t[1]] - Center) - a).cross((In.points[t[2]] - Center) - a);
          fc.n0 = encodeNormal(c);
          sum += c.norm();
        }
        return 0.5 * sum;
      },
      [](double acc, double area) { return acc + area; }, Opt.threads);
    MeanFaceArea = areaSum / static_cast<double>(NF);
  }
  if (Lines)
  {
    // The feature edges in working ids (pairs with an unreferenced end are not mesh edges).
    LineEdges.clear();
    for (const auto& e : Opt.featureEdges)
    {
      const std::int32_t a = work[e[0]], b = work[e[1]];
      if (a >= 0 && b >= 0 && a != b)
      {
        LineEdges.push_back({ a, b });
      }
    }
  }
  ScratchVec<std::int32_t>().swap(work);
  // The input triangles are not read again: freeing them before the vertex records exist takes
  // them off the peak.
  if (ReleaseTriangles)
  {
    std::vector<Tri>().swap(*ReleaseTriangles);
#ifdef __GLIBC__
    // A block freed inside glibc's heap (not mmapped: the mmap threshold grows after earlier
    // large frees) stays resident until trimmed; measured in the VTK filter on the 1.485M mesh:
    // 145 instead of 136 bytes per input face at peak without this.
    malloc_trim(0);
#endif
  }

  LiveFaces = NF;
  if (Cuts)
  {
    // The copies of handle cuts (3 a cut) are appended: no reallocation mid-run.
    for (auto* a : { &SrcA, &SrcB })
    {
      a->reserve(NV + 3 * MaxCuts);
    }
    V.reserve(NV + 3 * MaxCuts);
    SrcT.reserve(NV + 3 * MaxCuts);
    HPos.reserve(NV + 3 * MaxCuts);
  }
  V.resize(NV);
  SrcA.resize(NV);
  SrcB.resize(NV);
  SrcT.resize(NV);
  const bool lockFeatures = Opt.penalty == FeaturePenalty::Lock;
  const int nt = resolveThreads(Opt.threads);
  // Vertex records and corner lists (linkCorners()), each thread a range of vertices.
  parallelChunks(
    NV, (NV + nt - 1) / nt,
    [&](std::size_t, std::size_t vb, std::size_t ve)
    {
      for (std::size_t v = vb; v < ve; ++v)
      {
        Vertex& x = V[v];
        x.mark = 0; // head: linkCorners()
        x.partner = -1;
        const std::int32_t o = Orig[v];
        x.p = In.points[o] - Center;
        std::uint8_t fl = 0;
        if (!Opt.lockedMask.empty() && Opt.lockedMask[o])
        {
          fl |= kLocked;
        }
        if (!Opt.featureMask.empty() && Opt.featureMask[o] && Opt.penalty != FeaturePenalty::Lines)
        {
          fl |= lockFeatures ? kLocked : kFeature;
        }
        x.flags = fl;
        SrcA[v] = SrcB[v] = o;
        SrcT[v] = 0.f;
      }
      linkCorners(vb, ve);
    },
    nt);
  HPos.resize(NV); // set by initialCosts()
}

// The corner lists of the vertices [vb, ve), in increasing corner order, from the faces' corners
// (dead faces included: their corners are unlinked lazily). A thread owning a vertex range
// scans all corners (a cheap sequential read) and links only its own, so no two threads write
// the same list and the lists do not depend on the thread count.
void Decimator::linkCorners(std::size_t vb, std::size_t ve)
{
  for (std::size_t v = vb; v < ve; ++v)
  {
    V[v].head = -1;
  }
  const auto b = static_cast<std::int32_t>(vb), e = static_cast<std::int32_t>(ve);
  for (std::size_t c = 3 * NF; c-- > 0;)
  {
    const std::int32_t v = corner(static_cast<std::int32_t>(c));
    if (v >= b && v < e)
    {
      nextOf(static_cast<std::int32_t>(c)) = V[v].head;
      V[v].head = static_cast<std::int32_t>(c);
    }
  }
}

void Decimator::computeQuadrics()
{
  const PairCost::FaceWeight weight(Opt, MeanFaceArea);
  // Face planes. Each thread owns a range of vertices and scans the faces in order, computing
  // the plane of a face once if it has a vertex of its range and adding it to those vertices:
  // every quadric gets its planes in increasing face order, the order of its corner list, so
  // it is the sum a walk of the ring gives (and does not depend on the threads), with one plane
  // per face instead of one per corner.
  const int nt = resolveThreads(Opt.threads);
  parallelChunks(
    NV, (NV + nt - 1) / nt,
    [&](std::size_t, std::size_t vb, std::size_t ve)
    {
      for (std::size_t v = vb; v < ve; ++v)
      {
        V[v].q.setZero();
      }
      const auto b = static_cast<std::int32_t>(vb), e = static_cast<std::int32_t>(ve);
      for (std::size_t f = 0; f < NF; ++f)
      {
        const Face& fc = F[f];
        const bool in0 = fc.v[0] >= b && fc.v[0] < e;
        const bool in1 = fc.v[1] >= b && fc.v[1] < e;
        const bool in2 = fc.v[2] >= b && fc.v[2] < e;
        if (!(in0 || in1 || in2))
        {
          continue;
        }
        const Vec3& p0 = V[fc.v[0]].p;
        const Vec3 c = (V[fc.v[1]].p - p0).cross(V[fc.v[2]].p - p0);
        const double len = c.norm();
        if (len > 0)
        {
          const Vec3 n = c / len;
          const double d = -n.dot(p0), w = weight(len);
          for (int k = 0; k < 3; ++k)
          {
            if (k == 0 ? in0 : k == 1 ? in1 : in2)
            {
              V[fc.v[k]].q.addPlane(n, d, w);
            }
          }
        }
      }
    },
    nt);
  // Boundary vertices (an edge with one face): their flags and constraint planes. Without
  // virtual pairs this is done by initialCosts(), whose ring walks find the candidates; the
  // virtual pairs are chosen before the costs and need the boundary locks.
  if (!searchBoundary() || !Virtual)
  {
    return;
  }
  parallelChunks(
    NV, 4096,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::int32_t, std::int32_t>> cnt;
      std::vector<std::int32_t> cntN;
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        if (!closedFan(v))
        {
          markBoundary(v, cnt, cntN);
        }
      }
    },
    Opt.threads);
}

} // namespace detail
} // namespace um
