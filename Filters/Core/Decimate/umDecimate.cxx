// Garland-Heckbert quadric edge-collapse decimation with a feature penalty: the parallel phase,
// the run and the output. See umDecimate.h (the method) and umDecimator.h (the state machine).
#include "umDecimator.h"

#include "umDecimateFit.h"
#include "umParallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace um
{
namespace detail
{
// The live state as a clean mesh (see DecimateResult) into out's mesh and source arrays.
void Decimator::buildOutput(DecimateResult& res) const
{
  std::vector<std::int32_t> map(NV, -1);
  for (std::size_t f = 0; f < NF; ++f)
  {
    if (dead(f))
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      map[corner(3 * f + k)] = 0;
    }
  }
  // Output points in the order of the input index of their working vertex.
  std::int32_t n = 0;
  {
    std::vector<std::int32_t> inv(In.points.size(), -1);
    for (std::size_t v = 0; v < NV; ++v)
    {
      inv[Orig[v]] = static_cast<std::int32_t>(v);
    }
    for (const std::int32_t v : inv)
    {
      if (v >= 0 && map[v] == 0)
      {
        map[v] = n++;
      }
    }
    // Copies made by a handle cut share their input point with another vertex: after them.
    for (std::size_t v = 0; v < NV; ++v)
    {
      if (map[v] == 0 && inv[Orig[v]] != static_cast<std::int32_t>(v))
      {
        map[v] = n++;
      }
    }
  }
  TriangleMesh& out = res.mesh;
  out.points.resize(n);
  res.sourceA.resize(n);
  res.sourceB.resize(n);
  res.sourceT.resize(n);
  for (std::size_t v = 0; v < NV; ++v)
  {
    const std::int32_t i = map[v];
    if (i < 0)
    {
      continue;
    }
    // An input vertex keeps its input coordinates exactly, unless lineApexRadius moved it.
    const bool original = SrcA[v] == SrcB[v] && SrcT[v] == 0.f &&
      (Opt.lineApexRadius <= 0 || V[v].p == In.points[SrcA[v]] - Center);
    out.points[i] = original ? In.points[SrcA[v]] : Vec3(V[v].p + Center);
    res.sourceA[i] = SrcA[v];
    res.sourceB[i] = SrcB[v];
    res.sourceT[i] = SrcT[v];
  }
  out.triangles.clear();
  out.triangles.reserve(LiveFaces);
  for (std::size_t f = 0; f < NF; ++f)
  {
    if (dead(f))
    {
      continue;
    }
    const Tri t{ map[corner(3 * f)], map[corner(3 * f + 1)], map[corner(3 * f + 2)] };
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
    {
      continue;
    }
    out.triangles.push_back(t);
  }
  if (Opt.fitIterations > 0 && !FitSamples.empty())
  {
    // Locked vertices and line vertices stay (bitwise): the lines are constraints, so a crease
    // vertex keeps the place on its line the collapses chose (letting them follow the surface
    // samples gained 1-2.5% of LT's mean and no crease recall; a 1-D fit to the input's line
    // points lost 0.2-1.3%: results/2026-12-20_fit_lines.md).
    std::vector<std::uint8_t> fixed(out.points.size(), 0);
    for (std::size_t v = 0; v < NV; ++v)
    {
      if (map[v] >= 0 && (V[v].flags & (kLocked | kOnLine)))
      {
        fixed[map[v]] = 1;
      }
    }
    FitExtras ex;
    if (Opt.fitFeatureWeight != 1.0 && !Opt.featureMask.empty())
    {
      ex.sampleWeights.resize(FitSamples.size());
      for (std::size_t s = 0; s < FitSamples.size(); ++s)
      {
        ex.sampleWeights[s] =
          Opt.featureMask[FitSamples[s]] ? static_cast<float>(Opt.fitFeatureWeight) : 1.f;
      }
    }
    ex.sampleNormals = FitNormals;
    FitOptions fo;
    fo.iterations = Opt.fitIterations;
    fo.threads = Opt.threads;
    // A face may turn at most 30 degrees in the fit (less when the collapses' limit is lower):
    // with 60 a jittered sphere folded faces past 90 degrees from the surface it samples.
    fo.maxTurnDeg =
      Opt.maxNormalDeviationDeg > 0 ? std::min(30.0, Opt.maxNormalDeviationDeg) : 30.0;
    fo.minQuality = Opt.minTriangleQuality;
    fo.normalWeight = Opt.fitNormalWeight;
    const FitResult fr = fitToPoints(out, In.points, FitSamples, fixed, fo, ex);
    res.fitMoved = fr.moved;
    res.fitRefused = fr.refused;
  }
}

// Number of ranges of the parallel phase; <= 1: no parallel phase.
int Decimator::partitionCount(std::size_t target) const
{
  int P = Opt.partitions;
  if (P < 0)
  {
    // At least 8 ranges, and no more than 50,000 faces a range: small lanes keep their heap
    // and rings in cache. 1.485M-face mesh, 2 threads, area weighting 0.5, parallel phase +
    // serial pass at 10% (mean distance, % of the diagonal, 10% / 3%): 16 ranges 1.49-1.80 s
    // (0.002932 / 0.005633), 32 ranges 1.10-1.50 s (0.002935 / 0.005627), 64 ranges 1.22 s
    // but 0.002943 / 0.005655 (the borders grow the serial pass and cost quality); purely
    // serial (1) 0.002928 / 0.005625.
    // 412k-face mesh: 8 ranges 0.29 s, 16 ranges 0.24-0.25 s (mean 0.003530 / 0.008215 vs
    // 0.003530 / 0.008171).
    P = 1;
    if (NF >= 200000)
    {
      P = 8;
      while (NF / static_cast<std::size_t>(P) > 50000)
      {
        P *= 2;
      }
    }
  }
  // Exact LT: the two-ring refresh of a collapse reaches past a lane's frozen border: serial.
  // (Lazy LT reads only the faces around non-frozen vertices, which are all of their lane.)
  if (P <= 1 || NV < static_cast<std::size_t>(P) * 64 || LiveFaces <= target || Virtual ||
    (LT && Opt.ltTwoRing))
  {
    return 1;
  }
  return P;
}

// Parallel phase: the working vertices (in Morton order) are cut into P fixed ranges; faces with
// vertices in two ranges freeze their vertices; each range is decimated by its own lane (own heap,
// same rules) to 90% of its share of the reduction. P does not depend on the thread count, so
// neither does the result. The serial greedy pass then finishes globally, borders included.
void Decimator::parallelPhase(std::size_t target, int P)
{
  if (P <= 1)
  {
    return;
  }
  // Round 1 removes 90% of the reduction with the borders frozen. Those borders are a serial
  // bottleneck if left to the global pass, so round 2 cuts the vertex order half a range
  // further (the old borders now lie inside the ranges) and does the cheap pairs there (below
  // the threshold computed next); the serial pass finishes the rest, new borders included.
  parallelRound(target, P, false, 0.9, std::numeric_limits<float>::infinity(), nullptr);
  // About a fifth of the records are alive now: round 2 and the serial pass run on them alone.
  // 1.485M-face mesh at 10%, 2 threads, 6 alternating runs (median parallel phase + serial
  // pass): 1.087 s without compaction, 0.932 s with it; a third and fourth round after it
  // (0.940 s, 0.975 s) did not pay.
  compact();
  refreshCosts(true);
  if (LiveFaces > target)
  {
    // Round 2 must not impose a share on every range (a flat range should give more than a
    // curved one, which is what the global order decides): its lanes only do the pairs cheaper
    // than the key of rank (collapses still needed) among the cheapest pairs of all vertices,
    // i.e. pairs the global pass would have done soon anyway, and at most their share.
    const ScratchVec<float> best = cheapestKeys();
    std::vector<float> keys;
    keys.reserve(best.size());
    for (const float k : best)
    {
      if (k < std::numeric_limits<float>::infinity())
      {
        keys.push_back(k);
      }
    }
    if (!keys.empty())
    {
      const std::size_t rank = std::min(keys.size() - 1, (LiveFaces - target) / 2);
      std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(rank), keys.end());
      parallelRound(target, P, true, 1.0, keys[rank], &best);
      refreshCosts(true);
    }
  }
  buildQueue();
}

