// Decimator steps before the greedy loop: input checks, working topology, quadrics, virtual
// pairs, initial costs and the cost refresh. See umDecimator.h.
#include "umDecimator.h"

#include "umKdTree.h"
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
    std::vector<std::size_t> partKept(chunkCount(nt, 65536), 0);
    parallelChunks(
      nt, 65536,
      [&](std::size_t chunk, std::size_t b, std::size_t e)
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
        partKept[chunk] = kept;
      },
      Opt.threads);
    NF = 0;
    for (std::size_t k : partKept)
    {
      NF += k;
    }
    radixSort(order, Opt.threads, 32);
    F.resize(NF);
    // With the faces: their ancestor normals, and the mean face area of the quadric weights
    // (computeQuadrics()) from the same cross products, per-chunk sums added in chunk order
    // (independent of the threads). The corners are taken as the vertex records will hold
    // them (input point minus centre), so the products are those of the working positions.
    const std::size_t grain = 8192;
    std::vector<double> partArea(chunkCount(NF, grain), 0.0);
    parallelChunks(
      NF, grain,
      [&](std::size_t chunk, std::size_t b, std::size_t e)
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
        partArea[chunk] = 0.5 * sum;
      },
      Opt.threads);
    double areaSum = 0;
    for (double a : partArea)
    {
      areaSum += a;
    }
    MeanFaceArea = areaSum / static_cast<double>(NF);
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
        if (!Opt.featureMask.empty() && Opt.featureMask[o])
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

// True when no edge at v has exactly one face (FanCheck, see umDecimator.h).
bool Decimator::closedFan(std::int32_t v) const
{
  FanCheck fan;
  walkConst(v, [&](std::int32_t, std::int32_t f, std::int32_t k) { fan.add(F[f], k); });
  return fan.closed();
}

// The exact boundary test of v (an edge at v with one face): marks v kBoundary (and kLocked with
// lockBoundary) and adds its boundary constraint planes, after its face planes. Returns whether
// v is a boundary vertex. cnt, cntN: scratch.
bool Decimator::markBoundary(std::int32_t v, std::vector<std::pair<std::int32_t, std::int32_t>>& cnt,
  std::vector<std::int32_t>& cntN)
{
  const bool boundary = boundaryPlanes();
  Quadric& Q = V[v].q;
  cnt.clear(); // (neighbour, face)
  cntN.clear();
  walkConst(v,
    [&](std::int32_t, std::int32_t f, std::int32_t k)
    {
      for (int j = 1; j <= 2; ++j)
      {
        const std::int32_t x = corner(3 * f + (k + j) % 3);
        std::size_t i = 0;
        for (; i < cnt.size(); ++i)
        {
          if (cnt[i].first == x)
          {
            break;
          }
        }
        if (i == cnt.size())
        {
          cnt.emplace_back(x, f);
          cntN.push_back(1);
        }
        else
        {
          ++cntN[i];
        }
      }
    });
  bool isBoundary = false;
  for (std::size_t i = 0; i < cnt.size(); ++i)
  {
    if (cntN[i] != 1)
    {
      continue;
    }
    isBoundary = true;
    if (!boundary)
    {
      continue;
    }
    const std::int32_t f = cnt[i].second;
    const Vec3& p0 = V[corner(3 * f)].p;
    const Vec3& p1 = V[corner(3 * f + 1)].p;
    const Vec3& p2 = V[corner(3 * f + 2)].p;
    const Vec3 fn = (p1 - p0).cross(p2 - p0);
    const Vec3 ed = V[cnt[i].first].p - V[v].p;
    Vec3 bn = ed.cross(fn);
    const double bl = bn.norm();
    if (bl > 0)
    {
      bn /= bl;
      Q.addPlane(bn, -bn.dot(V[v].p), Opt.boundaryWeight * ed.squaredNorm());
    }
  }
  if (isBoundary)
  {
    V[v].flags |= kBoundary | (Opt.lockBoundary ? kLocked : 0);
  }
  return isBoundary;
}

