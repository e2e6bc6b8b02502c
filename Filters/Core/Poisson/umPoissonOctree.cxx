// Octree of the screened Poisson reconstruction: samples in the unit cube, their depths, the
// cells and nodes of every level, neighbour tables. See umPoissonInternal.h.
#include "umPoissonInternal.h"

#include "umKdTree.h"
#include "umRadixSort.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace um
{
namespace detail
{
namespace poisson
{
namespace
{
/// How many samples a node of size h "holds", per unit of sample density rho (samples per unit
/// area): n = kNodeCount * rho * h^2, the value PCL's kernel count (PoissonRecon 4), whose
/// samplesPerNode we follow, gives on a uniformly sampled plane (README.md, "Sample depth").
constexpr double kNodeCount = 0.725;
/// Neighbours of the kNN density estimate.
constexpr std::size_t kDensityNeighbours = 10;
} // namespace

void Reconstructor::normalise(const std::vector<Vec3>& points, const std::vector<Vec3>& normals)
{
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  centre = 0.5 * (lo + hi);
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0))
  {
    throw Error("reconstructScreenedPoisson: all points are identical");
  }
  worldScale = extent * std::max(1.0, opt.scale);
  if (opt.cubeSize > 0)
  {
    centre = opt.cubeCentre;
    worldScale = opt.cubeSize;
    if ((hi - centre).maxCoeff() > 0.5 * worldScale || (centre - lo).maxCoeff() > 0.5 * worldScale)
    {
      throw Error("reconstructScreenedPoisson: a sample lies outside the given cube");
    }
  }
  const std::size_t n = points.size();
  P.resize(n);
  Nrm.resize(n);
  cellD.resize(n);
  const int res = 1 << D;
  for (std::size_t i = 0; i < n; ++i)
  {
    P[i] = (points[i] - centre) / worldScale + Vec3::Constant(0.5);
    Nrm[i] = normals[i];
    for (int a = 0; a < 3; ++a)
    {
      int c = static_cast<int>(std::floor(P[i][a] * res));
      cellD[i][a] = std::min(std::max(c, 0), res - 1);
    }
  }
}

// Sample depths and areas from a kNN density estimate (smoothed over the neighbourhood). A
// sample's depth is the shallowest d (>= fullDepth, <= depth) whose node holds at most
// samplesPerNode samples (kNodeCount * rho * h_d^2 <= samplesPerNode): PCL computes the
// continuous depth at which a node holds exactly samplesPerNode samples and refines the tree
// to the next integer depth (its "top depth"): the sample's node holds between
// samplesPerNode / 4 and samplesPerNode samples (unless clamped to fullDepth or depth).
void Reconstructor::sampleDepths()
{
  const std::size_t n = P.size();
  const std::size_t k = std::min<std::size_t>(kDensityNeighbours, n - 1);
  const KdTree tree(P);
  std::vector<double> rho(n);
  std::vector<std::uint32_t> graph(n * k);
  parallelChunks(
    n, 2048,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::uint32_t> idx;
      std::vector<double> d2;
      for (std::size_t i = b; i < e; ++i)
      {
        tree.knn(P[i], k + 1, idx, d2);
        // distance to the k-th other sample; duplicates make it 0: floor at a tiny radius
        const double r2 = std::max(d2.back(), 1e-24);
        rho[i] = static_cast<double>(k) / (M_PI * r2);
        for (std::size_t j = 0; j < k; ++j)
        {
          graph[i * k + j] = j + 1 < idx.size() ? idx[j + 1] : static_cast<std::uint32_t>(i);
        }
      }
    },
    threads);
  std::vector<double> smooth(n);
  parallelFor(
    n,
    [&](std::size_t i)
    {
      // harmonic mean of the neighbourhood: the mean of the areas per sample
      double a = 1.0 / rho[i];
      for (std::size_t j = 0; j < k; ++j)
      {
        a += 1.0 / rho[graph[i * k + j]];
      }
      smooth[i] = static_cast<double>(k + 1) / a;
    },
    threads);
  sdepth.assign(n, L0);
  area.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    int d = L0;
    while (d < D)
    {
      const double h = 1.0 / (1 << d);
      if (kNodeCount * smooth[i] * h * h <= opt.samplesPerNode)
      {
        break;
      }
      ++d;
    }
    sdepth[i] = d;
    area[i] = 1.0 / smooth[i];
  }
  if (verbose())
  {
    std::vector<std::size_t> hist(D + 1, 0);
    for (int s : sdepth)
    {
      ++hist[s];
    }
    for (int d = 0; d <= D; ++d)
    {
      if (hist[d])
      {
        std::fprintf(stderr, "[poisson] samples at depth %d: %zu\n", d, hist[d]);
      }
    }
  }
}