// Key of the cheapest pair of every vertex (inf: none, or dead), borders not frozen.
ScratchVec<float> Decimator::cheapestKeys() const
{
  ScratchVec<float> best(NV);
  parallelFor(
    NV,
    [&](std::size_t vi)
    {
      const auto v = static_cast<std::int32_t>(vi);
      float bk = std::numeric_limits<float>::infinity();
      std::int32_t bp = -1;
      if (!(V[v].flags & kDead))
      {
        bestFromCache(v, bk, bp);
      }
      best[vi] = bp >= 0 ? bk : std::numeric_limits<float>::infinity();
    },
    Opt.threads, 4096);
  return best;
}

// Sets the cached cost of every pair with a frozen end to inf, which is what evalPair() gives
// for it, so that keyOf() need not look at the flags (PlainKeys). The refresh after the round
// (refreshCosts(true)) evaluates these slots again; since neither end of such a pair has changed
// unless a collapse re-evaluated it, they get back the cost they held.
void Decimator::blockFrozenPairs()
{
  if (!PlainKeys)
  {
    return;
  }
  constexpr float inf = std::numeric_limits<float>::infinity();
  parallelFor(
    NF,
    [&](std::size_t f)
    {
      Face& fc = F[f];
      if (fc.v[0] < 0)
      {
        return;
      }
      const std::uint8_t a = V[fc.v[0]].flags, b = V[fc.v[1]].flags, c = V[fc.v[2]].flags;
      if (!((a | b | c) & kFrozen))
      {
        return;
      }
      if ((a | b) & kFrozen)
      {
        fc.cost[0] = inf;
      }
      if ((b | c) & kFrozen)
      {
        fc.cost[1] = inf;
      }
      if ((c | a) & kFrozen)
      {
        fc.cost[2] = inf;
      }
    },
    Opt.threads, 16384);
}