void Decimator::computeQuadrics()
{
  // Face weight wA * area + wU, see DecimateOptions::areaWeighting.
  const double wA = Opt.areaWeighting;
  const double wU = (1.0 - wA) * MeanFaceArea;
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
          const double d = -n.dot(p0), w = wA * 0.5 * len + wU;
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

// Candidate virtual pairs: every pair of working vertices closer than virtualPairDistance that
// shares no edge and is not two locked vertices (those never merge), found with a kd-tree on
// the input positions. Per-chunk results concatenated in chunk order and sorted per vertex: the
// pair set and the entry order do not depend on the thread count.
void Decimator::buildVirtualPairs()
{
  const double t = Opt.virtualPairDistance;
  const double t2 = t * t;
  std::vector<Vec3> pts(NV);
  for (std::size_t v = 0; v < NV; ++v)
  {
    pts[v] = V[v].p;
  }
  const KdTree tree(pts);
  const std::size_t cap = kMaxVirtualPairsPerVertex * NV;
  const std::size_t grain = 2048;
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> parts(chunkCount(NV, grain));
  std::atomic<std::size_t> total{ 0 };
  parallelChunks(
    NV, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::uint32_t, double>> found;
      std::vector<std::int32_t> nb;
      auto& out = parts[chunk];
      for (std::size_t vi = b; vi < e; ++vi)
      {
        if (total.load(std::memory_order_relaxed) > cap)
        {
          return; // the total is over the cap whatever the other chunks find: we throw below
        }
        const auto v = static_cast<std::int32_t>(vi);
        tree.radius(V[v].p, t, found, false);
        nb.clear();
        walkConst(v,
          [&](std::int32_t, std::int32_t f, std::int32_t k)
          {
            nb.push_back(F[f].v[(k + 1) % 3]);
            nb.push_back(F[f].v[(k + 2) % 3]);
          });
        std::sort(nb.begin(), nb.end());
        const std::size_t before = out.size();
        for (const auto& hit : found)
        {
          const auto x = static_cast<std::int32_t>(hit.first);
          if (x <= v || !(hit.second < t2) || (V[v].flags & V[x].flags & kLocked) ||
            std::binary_search(nb.begin(), nb.end(), x))
          {
            continue;
          }
          out.emplace_back(v, x);
        }
        std::sort(out.begin() + static_cast<std::ptrdiff_t>(before), out.end());
        total.fetch_add(out.size() - before, std::memory_order_relaxed);
      }
    },
    Opt.threads);
  const std::size_t P = total.load();
  if (P > cap || 2 * P >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    std::ostringstream s;
    s << "decimate: virtualPairDistance " << t << " gives more than "
      << kMaxVirtualPairsPerVertex << " candidate pairs per vertex on average (" << NV
      << " vertices), the memory limit: use a smaller distance";
    throw Error(s.str());
  }
  std::vector<std::int32_t> pos(NV + 1, 0);
  for (const auto& part : parts)
  {
    for (const auto& pr : part)
    {
      ++pos[pr.first + 1];
      ++pos[pr.second + 1];
    }
  }
  for (std::size_t v = 0; v < NV; ++v)
  {
    pos[v + 1] += pos[v];
  }
  VHead.assign(NV, -1);
  for (std::size_t v = 0; v < NV; ++v)
  {
    if (pos[v] < pos[v + 1])
    {
      VHead[v] = pos[v];
    }
  }
  VE.resize(2 * P);
  for (auto& part : parts)
  {
    for (const auto& pr : part)
    {
      const std::int32_t ea = pos[pr.first]++, eb = pos[pr.second]++;
      VE[ea] = { pr.second, std::numeric_limits<float>::infinity(), ea + 1, eb };
      VE[eb] = { pr.first, std::numeric_limits<float>::infinity(), eb + 1, ea };
    }
    std::vector<std::pair<std::int32_t, std::int32_t>>().swap(part);
  }
  // pos[v] is now the end of v's range: terminate the lists there.
  for (std::size_t v = 0; v < NV; ++v)
  {
    if (VHead[v] >= 0)
    {
      VE[pos[v] - 1].next = -1;
    }
  }
  Res.virtualPairs = P;
}

// Cost of every live virtual pair, written into both entries by the lower endpoint (one writer
// per pair: independent of the threads).
void Decimator::virtualCosts()
{
  parallelChunks(
    NV, 2048,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        if (V[v].flags & kDead)
        {
          continue;
        }
        walkVirtualConst(v,
          [&](std::int32_t ve, std::int32_t x)
          {
            if (x > v)
            {
              setVirtualCost(ve, pairCost(v, x));
            }
          });
      }
    },
    Opt.threads);
}

