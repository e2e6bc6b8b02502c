// The finite-element system of the screened Poisson reconstruction: the stencils of a level,
// the right-hand sides of all levels, the screening term. See umPoissonInternal.h.
#include "umPoissonInternal.h"

#include <algorithm>

namespace um
{
namespace detail
{
namespace poisson
{
namespace
{
/// 1D integrals of hat functions on [0, res] cells of width h, for a node in boundary case
/// bc (0: at 0, 1: interior, 2: at res) and neighbour offset d in -1..1.
struct Stencils1D
{
  double M[3][3], K[3][3], D[3][3];
  explicit Stencils1D(double h)
  {
    for (int bc = 0; bc < 3; ++bc)
    {
      const double L = bc != 0 ? 1.0 : 0.0, R = bc != 2 ? 1.0 : 0.0;
      M[bc][0] = L * h / 6;
      M[bc][1] = (L + R) * h / 3;
      M[bc][2] = R * h / 6;
      K[bc][0] = -L / h;
      K[bc][1] = (L + R) / h;
      K[bc][2] = -R / h;
      D[bc][0] = 0.5 * L; // integral of phi_i' phi_{i-1}
      D[bc][1] = 0.5 * L - 0.5 * R;
      D[bc][2] = -0.5 * R;
    }
  }
};
} // namespace

Stencils::Stencils(double h)
  : L(27 * 27)
  , G(27 * 27)
{
  const Stencils1D s(h);
  for (int cz = 0; cz < 3; ++cz)
    for (int cy = 0; cy < 3; ++cy)
      for (int cx = 0; cx < 3; ++cx)
      {
        const int combo = cx + 3 * cy + 9 * cz;
        for (int dz = 0; dz < 3; ++dz)
          for (int dy = 0; dy < 3; ++dy)
            for (int dx = 0; dx < 3; ++dx)
            {
              const int o = dx + 3 * dy + 9 * dz;
              L[combo * 27 + o] = s.K[cx][dx] * s.M[cy][dy] * s.M[cz][dz] +
                s.M[cx][dx] * s.K[cy][dy] * s.M[cz][dz] + s.M[cx][dx] * s.M[cy][dy] * s.K[cz][dz];
              G[combo * 27 + o] = Vec3(s.D[cx][dx] * s.M[cy][dy] * s.M[cz][dz],
                s.M[cx][dx] * s.D[cy][dy] * s.M[cz][dz], s.M[cx][dx] * s.M[cy][dy] * s.D[cz][dz]);
            }
      }
}

// Right-hand sides b_d = integral grad(B_i) . V. V is the sum over samples of
// area * normal * (trilinear splat kernel at the sample's depth). For each level d the exact
// Galerkin right-hand side is restriction of (G * splats) of samples at depth >= d (bottom-up,
// here) + G_d * (splats of shallower samples prolonged to d) (top-down, fused with the solve).
// Splats are kept sparse: (node, vector) pairs per level.
void Reconstructor::buildRhs()
{
  splats.assign(D + 1, {});
  {
    // at most 8 entries per sample of a level: reserve instead of growing
    std::vector<std::size_t> perDepth(D + 1, 0);
    for (int sd : sdepth)
    {
      ++perDepth[sd];
    }
    for (int d = 0; d <= D; ++d)
    {
      splats[d].reserve(8 * perDepth[d]);
    }
  }
  for (std::size_t s = 0; s < P.size(); ++s)
  {
    const int d = sdepth[s];
    const Level& L = lv[d];
    const I3 c = cellAt(static_cast<int>(s), d);
    const Vec3 t = P[s] * L.res - Vec3(c[0], c[1], c[2]);
    const Vec3 v = area[s] * Nrm[s];
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
        {
          const double w = (i ? t[0] : 1 - t[0]) * (j ? t[1] : 1 - t[1]) * (k ? t[2] : 1 - t[2]);
          const std::int32_t ni = L.findNode({ c[0] + i, c[1] + j, c[2] + k });
          if (ni >= 0)
          {
            splats[d].push_back({ ni, w * v });
          }
        }
  }
  for (int d = 0; d <= D; ++d)
  {
    auto& sp = splats[d];
    std::stable_sort(sp.begin(), sp.end(),
      [](const std::pair<std::int32_t, Vec3>& a, const std::pair<std::int32_t, Vec3>& b)
      { return a.first < b.first; });
    std::size_t w = 0;
    for (std::size_t r = 0; r < sp.size(); ++r)
    {
      if (w > 0 && sp[w - 1].first == sp[r].first)
      {
        sp[w - 1].second += sp[r].second;
      }
      else
      {
        sp[w++] = sp[r];
      }
    }
    sp.resize(w);
    sp.shrink_to_fit();
  }
  // bottom-up: own splats (G scattered from the splat nodes, which are all active) plus the
  // restriction of the finer levels' part
  std::vector<double> bf, bcoarse;
  for (int d = D; d >= 0; --d)
  {
    Level& L = lv[d];
    const Stencils st(L.h);
    const double inv = 1.0 / (L.h * L.h * L.h);
    bcoarse.assign(L.nodes.size(), 0.0);
    for (const auto& sp : splats[d])
    {
      const std::int32_t k = sp.first; // active, or a Dirichlet node on the cube boundary
      std::int32_t row[27];
      neighbours27(L, static_cast<std::size_t>(k), demorton(L.nodes[k]), row);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
          {
            const std::int32_t i = row[offsetIndex(dx, dy, dz)];
            if (i >= 0)
            {
              // G_ik with k at offset -(dx,dy,dz) from i
              bcoarse[i] += st.G[L.combo[i] * 27 + offsetIndex(-dx, -dy, -dz)].dot(sp.second) * inv;
            }
          }
    }
    if (d < D)
    {
      const Level& F = lv[d + 1];
      for (std::size_t m = 0; m < F.nodes.size(); ++m)
      {
        const double v = bf[m];
        if (v != 0)
        {
          forCoarseParents(
            L, demorton(F.nodes[m]), [&](std::int32_t ci, double w) { bcoarse[ci] += w * v; });
        }
      }
    }
    bf.swap(bcoarse);
    L.b = bf;
  }
}

Screening Reconstructor::screening(const Level& L) const
{
  Screening S;
  S.alpha = opt.pointWeight * double(1 << L.depth);
  std::vector<std::uint32_t> inc;
  inc.reserve(P.size());
  for (std::size_t s = 0; s < P.size(); ++s)
  {
    if (L.findCell(cellAt(static_cast<int>(s), L.depth)) >= 0)
    {
      inc.push_back(static_cast<std::uint32_t>(s));
    }
  }
  const std::size_t m = S.alpha > 0 ? inc.size() : 0;
  S.corner.resize(m * 8);
  S.weight.resize(m * 8);
  S.sampleW.resize(m);
  parallelFor(
    m,
    [&](std::size_t q)
    {
      const int s = static_cast<int>(inc[q]);
      const I3 c = cellAt(s, L.depth);
      const Vec3 t = P[s] * L.res - Vec3(c[0], c[1], c[2]);
      int e = 0;
      for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
          for (int i = 0; i < 2; ++i, ++e)
          {
            S.weight[q * 8 + e] = static_cast<float>(
              (i ? t[0] : 1 - t[0]) * (j ? t[1] : 1 - t[1]) * (k ? t[2] : 1 - t[2]));
            S.corner[q * 8 + e] = L.findNode({ c[0] + i, c[1] + j, c[2] + k });
          }
      S.sampleW[q] = S.alpha * area[s];
    },
    threads, 4096);
  const std::size_t n = L.nodes.size();
  S.start.assign(n + 1, 0);
  for (std::size_t e = 0; e < m * 8; ++e)
  {
    ++S.start[S.corner[e] + 1];
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    S.start[i + 1] += S.start[i];
  }
  S.entry.resize(m * 8);
  std::vector<std::uint32_t> fill(S.start.begin(), S.start.end() - 1);
  for (std::size_t e = 0; e < m * 8; ++e)
  {
    S.entry[fill[S.corner[e]]++] = static_cast<std::uint32_t>(e);
  }
  return S;
}
} // namespace poisson
} // namespace detail
} // namespace um