// keys: with a finite keyLimit, the cheapest-pair key of every vertex (cheapestKeys()).
// Called with no global queue (H empty, HPos all -1): the lanes keep their heaps in HPos.
void Decimator::parallelRound(std::size_t target, int P, bool shifted, double fraction,
  float keyLimit, const ScratchVec<float>* keys)
{
  const std::int64_t n = static_cast<std::int64_t>(NV);
  const std::int64_t shift = shifted ? n / (2 * P) : 0;
  const auto part = [&](std::int32_t v)
  { return static_cast<int>(((static_cast<std::int64_t>(v) + shift) % n) * P / n); };
  // Faces inside each range, counted per chunk and summed in chunk order; the vertices of
  // faces across ranges are frozen (an OR of the same bit from any thread: the flags do not
  // depend on the order).
  const std::size_t faceGrain = 65536;
  const std::vector<std::size_t> interior = parallelReduce(
    NF, faceGrain, std::vector<std::size_t>(P, 0),
    [&](std::size_t b, std::size_t e)
    {
      std::vector<std::size_t> cnt(P, 0);
      for (std::size_t f = b; f < e; ++f)
      {
        const Face& fc = F[f];
        if (fc.v[0] < 0)
        {
          continue;
        }
        const int p0 = part(fc.v[0]);
        if (p0 == part(fc.v[1]) && p0 == part(fc.v[2]))
        {
          ++cnt[p0];
        }
        else
        {
          for (int k = 0; k < 3; ++k)
          {
            atomicOr(V[fc.v[k]].flags, kFrozen);
          }
        }
      }
      return cnt;
    },
    [](std::vector<std::size_t> acc, const std::vector<std::size_t>& cnt)
    {
      for (std::size_t p = 0; p < acc.size(); ++p)
      {
        acc[p] += cnt[p];
      }
      return acc;
    },
    Opt.threads);
  blockFrozenPairs();
  const double keep = static_cast<double>(target) / static_cast<double>(LiveFaces);
  struct LaneOut
  {
    std::size_t removed = 0, collapses = 0, link = 0, topo = 0, normal = 0, quality = 0;
    std::uint32_t stamp = 0;
    double penalty = 0, costEst = 0;
  };
  std::vector<LaneOut> out(P);
  parallelChunks(
    static_cast<std::size_t>(P), 1,
    [&](std::size_t c, std::size_t, std::size_t)
    {
      Decimator lane(*this);
      lane.Res = DecimateResult{};
      lane.Cuts = false;
      lane.LiveFaces = interior[c];
      // The vertices with part(v) == c: [vb, ve) in the shifted order, taken modulo NV.
      const std::size_t vb = (c * NV + P - 1) / P, ve = ((c + 1) * NV + P - 1) / P;
      for (std::size_t si = vb; si < ve; ++si)
      {
        const auto v = static_cast<std::int32_t>((static_cast<std::int64_t>(si) - shift + n) % n);
        // A vertex whose cheapest pair is not below the limit stays out: with the borders
        // frozen its key is no lower, so it would never be popped; should a collapse next to
        // it make it cheaper, offer() enters it then.
        if ((V[v].flags & (kDead | kFrozen)) || (keys && !((*keys)[v] < keyLimit)))
        {
          continue;
        }
        float bk = std::numeric_limits<float>::infinity();
        std::int32_t bp = -1;
        bestFromCache(v, bk, bp);
        V[v].partner = bp;
        if (bp >= 0 && bk < std::numeric_limits<float>::infinity())
        {
          HPos[v] = static_cast<std::int32_t>(lane.H.size());
          lane.H.push_back({ bk, v });
        }
        else
        {
          V[v].partner = -1;
        }
      }
      lane.heapify();
      const double share = static_cast<double>(interior[c]) * (1.0 - keep);
      const std::size_t goal = interior[c] - static_cast<std::size_t>(fraction * share);
      lane.KeyLimit = keyLimit;
      lane.collapseLoop(goal, false);
      for (const HeapEntry& e : lane.H)
      {
        HPos[e.v] = -1;
      }
      LaneOut& o = out[c];
      o.removed = interior[c] - lane.LiveFaces;
      o.collapses = lane.Res.collapses;
      o.link = lane.Res.rejectedLink;
      o.topo = lane.Res.rejectedTopology;
      o.normal = lane.Res.rejectedNormal;
      o.quality = lane.Res.rejectedQuality;
      o.stamp = lane.Stamp;
      o.penalty = lane.Penalty;
      o.costEst = lane.CostEst;
    },
    Opt.threads);
  // Each lane tracked its own penalty; the serial pass starts from their maximum (taken in lane
  // order, independent of the scheduling); the next queue (buildQueue()) keys every pair with it.
  for (const LaneOut& o : out)
  {
    Penalty = std::max(Penalty, o.penalty);
    CostEst = std::max(CostEst, o.costEst);
    LiveFaces -= o.removed;
    Res.collapses += o.collapses;
    Res.rejectedLink += o.link;
    Res.rejectedTopology += o.topo;
    Res.rejectedNormal += o.normal;
    Res.rejectedQuality += o.quality;
    Stamp = std::max(Stamp, o.stamp);
  }
  parallelFor(
    NV, [&](std::size_t v) { V[v].flags &= static_cast<std::uint8_t>(~kFrozen); }, Opt.threads,
    16384);
}