void Reconstructor::buildNodes(Level& L)
{
  // Corner keys with the number of listed cells they are a corner of: (morton << 4) | count.
  // Cells normally come as complete sibling groups (the 8 children of a refined cell, in
  // order): a group's 64 corners are 27 distinct nodes, so emit those 27 with their counts
  // (less to sort, fewer fresh pages); otherwise 8 corners per cell with count 1. The buffer
  // is fully overwritten: no fill.
  const std::size_t nc = L.cells.size();
  bool groups = nc % 8 == 0 && nc > 0;
  for (std::size_t g = 0; groups && g < nc; g += 8)
  {
    groups = (L.cells[g] & 7) == 0 && L.cells[g + 7] == (L.cells[g] | 7);
  }
  ScratchVec<u64> keys;
  if (groups)
  {
    keys.resize(nc / 8 * 27);
    parallelFor(
      nc / 8,
      [&](std::size_t g)
      {
        const I3 c = demorton(L.cells[g * 8]); // lowest child: even coordinates
        u64* out = &keys[g * 27];
        for (int k = 0; k < 3; ++k)
          for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i)
            {
              const u64 count = u64(i == 1 ? 2 : 1) * (j == 1 ? 2 : 1) * (k == 1 ? 2 : 1);
              *out++ = (morton({ c[0] + i, c[1] + j, c[2] + k }) << 4) | count;
            }
      },
      threads, 512);
  }
  else
  {
    keys.resize(nc * 8);
    parallelFor(
      nc,
      [&](std::size_t ci)
      {
        const I3 c = demorton(L.cells[ci]);
        u64* out = &keys[ci * 8];
        for (int k = 0; k < 2; ++k)
          for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i)
            {
              *out++ = (morton({ c[0] + i, c[1] + j, c[2] + k }) << 4) | 1;
            }
      },
      threads, 4096);
  }
  radixSort(keys, threads);
  // a node is active when all its in-domain adjacent cells exist: count them by run length.
  // The unique keys are compacted in place (bit 63 marks active ones; keys use <= 39 bits),
  // then split into the node array, sized once (no growing act/ghost vectors).
  constexpr u64 kActive = u64(1) << 63;
  std::size_t nu = 0, na = 0;
  for (std::size_t i = 0; i < keys.size();)
  {
    const u64 node = keys[i] >> 4;
    std::size_t j = i;
    int cellCount = 0;
    while (j < keys.size() && (keys[j] >> 4) == node)
    {
      cellCount += static_cast<int>(keys[j] & 15);
      ++j;
    }
    const I3 c = demorton(node);
    int expect = 1;
    for (int a = 0; a < 3; ++a)
    {
      const bool onBoundary = c[a] == 0 || c[a] == L.res;
      expect *= !onBoundary ? 2 : (opt.neumannBoundary ? 1 : 1000); // Dirichlet: never active
    }
    const bool isActive = cellCount == expect;
    na += isActive;
    keys[nu++] = node | (isActive ? kActive : 0);
    i = j;
  }
  L.nActive = na;
  L.nodes.resize(nu);
  for (std::size_t i = 0, a = 0, g = na; i < nu; ++i)
  {
    L.nodes[(keys[i] & kActive) ? a++ : g++] = keys[i] & ~kActive;
  }
  release(keys);
  L.nodeIdx.build(L.nodes, threads);
  const std::size_t n = L.nodes.size();
  L.active.assign(n, 0);
  std::fill(L.active.begin(), L.active.begin() + L.nActive, 1);
  L.combo.assign(n, 13);
  parallelFor(
    n,
    [&](std::size_t i)
    {
      const I3 c = demorton(L.nodes[i]);
      L.combo[i] = static_cast<std::uint8_t>(
        boundaryCase(c[0], L.res) + 3 * boundaryCase(c[1], L.res) + 9 * boundaryCase(c[2], L.res));
    },
    threads, 4096);
}