// withQueue: also fill the global queue (not needed when the parallel phase runs first: its
// lanes build their own queues and the global one is rebuilt after it).
void Decimator::initialCosts(bool withQueue)
{
  // The cheapest pair cost of every vertex (for the mean below) is gathered meanwhile, in HPos
  // (not in use until the queue is built): the bits of a non-negative float order as the float
  // does, so an atomic integer min is the float min, and a min does not depend on the order in
  // which the threads apply it.
  const std::int32_t infBits = floatBits(std::numeric_limits<float>::infinity());
  parallelFor(
    NV, [&](std::size_t v) { HPos[v] = infBits; }, Opt.threads, 16384);
  // 1. Unpenalised cost of every face edge: vertex v evaluates its pairs (v,x) with x > v once
  //    and writes them into the slots of all faces around v holding that edge (the slots of a
  //    pair are written by one vertex only, so the result does not depend on the threads).
  //    The same walks find the candidates of the boundary search when computeQuadrics() left
  //    it (no virtual pairs): vertices whose fan is not closed (FanCheck).
  const bool findBoundary = searchBoundary() && !Virtual;
  const std::size_t costGrain = 2048;
  std::vector<std::vector<std::int32_t>> open(findBoundary ? chunkCount(NV, costGrain) : 0);
  parallelChunks(
    NV, costGrain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::int32_t, float>> done;
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        FanCheck fan;
        done.clear();
        float vMin = std::numeric_limits<float>::infinity();
        auto costTo = [&](std::int32_t x)
        {
          for (const auto& d : done)
          {
            if (d.first == x)
            {
              return d.second;
            }
          }
          const float c = pairCost(v, x);
          done.emplace_back(x, c);
          vMin = std::min(vMin, c);
          atomicMin(HPos[x], floatBits(c));
          return c;
        };
        walkConst(v,
          [&](std::int32_t, std::int32_t f, std::int32_t k)
          {
            Face& fc = F[f];
            const std::int32_t xn = fc.v[(k + 1) % 3], xp = fc.v[(k + 2) % 3];
            if (xn > v)
            {
              fc.cost[k] = costTo(xn);
            }
            if (xp > v)
            {
              fc.cost[(k + 2) % 3] = costTo(xp);
            }
            if (findBoundary)
            {
              fan.add(fc, k);
            }
          });
        atomicMin(HPos[v], floatBits(vMin));
        if (findBoundary && !fan.closed())
        {
          open[chunk].push_back(v);
        }
      }
    },
    Opt.threads);
  if (findBoundary)
  {
    std::vector<std::int32_t> candidates;
    for (const auto& part : open)
    {
      candidates.insert(candidates.end(), part.begin(), part.end());
    }
    boundaryAfterCosts(candidates);
  }

  // 2. Mean vertex cost: mean over vertices of their cheapest incident pair (per-chunk partial
  //    sums added in chunk order: independent of the thread count); HPos back to "no entry".
  const std::size_t grain = 4096;
  std::vector<double> partSum(chunkCount(NV, grain), 0.0);
  std::vector<std::size_t> partCnt(partSum.size(), 0);
  parallelChunks(
    NV, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      double sum = 0;
      std::size_t cnt = 0;
      for (std::size_t v = b; v < e; ++v)
      {
        const float m = bitsFloat(HPos[v]);
        HPos[v] = -1;
        if (m < std::numeric_limits<float>::infinity())
        {
          sum += m;
          ++cnt;
        }
      }
      partSum[chunk] = sum;
      partCnt[chunk] = cnt;
    },
    Opt.threads);
  double s = 0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < partSum.size(); ++c)
  {
    s += partSum[c];
    n += partCnt[c];
  }
  Res.meanVertexCost = n ? s / static_cast<double>(n) : 0.0;
  Penalty = Opt.penalty == FeaturePenalty::Additive ? Opt.penaltyScale * Res.meanVertexCost : 0.0;
  Res.additivePenalty = Penalty;
  CostEst = Res.meanVertexCost;
  Track = Opt.penalty == FeaturePenalty::Additive &&
    Opt.penaltyReference == PenaltyReference::Current && !Opt.featureMask.empty() &&
    Opt.penaltyScale > 0;
  Alpha = 1.0 / 16;

  // The mean vertex cost above is of the edges only, so it does not depend on the distance.
  if (Virtual)
  {
    virtualCosts();
  }

  if (!withQueue)
  {
    return;
  }
  // 3. Cheapest pair of every vertex.
  buildQueue();
}

