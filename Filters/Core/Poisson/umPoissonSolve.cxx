// Solve of the screened Poisson system, coarse to fine, and the implicit function it gives:
// evaluation, iso-value. See umPoissonInternal.h.
#include "umPoissonInternal.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace um
{
namespace detail
{
namespace poisson
{
namespace
{
/// Value of the implicit function on the cube boundary with Dirichlet conditions.
constexpr double kOutsideValue = 0.5;

// deterministic dot product of the first n entries
template <class VA, class VB>
double dotN(const VA& a, const VB& b, std::size_t n, int threads)
{
  return parallelReduce(
    n, 8192, 0.0,
    [&](std::size_t s, std::size_t e)
    {
      double acc = 0;
      for (std::size_t i = s; i < e; ++i)
      {
        acc += a[i] * b[i];
      }
      return acc;
    },
    std::plus<double>(), threads);
}

/// CG work arrays, kept across the levels of the cascadic solve: each level is larger than the
/// previous one, so with fresh vectors every level would fault in new pages; reserved once
/// for the largest level, the pages of the smaller levels are reused.
struct SolverWork
{
  ScratchVec<double> sval, diag, r, p, q;
};

struct Solver
{
  const Stencils& st;
  Level& L;
  const Screening& S;
  int threads;
  SolverWork& ws;

  template <class V, class Out>
  void apply(const V& v, Out& out)
  {
    const std::size_t ns = S.sampleW.size();
    ScratchVec<double>& sval = ws.sval;
    sval.resize(ns); // fully overwritten below
    parallelFor(
      ns,
      [&](std::size_t s)
      {
        double acc = 0;
        for (int c = 0; c < 8; ++c)
        {
          acc += S.weight[s * 8 + c] * v[S.corner[s * 8 + c]];
        }
        sval[s] = acc * S.sampleW[s];
      },
      threads, 4096);
    const std::size_t n = L.nActive;
    parallelFor(
      n,
      [&](std::size_t i)
      {
        const double* w = &st.L[L.combo[i] * 27];
        const std::int32_t* nb = &L.nbr[i * 27];
        double acc = 0;
        for (int o = 0; o < 27; ++o)
        {
          if (nb[o] >= 0)
          {
            acc += w[o] * v[nb[o]];
          }
        }
        for (std::uint32_t e = S.start[i]; e < S.start[i + 1]; ++e)
        {
          const std::uint32_t en = S.entry[e];
          acc += S.weight[en] * sval[en >> 3];
        }
        out[i] = acc;
      },
      threads, 4096);
  }

  int solve(int maxIter, double tol)
  {
    // active nodes come first: CG vectors live on [0, na); p is padded with zeros on the
    // hanging nodes so the stencil can read it there
    const std::size_t na = L.nActive;
    // diag, r and q are fully overwritten before use; p only needs zeros on the hanging nodes
    ScratchVec<double>&diag = ws.diag, &r = ws.r, &p = ws.p, &q = ws.q;
    diag.resize(na);
    r.resize(na);
    q.resize(na);
    p.resize(L.nodes.size());
    std::fill(p.begin() + na, p.end(), 0.0);
    parallelFor(
      na,
      [&](std::size_t i)
      {
        double d = st.L[L.combo[i] * 27 + 13];
        for (std::uint32_t e = S.start[i]; e < S.start[i + 1]; ++e)
        {
          const std::uint32_t en = S.entry[e];
          d += double(S.weight[en]) * S.weight[en] * S.sampleW[en >> 3];
        }
        diag[i] = d > 0 ? d : 1.0;
      },
      threads, 4096);
    apply(L.x, q);
    parallelFor(
      na, [&](std::size_t i) { r[i] = L.b[i] - q[i]; }, threads, 8192);
    const double bnorm = std::sqrt(dotN(L.b, L.b, na, threads));
    if (!(bnorm > 0))
    {
      return 0;
    }
    parallelFor(
      na, [&](std::size_t i) { p[i] = r[i] / diag[i]; }, threads, 8192);
    double rz = dotN(r, p, na, threads);
    int it = 0;
    for (; it < maxIter; ++it)
    {
      if (std::sqrt(dotN(r, r, na, threads)) <= tol * bnorm)
      {
        break;
      }
      apply(p, q);
      const double pq = dotN(p, q, na, threads);
      if (!(pq > 0))
      {
        break;
      }
      const double alpha = rz / pq;
      parallelFor(
        na,
        [&](std::size_t i)
        {
          L.x[i] += alpha * p[i];
          r[i] -= alpha * q[i];
        },
        threads, 8192);
      const double rzNew = parallelReduce(
        na, 8192, 0.0,
        [&](std::size_t s, std::size_t e)
        {
          double acc = 0;
          for (std::size_t i = s; i < e; ++i)
          {
            acc += r[i] * r[i] / diag[i];
          }
          return acc;
        },
        std::plus<double>(), threads);
      const double beta = rzNew / rz;
      rz = rzNew;
      parallelFor(
        na, [&](std::size_t i) { p[i] = r[i] / diag[i] + beta * p[i]; }, threads, 8192);
    }
    return it;
  }
};
} // namespace

void Reconstructor::prolong(int d, bool ghostsOnly)
{
  Level& L = lv[d];
  const Level& C = lv[d - 1];
  if (L.x.size() != L.nodes.size())
  {
    L.x.assign(L.nodes.size(), 0.0);
  }
  parallelFor(
    L.nodes.size(),
    [&](std::size_t m)
    {
      if (ghostsOnly && L.active[m])
      {
        return;
      }
      double acc = 0;
      forCoarseParents(
        C, demorton(L.nodes[m]), [&](std::int32_t ci, double w) { acc += w * C.x[ci]; });
      L.x[m] = acc;
    },
    threads, 4096);
}

void Reconstructor::solve()
{
  std::vector<Vec3> vco(lv[0].nodes.size(), Vec3::Zero()), vnext, tot;
  // Work arrays and the neighbour table are reused from level to level, reserved for the
  // largest level but the biggest one, so each level faults in only the pages the smaller
  // ones did not touch. Before the biggest level they are released: it allocates them fresh,
  // as without reuse, so the pages the smaller levels touched do not stay resident next to
  // its prolongation buffers (that would raise the peak).
  SolverWork work;
  ScratchVec<std::int32_t> nbrPool;
  int dBig = 0;
  for (int d = 0; d <= D; ++d)
  {
    if (lv[d].nodes.size() > lv[dBig].nodes.size())
    {
      dBig = d;
    }
  }
  {
    std::size_t maxActive = 0, maxNodes = 0;
    for (int d = 0; d <= D; ++d)
    {
      if (d != dBig)
      {
        maxActive = std::max(maxActive, lv[d].nActive);
        maxNodes = std::max(maxNodes, lv[d].nodes.size());
      }
    }
    work.diag.reserve(maxActive);
    work.r.reserve(maxActive);
    work.q.reserve(maxActive);
    work.p.reserve(maxNodes);
    work.sval.reserve(P.size());
    nbrPool.reserve(maxActive * 27);
  }
  for (int d = 0; d <= D; ++d)
  {
    Level& L = lv[d];
    if (d == dBig)
    {
      release(work.sval);
      release(work.diag);
      release(work.r);
      release(work.p);
      release(work.q);
      release(nbrPool);
    }
    if (d == 0)
    {
      // Dirichlet: the cube boundary holds the "outside" value (+1/2: the function rises by
      // about 1 from inside to outside across the surface and is screened to 0 on it)
      L.x.assign(L.nodes.size(), opt.neumannBoundary ? 0.0 : kOutsideValue);
    }
    else
    {
      prolong(d, false);
      // shallower splats prolonged to this level
      const Level& C = lv[d - 1];
      tot.swap(vco);
      for (const auto& sp : splats[d - 1])
      {
        tot[sp.first] += sp.second;
      }
      release(splats[d - 1]);
      vnext.assign(L.nodes.size(), Vec3::Zero());
      parallelFor(
        L.nodes.size(),
        [&](std::size_t m)
        {
          Vec3 acc = Vec3::Zero();
          forCoarseParents(
            C, demorton(L.nodes[m]), [&](std::int32_t ci, double w) { acc += w * tot[ci]; });
          vnext[m] = acc;
        },
        threads, 4096);
      vco.swap(vnext);
      release(tot);
      release(vnext);
    }
    if (d == D)
    {
      release(tot);
    }
    L.nbr.swap(nbrPool);
    buildNbr(L);
    const Stencils st(L.h);
    {
      const double inv = 1.0 / (L.h * L.h * L.h);
      parallelFor(
        L.nActive,
        [&](std::size_t i)
        {
          const Vec3* g = &st.G[L.combo[i] * 27];
          const std::int32_t* nb = &L.nbr[i * 27];
          double acc = 0;
          for (int o = 0; o < 27; ++o)
          {
            if (nb[o] >= 0)
            {
              acc += g[o].dot(vco[nb[o]]);
            }
          }
          L.b[i] += acc * inv;
        },
        threads, 4096);
    }
    if (d == D)
    {
      release(vco); // the finest level needs no prolonged splats any more
    }
    // no malloc_trim between levels: a level's buffers mostly reuse the pages the previous,
    // smaller level freed (README.md, "Memory")
    const Screening S = screening(L);
    Solver solver{ st, L, S, threads, work };
    const bool full = d <= L0;
    const int its = solver.solve(full ? 2000 : opt.cgIterations, full ? 1e-7 : opt.cgTolerance);
    const bool talk = verbose();
    if (talk)
    {
      std::fprintf(stderr,
        "[poisson] level %2d cells %9zu nodes %9zu active %9zu samples %8zu cg %d  index MB: "
        "cells %.1f nodes %.1f\n",
        d, L.cells.size(), L.nodes.size(), L.nActive, S.sampleW.size(), its,
        L.cellIdx.bytes() / 1048576.0, L.nodeIdx.bytes() / 1048576.0);
    }
    const double before = talk ? processMemory().rssMB : 0.0;
    release(L.b);
    L.nbr.swap(nbrPool); // not needed after the level's solve: back to the pool
    release(L.nbr);
    if (talk)
    {
      std::fprintf(stderr, "[poisson]   rss at end of level %d: %.1f -> %.1f MB\n", d, before,
        processMemory().rssMB);
    }
    reportProgress(opt.progress, 0.2 + 0.5 * (d + 1) / (D + 1));
  }
  release(splats);
}

std::pair<int, I3> Reconstructor::leafAt(const Vec3& p) const
{
  for (int d = L0;; ++d)
  {
    const Level& L = lv[d];
    I3 c;
    for (int a = 0; a < 3; ++a)
    {
      c[a] = std::min(std::max(static_cast<int>(std::floor(p[a] * L.res)), 0), L.res - 1);
    }
    const std::int32_t ci = L.findCell(c);
    if (d == D || ci < 0 || !L.refined[ci])
    {
      return { d, c };
    }
  }
}

double Reconstructor::evaluate(const Vec3& p, Vec3* grad) const
{
  const std::pair<int, I3> lc = leafAt(p);
  const Level& L = lv[lc.first];
  const I3& c = lc.second;
  const Vec3 t = p * L.res - Vec3(c[0], c[1], c[2]);
  double v[8];
  int e = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i, ++e)
      {
        const std::int32_t ni = L.findNode({ c[0] + i, c[1] + j, c[2] + k });
        v[e] = ni >= 0 ? L.x[ni] : 0.0;
      }
  const double x0 = t[0], y0 = t[1], z0 = t[2];
  double val = 0;
  Vec3 g = Vec3::Zero();
  e = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i, ++e)
      {
        const double wx = i ? x0 : 1 - x0, wy = j ? y0 : 1 - y0, wz = k ? z0 : 1 - z0;
        const double sx = i ? 1 : -1, sy = j ? 1 : -1, sz = k ? 1 : -1;
        val += wx * wy * wz * v[e];
        g += Vec3(sx * wy * wz, wx * sy * wz, wx * wy * sz) * v[e];
      }
  if (grad)
  {
    *grad = g * L.res;
  }
  return val;
}

void Reconstructor::computeIso()
{
  // area-weighted sum of the function and the total area, per chunk then in chunk order
  using Sums = std::array<double, 2>;
  const Sums sums = parallelReduce(
    P.size(), 4096, Sums{ 0.0, 0.0 },
    [&](std::size_t b, std::size_t e)
    {
      Sums acc{ 0.0, 0.0 };
      for (std::size_t i = b; i < e; ++i)
      {
        acc[0] += area[i] * evaluate(P[i], nullptr);
        acc[1] += area[i];
      }
      return acc;
    },
    [](const Sums& acc, const Sums& p) {
      return Sums{ acc[0] + p[0], acc[1] + p[1] };
    },
    threads);
  const double a = sums[0], w = sums[1];
  iso = w > 0 ? a / w : 0.0;
  // Hanging nodes take exactly the coarser level's values, nodes on the cube boundary are
  // forced outside (>= iso) so the surface closes inside the cube.
  for (int d = 0; d <= D; ++d)
  {
    Level& L = lv[d];
    if (d > 0)
    {
      prolong(d, true);
    }
    for (std::size_t i = 0; i < L.nodes.size(); ++i)
    {
      if (L.combo[i] != 13 && L.x[i] < iso)
      {
        L.x[i] = iso;
      }
    }
  }
}
} // namespace poisson
} // namespace detail
} // namespace um