void Reconstructor::buildNbr(Level& L)
{
  L.nbr.resize(L.nActive * 27); // every entry is written below
  parallelFor(
    L.nActive, [&](std::size_t i) { neighbours27(L, i, demorton(L.nodes[i]), &L.nbr[i * 27]); },
    threads, 2048);
}

void Reconstructor::buildOctree()
{
  lv.resize(D + 1);
  for (int d = 0; d <= D; ++d)
  {
    lv[d].depth = d;
    lv[d].res = 1 << d;
    lv[d].h = 1.0 / lv[d].res;
  }
  // complete levels
  for (int d = 0; d <= L0; ++d)
  {
    Level& L = lv[d];
    const u64 nc = u64(1) << (3 * d);
    L.cells.resize(nc);
    std::iota(L.cells.begin(), L.cells.end(), u64(0)); // Morton codes of a full 2^d cube
  }
  for (int d = 0; d <= D; ++d)
  {
    Level& L = lv[d];
    if (d > L0)
    {
      // children of the refined cells of the coarser level (Morton order is preserved)
      const Level& C = lv[d - 1];
      L.cells.clear();
      L.cells.reserve(8 *
        static_cast<std::size_t>(std::count(C.refined.begin(), C.refined.end(), std::uint8_t(1))));
      for (std::size_t i = 0; i < C.cells.size(); ++i)
      {
        if (C.refined[i])
        {
          for (u64 o = 0; o < 8; ++o)
          {
            L.cells.push_back((C.cells[i] << 3) | o);
          }
        }
      }
    }
    L.cellIdx.build(L.cells, threads);
    L.refined.assign(L.cells.size(), d < L0 ? 1 : 0);
    if (d >= L0 && d < D)
    {
      // refine the parents of the 3x3x3 neighbourhood (at depth d+1) of every sample deeper
      // than d: the sample's depth-(d+1) cell then has all its corner nodes active.
      std::vector<u64> mark;
      mark.reserve(8 *
        static_cast<std::size_t>(
          std::count_if(sdepth.begin(), sdepth.end(), [d](int sd) { return sd > d; })));
      const int fres = 1 << (d + 1);
      for (std::size_t s = 0; s < P.size(); ++s)
      {
        if (sdepth[s] <= d)
        {
          continue;
        }
        const I3 f = cellAt(static_cast<int>(s), d + 1);
        int cand[3][2], nc[3];
        for (int a = 0; a < 3; ++a)
        {
          nc[a] = 0;
          for (int o = -1; o <= 1; ++o)
          {
            const int q = f[a] + o;
            if (q < 0 || q >= fres)
            {
              continue;
            }
            const int p = q >> 1;
            if (nc[a] == 0 || cand[a][nc[a] - 1] != p)
            {
              cand[a][nc[a]++] = p;
            }
          }
        }
        for (int k = 0; k < nc[2]; ++k)
          for (int j = 0; j < nc[1]; ++j)
            for (int i = 0; i < nc[0]; ++i)
            {
              mark.push_back(morton({ cand[0][i], cand[1][j], cand[2][k] }));
            }
      }
      radixSort(mark, threads);
      mark.erase(std::unique(mark.begin(), mark.end()), mark.end());
      for (u64 m : mark)
      {
        const std::int32_t ci = L.cellIdx.find(m);
        if (ci >= 0)
        {
          L.refined[ci] = 1;
        }
      }
    }
    buildNodes(L);
    reportProgress(opt.progress, 0.05 + 0.1 * d / D);
  }
}
} // namespace poisson
} // namespace detail
} // namespace um