// The boundary search after the initial costs (no virtual pairs): the exact test on the
// candidates (markBoundary(): flags, constraint planes), then, as if the planes had been there
// from the start, the costs of the pairs at boundary vertices are evaluated again and the
// cheapest pair cost of these vertices and their neighbours (in HPos, for the mean) is taken
// again from the slots. A pair (b,x) is evaluated from b when x is not a boundary vertex or
// b < x, so every slot has one writer; each vertex's minimum is written by one thread.
void Decimator::boundaryAfterCosts(const std::vector<std::int32_t>& candidates)
{
  if (candidates.empty())
  {
    return;
  }
  std::vector<std::uint8_t> isBoundary(candidates.size(), 0);
  parallelChunks(
    candidates.size(), 256,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::int32_t, std::int32_t>> cnt;
      std::vector<std::int32_t> cntN;
      for (std::size_t i = b; i < e; ++i)
      {
        isBoundary[i] = markBoundary(candidates[i], cnt, cntN) ? 1 : 0;
      }
    },
    Opt.threads);
  std::vector<std::int32_t> B;
  for (std::size_t i = 0; i < candidates.size(); ++i)
  {
    if (isBoundary[i])
    {
      B.push_back(candidates[i]);
    }
  }
  if (B.empty())
  {
    return;
  }
  parallelFor(
    B.size(),
    [&](std::size_t i)
    {
      const std::int32_t v = B[i];
      walkConst(v,
        [&](std::int32_t, std::int32_t f, std::int32_t k)
        {
          Face& fc = F[f];
          const std::int32_t xn = fc.v[(k + 1) % 3], xp = fc.v[(k + 2) % 3];
          if (!(V[xn].flags & kBoundary) || v < xn)
          {
            fc.cost[k] = pairCost(v, xn);
          }
          if (!(V[xp].flags & kBoundary) || v < xp)
          {
            fc.cost[(k + 2) % 3] = pairCost(v, xp);
          }
        });
    },
    Opt.threads, 256);
  std::vector<std::int32_t> touched;
  for (const std::int32_t v : B)
  {
    touched.push_back(v);
    walkConst(v,
      [&](std::int32_t, std::int32_t f, std::int32_t k)
      {
        touched.push_back(F[f].v[(k + 1) % 3]);
        touched.push_back(F[f].v[(k + 2) % 3]);
      });
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  parallelFor(
    touched.size(),
    [&](std::size_t i)
    {
      const std::int32_t v = touched[i];
      float m = std::numeric_limits<float>::infinity();
      walkConst(v,
        [&](std::int32_t, std::int32_t f, std::int32_t k)
        { m = std::min(m, std::min(F[f].cost[k], F[f].cost[(k + 2) % 3])); });
      HPos[v] = floatBits(m);
    },
    Opt.threads, 256);
}

// Recomputes every cached face-edge cost and the queue (after pairs were blocked).
// onlyBlocked: only the slots holding inf (blocked pairs, pairs with a frozen end) are
// re-evaluated. Every other slot already holds what evalPair gives now, because a collapse
// re-evaluates all pairs of the merged vertex and no other pair's quadrics, positions or flags
// change; so the result is the same as a full refresh, at a fraction of the cost.
void Decimator::refreshAllCosts(bool onlyBlocked)
{
  refreshCosts(onlyBlocked);
  if (Virtual)
  {
    virtualCosts();
  }
  buildQueue();
}

// The cached face-edge costs of refreshAllCosts(); see there.
void Decimator::refreshCosts(bool onlyBlocked)
{
  parallelFor(
    NF,
    [&](std::size_t fi)
    {
      Face& fc = F[fi];
      if (fc.v[0] < 0)
      {
        return;
      }
      for (int k = 0; k < 3; ++k)
      {
        if (onlyBlocked && fc.cost[k] < std::numeric_limits<float>::infinity())
        {
          continue;
        }
        fc.cost[k] = pairCost(fc.v[k], fc.v[(k + 1) % 3]);
      }
    },
    Opt.threads, 4096);
}

// The global queue: every live vertex keyed by its cheapest pair (from the cached costs).
// Entries in vertex order (parallelPack()), then heapified: the queue does not depend on the
// thread count.
void Decimator::buildQueue()
{
  ScratchVec<float> best(NV);
  parallelPack(
    NV, 8192,
    [&](std::size_t b, std::size_t e)
    {
      std::size_t n = 0;
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        HPos[v] = -1;
        V[v].partner = -1;
        if (V[v].flags & kDead)
        {
          continue;
        }
        float bk = std::numeric_limits<float>::infinity();
        std::int32_t bp = -1;
        bestFromCache(v, bk, bp);
        if (bp >= 0 && bk < std::numeric_limits<float>::infinity())
        {
          best[vi] = bk;
          V[v].partner = bp;
          ++n;
        }
      }
      return n;
    },
    [&](std::size_t total)
    {
      if (H.capacity() < NV)
      {
        ScratchVec<HeapEntry>().swap(H);
        H.reserve(NV);
      }
      H.resize(total);
    },
    [&](std::size_t b, std::size_t e, std::size_t i)
    {
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        if (V[v].partner >= 0)
        {
          HPos[v] = static_cast<std::int32_t>(i);
          H[i++] = { best[vi], v };
        }
      }
    },
    Opt.threads);
  heapify();
}
} // namespace detail
} // namespace um