DecimateResult Decimator::run()
{
  return std::move(
    runStops({ Stop{ Opt.targetFaces, Opt.targetReduction, Opt.maxError } }).front());
}

std::vector<DecimateResult> Decimator::runStops(const std::vector<Stop>& stops)
{
  const auto tStart = std::chrono::steady_clock::now();
  validateInput();
  reportProgress(Opt.progress, 0.0);
  const std::size_t inputTriangles = In.triangles.size();
  buildTopology();
  if (Opt.maxNormalDeviationDeg > 0)
  {
    CosMax = std::cos(std::min(180.0, Opt.maxNormalDeviationDeg) * M_PI / 180.0);
  }
  const auto tTopo = std::chrono::steady_clock::now();
  computeQuadrics();
  if (Lines)
  {
    markFeatureLines();
  }
  if (Virtual)
  {
    buildVirtualPairs();
  }
  std::vector<std::size_t> targets;
  for (const Stop& s : stops)
  {
    targets.push_back(s.targetFaces >= 0
        ? static_cast<std::size_t>(s.targetFaces)
        : static_cast<std::size_t>(
            std::ceil(static_cast<double>(inputTriangles) * (1.0 - s.targetReduction))));
  }
  // The parallel phase must not pass the first stop: its lanes aim at it.
  const int partitions = partitionCount(targets.front());
  reportProgress(Opt.progress, 0.05);
  if (LT)
  {
    LF.resize(NF);
    parallelFor(
      NF,
      [&](std::size_t f)
      {
        if (!dead(static_cast<std::int32_t>(f)))
        {
          ltFace(static_cast<std::int32_t>(f));
        }
      },
      Opt.threads, 16384);
  }
  initialCosts(partitions <= 1);
  reportProgress(Opt.progress, 0.1);
  const auto tInit = std::chrono::steady_clock::now();

  ProgRemove = LiveFaces > targets.back() ? LiveFaces - targets.back() : 0;
  ProgStart = LiveFaces;
  MaxError = stops.front().maxError;
  parallelPhase(targets.front(), partitions);
  const auto tPar = std::chrono::steady_clock::now();
  // The lanes may remove a few faces more than asked (2 per collapse): clamped, as in the loop.
  reportProgress(Opt.progress,
    0.1 +
      0.85 *
        (ProgRemove
            ? std::min(1.0, double(ProgStart - std::min(ProgStart, LiveFaces)) / double(ProgRemove))
            : 1.0));
  std::vector<DecimateResult> results;
  results.reserve(stops.size());
  for (std::size_t s = 0; s < stops.size(); ++s)
  {
    const std::size_t target = targets[s];
    MaxError = stops[s].maxError;
    for (int pass = 0;; ++pass)
    {
      const std::size_t collapsesBefore = Res.collapses;
      Blocked = 0;
      const bool stoppedByError = collapseLoop(target, true);
      // Queue exhausted with pairs blocked: refresh every cost and retry, while it helps.
      if (LiveFaces <= target || stoppedByError || Blocked == 0 ||
        (pass > 0 && Res.collapses == collapsesBefore) || pass >= 8)
      {
        if (Lines && Opt.releaseBlockedLines && !Res.linesReleased && LiveFaces > target &&
          !stoppedByError)
        {
          // The line rules hold the target off: drop them and go on (new passes).
          releaseLines();
          refreshAllCosts();
          ++Res.refreshPasses;
          pass = -1;
          continue;
        }
        break;
      }
      refreshAllCosts();
      ++Res.refreshPasses;
    }
    Res.targetNotReached = LiveFaces > target;
    Res.additivePenalty = Penalty;
    if (s + 1 < stops.size())
    {
      // A snapshot: the counters so far and a compact copy of the live mesh; the run goes on.
      DecimateResult snap = Res;
      buildOutput(snap);
      results.push_back(std::move(snap));
    }
  }
  const auto tLoop = std::chrono::steady_clock::now();
  // The queue is not read again: freeing it before the output arrays exist takes it off the
  // peak.
  ScratchVec<HeapEntry>().swap(H);
  ScratchVec<std::int32_t>().swap(HPos);
  buildOutput(Res);
  if (std::getenv("UM_DECIMATE_STATS"))
  {
    const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    std::fprintf(stderr,
      "time: topology %.3f init %.3f parallel phase %.3f serial loop %.3f output %.3f s\n",
      sec(tStart, tTopo), sec(tTopo, tInit), sec(tInit, tPar), sec(tPar, tLoop),
      sec(tLoop, std::chrono::steady_clock::now()));
    std::fprintf(stderr,
      "checks %zu recomputes %zu revalidates %zu pops %zu rekeys %zu penalty %g (input %g)\n",
      StatCheck, StatRecompute, StatRevalidate, StatPop, StatRekey, Penalty,
      Opt.penaltyScale * Res.meanVertexCost);
    if (Virtual)
    {
      std::fprintf(stderr, "virtual pairs %zu, virtual contractions %zu\n", Res.virtualPairs,
        Res.virtualCollapses);
    }
  }
  results.push_back(std::move(Res));
  reportProgress(Opt.progress, 1.0);
  return results;
}
} // namespace detail

DecimateResult decimate(const TriangleMesh& input, const DecimateOptions& options)
{
  detail::SharedData shared;
  detail::Decimator d(input, options, shared);
  return d.run();
}

DecimateResult decimate(TriangleMesh&& input, const DecimateOptions& options)
{
  detail::SharedData shared;
  detail::Decimator d(input, options, shared);
  d.ReleaseTriangles = &input.triangles;
  return d.run();
}
} // namespace um
