// Decimator compaction after round 1 of the parallel phase. See umDecimator.h.
#include "umDecimator.h"

#include "umParallel.h"

#include <algorithm>
#include <cstddef>

namespace um
{
namespace detail
{

// After round 1 only about a fifth of the vertex and face records are alive, one in five: round
// 2 and the serial pass then touch a new cache line for nearly every record they read. The live
// records are moved to the front, in their order, so every comparison of indices (the
// tie-breaks of the queue and of the cheapest pair) gives what it gave before; the corner
// lists are rebuilt in increasing corner order, as at the start; the freed tails go back to
// the system. Called with no queue (H empty, HPos all -1).
void Decimator::compact()
{
  ScratchVec<std::int32_t> liveV, liveF;
  packIndices(
    NV, 16384, [&](std::size_t v) { return !(V[v].flags & kDead); }, liveV, Opt.threads);
  packIndices(
    NF, 16384, [&](std::size_t f) { return !dead(static_cast<std::int32_t>(f)); }, liveF,
    Opt.threads);
  const std::size_t nv = liveV.size(), nf = liveF.size();
  // New vertex index by old one, in HPos (not in use between rounds).
  parallelFor(
    nv, [&](std::size_t i) { HPos[liveV[i]] = static_cast<std::int32_t>(i); }, Opt.threads, 16384);
  // Serial moves in increasing order: a record only moves down, onto one already moved or
  // dead (a parallel in-place move could overwrite a record another thread has yet to read).
  for (std::size_t j = 0; j < nf; ++j)
  {
    Face fc = F[liveF[j]];
    for (int k = 0; k < 3; ++k)
    {
      fc.v[k] = HPos[fc.v[k]];
    }
    F[j] = fc;
    if (Lines)
    {
      FE[j] = FE[liveF[j]];
    }
    if (LT)
    {
      LF[j] = LF[liveF[j]];
    }
  }
  for (std::size_t i = 0; i < nv; ++i)
  {
    const auto v = static_cast<std::size_t>(liveV[i]);
    Vertex x = V[v];
    x.partner = x.partner >= 0 ? HPos[x.partner] : -1; // -1 as well for a dead partner
    V[i] = x;
    SrcA[i] = SrcA[v];
    SrcB[i] = SrcB[v];
    SrcT[i] = SrcT[v];
    Orig[i] = Orig[v];
  }
  NV = nv;
  NF = nf;
  const int nt = resolveThreads(Opt.threads);
  parallelChunks(
    NV, (NV + nt - 1) / nt,
    [&](std::size_t, std::size_t vb, std::size_t ve) { linkCorners(vb, ve); }, nt);
  shrinkScratch(V, nv);
  shrinkScratch(F, nf);
  if (Lines)
  {
    FE.resize(nf);
    FE.shrink_to_fit();
  }
  shrinkScratch(SrcA, nv);
  shrinkScratch(SrcB, nv);
  shrinkScratch(SrcT, nv);
  shrinkScratch(Orig, nv);
  shrinkScratch(HPos, nv);
  std::fill(HPos.begin(), HPos.end(), -1);
  LastRekey = -1;
}
} // namespace detail
} // namespace um
