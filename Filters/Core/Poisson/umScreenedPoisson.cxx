// Screened Poisson surface reconstruction on an adaptive octree with trilinear elements.
// See umScreenedPoisson.h for the method; comments below explain the invariants the code
// relies on (nested refinement, hanging-node values, canonical edge vertices).
#include "umScreenedPoisson.h"

#include "umKdTree.h"
#include "umMorton.h"
#include "umParallel.h"
#include "umRadixSort.h"
#include "umScratchVector.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace um
{
namespace
{
using u64 = std::uint64_t;


/// Releases a vector's storage (`v = {}` would only clear it and keep the capacity).
template <class V>
inline void release(V& v)
{
  V().swap(v);
}

/// How many samples a node of size h "holds", per unit of sample density rho (samples per unit
/// area): n = kNodeCount * rho * h^2. It is the value that PCL's Poisson (PoissonRecon 4), whose
/// samplesPerNode we follow, measures on a uniformly sampled plane: its count is a kernel
/// density estimate (quadratic B-spline weights over the 3x3x3 nodes around the sample, with a
/// correction for sampling a surface applied to one of the three weights per axis), which for an
/// axis-aligned plane averages (1.1140)^2 * 0.5842 = 0.725 rho h^2. On ahn3_02533 its count
/// divided by our rho h^2 has median 0.73 (5th-95th percentile 0.62-0.85) at depth 8.
constexpr double kNodeCount = 0.725;
/// Value of the implicit function on the cube boundary with Dirichlet conditions.
constexpr double kOutsideValue = 0.5;
/// Neighbours of the kNN density estimate.
constexpr std::size_t kDensityNeighbours = 10;

// ---------------------------------------------------------------- Morton keys, hash index
using I3 = std::array<int, 3>;
inline u64 morton(const I3& c)
{
  return spreadBits3(static_cast<u64>(c[0])) | (spreadBits3(static_cast<u64>(c[1])) << 1) |
    (spreadBits3(static_cast<u64>(c[2])) << 2);
}
inline I3 demorton(u64 m)
{
  return { static_cast<int>(compactBits3(m)), static_cast<int>(compactBits3(m >> 1)),
    static_cast<int>(compactBits3(m >> 2)) };
}

/// Open-addressing map from unique 64-bit keys to their position in a key array.
class KeyIndex
{
public:
  void build(const std::vector<u64>& keys)
  {
    int bits = 4;
    while ((std::size_t(1) << bits) < keys.size() * 2 + 16)
    {
      ++bits;
    }
    Shift = 64 - bits;
    Mask = (u64(1) << bits) - 1;
    // Keys is only read where Vals marks a used slot: no need to zero it
    Keys.clear();
    Keys.resize(std::size_t(1) << bits);
    Vals.assign(std::size_t(1) << bits, -1);
    for (std::size_t i = 0; i < keys.size(); ++i)
    {
      u64 s = slot(keys[i]);
      while (Vals[s] >= 0)
      {
        s = (s + 1) & Mask;
      }
      Keys[s] = keys[i];
      Vals[s] = static_cast<std::int32_t>(i);
    }
  }
  std::int32_t find(u64 key) const
  {
    u64 s = slot(key);
    for (;;)
    {
      const std::int32_t v = Vals[s];
      if (v < 0)
      {
        return -1;
      }
      if (Keys[s] == key)
      {
        return v;
      }
      s = (s + 1) & Mask;
    }
  }
  void clear()
  {
    release(Keys);
    release(Vals);
  }
  std::size_t bytes() const { return Keys.capacity() * 8 + Vals.capacity() * 4; }

private:
  u64 slot(u64 k) const { return (k * 0x9E3779B97F4A7C15ULL) >> Shift; }
  ScratchVec<u64> Keys;
  std::vector<std::int32_t> Vals;
  int Shift = 60;
  u64 Mask = 15;
};

/// Map from Morton keys to indices: a hash of aligned 8x8x8 bricks, each a dense array of 512
/// indices. Neighbouring keys mostly share a brick, so lookups stay in cache.
class BrickIndex
{
public:
  /// @param keys Morton keys (any order), value = position in the array
  void build(const std::vector<u64>& keys, int threads)
  {
    std::vector<u64> bricks;
    bricks.reserve(keys.size() / 64 + 1);
    for (u64 k : keys)
    {
      if (bricks.empty() || bricks.back() != (k >> 9))
      {
        bricks.push_back(k >> 9);
      }
    }
    std::sort(bricks.begin(), bricks.end());
    bricks.erase(std::unique(bricks.begin(), bricks.end()), bricks.end());
    Bricks.build(bricks);
    Dense.assign(bricks.size() * 512, -1);
    // keys are unique, so every key has its own slot: a race-free parallel fill
    parallelFor(
      keys.size(),
      [&](std::size_t i) {
        const std::int32_t b = Bricks.find(keys[i] >> 9);
        Dense[std::size_t(b) * 512 + (keys[i] & 511)] = static_cast<std::int32_t>(i);
      },
      threads, 8192);
  }
  std::int32_t find(u64 key) const
  {
    const std::int32_t b = Bricks.find(key >> 9);
    return b < 0 ? -1 : Dense[std::size_t(b) * 512 + (key & 511)];
  }

  std::size_t bytes() const { return Dense.capacity() * 4 + Bricks.bytes(); }

  /// Two-step lookup for many keys of the same few bricks: brick(key >> 9) once, then
  /// inBrick(b, key) for each key of that brick (b >= 0).
  std::int32_t brick(u64 brickKey) const { return Bricks.find(brickKey); }
  std::int32_t inBrick(std::int32_t b, u64 key) const
  {
    return Dense[std::size_t(b) * 512 + (key & 511)];
  }

private:
  KeyIndex Bricks;
  std::vector<std::int32_t> Dense;
};

// ---------------------------------------------------------------- octree levels
struct Level
{
  int depth = 0;
  int res = 1; // cells per axis; nodes per axis res + 1
  double h = 1;
  std::vector<u64> cells; // Morton keys, sorted
  BrickIndex cellIdx;
  std::vector<std::uint8_t> refined;
  std::vector<u64> nodes; // Morton keys of node coordinates: active nodes first, then the
                          // hanging ("ghost") ones, each part in Morton order
  std::size_t nActive = 0;
  BrickIndex nodeIdx;
  std::vector<std::uint8_t> active; // all adjacent in-domain cells are in this level
  std::vector<std::uint8_t> combo;  // boundary case 0..26 (13: interior)
  ScratchVec<std::int32_t> nbr;     // 27 per active node, -1 when absent
  std::vector<double> x;            // nodal values of the implicit function
  std::vector<double> b;            // right-hand side

  bool inCells(const I3& c) const
  {
    return c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] < res && c[1] < res && c[2] < res;
  }
  bool inNodes(const I3& c) const
  {
    return c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] <= res && c[1] <= res && c[2] <= res;
  }
  std::int32_t findCell(const I3& c) const { return inCells(c) ? cellIdx.find(morton(c)) : -1; }
  std::int32_t findNode(const I3& c) const { return inNodes(c) ? nodeIdx.find(morton(c)) : -1; }
  bool isRefined(const I3& c) const
  {
    const std::int32_t i = findCell(c);
    return i >= 0 && refined[i];
  }
};

inline int offsetIndex(int dx, int dy, int dz)
{
  return (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1);
}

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

/// Laplacian (27 per combo) and gradient-mass (27 x 3 per combo) stencils of one level.
struct Stencils
{
  std::vector<double> L;  // [combo][27]
  std::vector<Vec3> G;    // [combo][27]: integral of grad(B_i) B_j
  explicit Stencils(double h)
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
                  s.M[cx][dx] * s.K[cy][dy] * s.M[cz][dz] +
                  s.M[cx][dx] * s.M[cy][dy] * s.K[cz][dz];
                G[combo * 27 + o] = Vec3(s.D[cx][dx] * s.M[cy][dy] * s.M[cz][dz],
                  s.M[cx][dx] * s.D[cy][dy] * s.M[cz][dz], s.M[cx][dx] * s.M[cy][dy] * s.D[cz][dz]);
              }
        }
  }
};

inline int boundaryCase(int c, int res)
{
  return c == 0 ? 0 : (c == res ? 2 : 1);
}

/// Calls fn(coarseNodeIndex, weight) for the coarse-level nodes whose hat functions give the
/// value at fine node `f` (prolongation of trilinear elements; weights 1 or 1/2 per axis), in a
/// fixed order. Nodes missing in the coarse level are skipped (they carry zero).
template <class Fn>
inline void forCoarseParents(const Level& coarse, const I3& f, Fn&& fn)
{
  int lo[3], n[3];
  for (int a = 0; a < 3; ++a)
  {
    if ((f[a] & 1) == 0)
    {
      lo[a] = f[a] >> 1;
      n[a] = 1;
    }
    else
    {
      lo[a] = f[a] >> 1;
      n[a] = 2;
    }
  }
  // the (up to 8) parents mostly share one 8x8x8 brick of the node index: remember the last
  // brick looked up instead of hashing every parent (same indices as coarse.findNode)
  u64 lastBrick = 0;
  std::int32_t lastB = -2; // -2: nothing looked up yet
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
      {
        const I3 q{ lo[0] + i, lo[1] + j, lo[2] + k };
        if (!coarse.inNodes(q))
        {
          continue;
        }
        const u64 key = morton(q);
        if (lastB == -2 || (key >> 9) != lastBrick)
        {
          lastBrick = key >> 9;
          lastB = coarse.nodeIdx.brick(lastBrick);
        }
        const std::int32_t c = lastB < 0 ? -1 : coarse.nodeIdx.inBrick(lastB, key);
        if (c >= 0)
        {
          const double w =
            (n[0] == 2 ? 0.5 : 1.0) * (n[1] == 2 ? 0.5 : 1.0) * (n[2] == 2 ? 0.5 : 1.0);
          fn(c, w);
        }
      }
}

// deterministic dot product of the first n entries
template <class VA, class VB>
double dotN(const VA& a, const VB& b, std::size_t n, int threads)
{
  return parallelReduce(
    n, 8192, 0.0,
    [&](std::size_t s, std::size_t e) {
      double acc = 0;
      for (std::size_t i = s; i < e; ++i)
      {
        acc += a[i] * b[i];
      }
      return acc;
    },
    std::plus<double>(), threads);
}

/// Screening data of one level: samples inside its cells with their 8 corner nodes/weights,
/// and the transposed lists (node -> entries) for gathering.
struct Screening
{
  double alpha = 0;
  ScratchVec<std::int32_t> corner;  // 8 per included sample
  ScratchVec<float> weight;         // 8 per included sample
  ScratchVec<double> sampleW;       // per included sample: alpha * area
  std::vector<std::uint32_t> start; // per node: CSR start into entries
  ScratchVec<std::uint32_t> entry;  // included-sample*8 + corner
};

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
      [&](std::size_t s) {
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
      [&](std::size_t i) {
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
      [&](std::size_t i) {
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
        [&](std::size_t i) {
          L.x[i] += alpha * p[i];
          r[i] -= alpha * q[i];
        },
        threads, 8192);
      const double rzNew = parallelReduce(
        na, 8192, 0.0,
        [&](std::size_t s, std::size_t e) {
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

/// Resident size of the process (verbose diagnostics).
inline double rssMB()
{
  long rss = 0;
  if (FILE* st = std::fopen("/proc/self/status", "r"))
  {
    char line[256];
    while (std::fgets(line, sizeof line, st))
    {
      std::sscanf(line, "VmRSS: %ld", &rss);
    }
    std::fclose(st);
  }
  return rss / 1024.0;
}

/// Gives freed heap pages back to the system (glibc keeps them otherwise).
inline void releaseMemory()
{
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

// ---------------------------------------------------------------- the reconstruction
struct Reconstructor
{
  const PoissonOptions& opt;
  int D = 8, L0 = 5, threads = 1;
  std::vector<Vec3> P;      // samples in the unit cube
  std::vector<Vec3> Nrm;    // normals
  std::vector<I3> cellD;    // finest (depth D) cell of each sample
  std::vector<int> sdepth;  // splat depth of each sample
  std::vector<double> area; // area each sample stands for (unit-cube units)
  std::vector<Level> lv;
  Vec3 centre;
  double worldScale = 1;
  double iso = 0;

  explicit Reconstructor(const PoissonOptions& o)
    : opt(o)
  {
  }

  I3 cellAt(int sampleIdx, int d) const
  {
    const I3& c = cellD[sampleIdx];
    const int s = D - d;
    return { c[0] >> s, c[1] >> s, c[2] >> s };
  }

  void normalise(const std::vector<Vec3>& points, const std::vector<Vec3>& normals)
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
  void sampleDepths()
  {
    const std::size_t n = P.size();
    const std::size_t k = std::min<std::size_t>(kDensityNeighbours, n - 1);
    const KdTree tree(P);
    std::vector<double> rho(n);
    std::vector<std::uint32_t> graph(n * k);
    parallelChunks(
      n, 2048,
      [&](std::size_t, std::size_t b, std::size_t e) {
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
      [&](std::size_t i) {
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
    if (std::getenv("UM_POISSON_VERBOSE"))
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

  void buildNodes(Level& L)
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
        [&](std::size_t g) {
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
        [&](std::size_t ci) {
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
      [&](std::size_t i) {
        const I3 c = demorton(L.nodes[i]);
        L.combo[i] = static_cast<std::uint8_t>(boundaryCase(c[0], L.res) +
          3 * boundaryCase(c[1], L.res) + 9 * boundaryCase(c[2], L.res));
      },
      threads, 4096);
  }

  /// Indices of the 27 nodes around node i (at c) of L, in offsetIndex order, -1 when absent:
  /// the same as L.findNode, row[13] = i.
  static void neighbours27(const Level& L, std::size_t i, const I3& c, std::int32_t* row)
  {
    // the 3x3x3 block spans at most 2 bricks per axis: look each brick up once (lazily),
    // not each of the 26 neighbours through the hash
    int lo[3];
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = (c[a] + 7) / 8 - 1; // brick of c - 1 (floor division, c - 1 may be -1)
    }
    std::int32_t brickIdx[8] = { -2, -2, -2, -2, -2, -2, -2, -2 }; // -2: not looked up yet
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
        {
          const I3 q{ c[0] + dx, c[1] + dy, c[2] + dz };
          std::int32_t v = -1;
          if (!(dx || dy || dz))
          {
            v = static_cast<std::int32_t>(i);
          }
          else if (L.inNodes(q))
          {
            const I3 bq{ q[0] >> 3, q[1] >> 3, q[2] >> 3 };
            const int sel = (bq[0] - lo[0]) | ((bq[1] - lo[1]) << 1) | ((bq[2] - lo[2]) << 2);
            if (brickIdx[sel] == -2)
            {
              brickIdx[sel] = L.nodeIdx.brick(morton(bq));
            }
            if (brickIdx[sel] >= 0)
            {
              v = L.nodeIdx.inBrick(brickIdx[sel], morton(q));
            }
          }
          row[offsetIndex(dx, dy, dz)] = v;
        }
  }

  /// 27-neighbour tables of the active nodes (built per level when needed, then released).
  void buildNbr(Level& L)
  {
    L.nbr.resize(L.nActive * 27); // every entry is written below
    parallelFor(
      L.nActive,
      [&](std::size_t i) { neighbours27(L, i, demorton(L.nodes[i]), &L.nbr[i * 27]); },
      threads, 2048);
  }

  void buildOctree()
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
        L.cells.reserve(8 * static_cast<std::size_t>(
                              std::count(C.refined.begin(), C.refined.end(), std::uint8_t(1))));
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
        mark.reserve(8 * static_cast<std::size_t>(std::count_if(
                           sdepth.begin(), sdepth.end(), [d](int sd) { return sd > d; })));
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

  // Right-hand sides b_d = integral grad(B_i) . V. V is the sum over samples of
  // area * normal * (trilinear splat kernel at the sample's depth). For each level d the exact
  // Galerkin right-hand side is restriction of (G * splats) of samples at depth >= d (bottom-up,
  // here) + G_d * (splats of shallower samples prolonged to d) (top-down, fused with the solve).
  // Splats are kept sparse: (node, vector) pairs per level.
  std::vector<std::vector<std::pair<std::int32_t, Vec3>>> splats;

  void buildRhs()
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
        [](const std::pair<std::int32_t, Vec3>& a, const std::pair<std::int32_t, Vec3>& b) {
          return a.first < b.first;
        });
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

  Screening screening(const Level& L)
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
      [&](std::size_t q) {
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

  // values of the nodes that are not active at level d from level d-1 (hanging nodes)
  void prolong(int d, bool ghostsOnly)
  {
    Level& L = lv[d];
    const Level& C = lv[d - 1];
    if (L.x.size() != L.nodes.size())
    {
      L.x.assign(L.nodes.size(), 0.0);
    }
    parallelFor(
      L.nodes.size(),
      [&](std::size_t m) {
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

  void solve()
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
          [&](std::size_t m) {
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
          [&](std::size_t i) {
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
      // smaller level freed; trimming them cost about 1 s of CPU (page faults, ahn3_02533 at
      // depth 10) to save 6 MB of peak (16 MB at depth 11)
      const Screening S = screening(L);
      Solver solver{ st, L, S, threads, work };
      const bool full = d <= L0;
      const int its = solver.solve(full ? 2000 : opt.cgIterations, full ? 1e-7 : opt.cgTolerance);
      if (std::getenv("UM_POISSON_VERBOSE"))
      {
        std::fprintf(stderr,
          "[poisson] level %2d cells %9zu nodes %9zu active %9zu samples %8zu cg %d  index MB: "
          "cells %.1f nodes %.1f\n",
          d, L.cells.size(), L.nodes.size(), L.nActive, S.sampleW.size(), its,
          L.cellIdx.bytes() / 1048576.0, L.nodeIdx.bytes() / 1048576.0);
      }
      const double before = rssMB();
      release(L.b);
      L.nbr.swap(nbrPool); // not needed after the level's solve: back to the pool
      release(L.nbr);
      if (std::getenv("UM_POISSON_VERBOSE"))
      {
        std::fprintf(stderr, "[poisson]   rss at end of level %d: %.1f -> %.1f MB\n", d, before, rssMB());
      }
      reportProgress(opt.progress, 0.2 + 0.5 * (d + 1) / (D + 1));
    }
    release(splats);
  }

  /// Leaf containing p (unit cube): level and cell.
  std::pair<int, I3> leafAt(const Vec3& p) const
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

  double evaluate(const Vec3& p, Vec3* grad) const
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

  void computeIso()
  {
    // area-weighted sum of the function and the total area, per chunk then in chunk order
    using Sums = std::array<double, 2>;
    const Sums sums = parallelReduce(
      P.size(), 4096, Sums{ 0.0, 0.0 },
      [&](std::size_t b, std::size_t e) {
        Sums acc{ 0.0, 0.0 };
        for (std::size_t i = b; i < e; ++i)
        {
          acc[0] += area[i] * evaluate(P[i], nullptr);
          acc[1] += area[i];
        }
        return acc;
      },
      [](const Sums& acc, const Sums& p) { return Sums{ acc[0] + p[0], acc[1] + p[1] }; },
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

  // ------------------------------------------------------------ surface extraction
  struct EdgeVertex
  {
    u64 key;
    Vec3 pos;
  };
  struct Seg
  {
    u64 a, b;
  };
  struct ChunkOut
  {
    std::vector<EdgeVertex> verts;
    std::vector<Vec3> centres;
    std::vector<std::array<u64, 3>> tris; // edge keys, or kCentre | local centre index
  };
  static constexpr u64 kCentre = u64(1) << 63;

  bool inside(double v) const { return v < iso; }

  double nodeValue(int m, const I3& c) const
  {
    const std::int32_t i = lv[m].findNode(c);
    return i >= 0 ? lv[m].x[i] : iso; // absent nodes cannot happen on a valid octree
  }

  /// Canonical vertex of a sign change on the edge (level m, axis, lower node): descends to the
  /// finest sub-edge present in the octree. The function is linear along any edge of a leaf,
  /// so every cell sharing (part of) the edge finds the same sub-edge and position.
  EdgeVertex edgeVertex(int m, int axis, I3 lo, double va, double vb) const
  {
    while (m < D)
    {
      I3 mid{ 2 * lo[0], 2 * lo[1], 2 * lo[2] };
      mid[axis] += 1;
      const std::int32_t idx = lv[m + 1].findNode(mid);
      if (idx < 0)
      {
        break;
      }
      const double vm = lv[m + 1].x[idx];
      lo = { 2 * lo[0], 2 * lo[1], 2 * lo[2] };
      if (inside(va) != inside(vm))
      {
        vb = vm;
      }
      else
      {
        lo[axis] += 1;
        va = vm;
      }
      ++m;
    }
    double t = (iso - va) / (vb - va);
    if (!(t >= 0))
    {
      t = 0;
    }
    if (t > 1)
    {
      t = 1;
    }
    Vec3 pos(lo[0], lo[1], lo[2]);
    pos[axis] += t;
    pos *= lv[m].h;
    const u64 key = (u64(m) << 59) | (u64(axis) << 57) | morton(lo);
    return { key, pos };
  }

  /// Iso-segments of the face (level m, normal axis a, lower corner F), on its finest
  /// subdivision, oriented with the inside on the right seen from +a.
  void faceSegments(int m, int a, const I3& F, std::vector<Seg>& segs, std::vector<EdgeVertex>& verts) const
  {
    const Level& L = lv[m];
    if (m < D)
    {
      I3 lower = F;
      lower[a] -= 1;
      if (L.isRefined(lower) || L.isRefined(F))
      {
        const int u = (a + 1) % 3, v = (a + 2) % 3;
        for (int j = 0; j < 2; ++j)
          for (int i = 0; i < 2; ++i)
          {
            I3 G{ 2 * F[0], 2 * F[1], 2 * F[2] };
            G[u] += i;
            G[v] += j;
            faceSegments(m + 1, a, G, segs, verts);
          }
        return;
      }
    }
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    I3 q[4] = { F, F, F, F };
    q[1][u] += 1;
    q[2][u] += 1;
    q[2][v] += 1;
    q[3][v] += 1;
    double val[4];
    int mask = 0;
    for (int k = 0; k < 4; ++k)
    {
      val[k] = nodeValue(m, q[k]);
      mask |= inside(val[k]) ? (1 << k) : 0;
    }
    if (mask == 0 || mask == 15)
    {
      return;
    }
    // CCW edges: q0->q1 (u), q1->q2 (v), q2->q3 (u, lower q3), q3->q0 (v, lower q0)
    struct X
    {
      u64 key;
      bool entry;
    };
    X xs[4];
    int nx = 0;
    for (int k = 0; k < 4; ++k)
    {
      const int k1 = (k + 1) & 3;
      const bool in0 = (mask >> k) & 1, in1 = (mask >> k1) & 1;
      if (in0 == in1)
      {
        continue;
      }
      int axis, lo;
      switch (k)
      {
        case 0: axis = u; lo = 0; break;
        case 1: axis = v; lo = 1; break;
        case 2: axis = u; lo = 3; break;
        default: axis = v; lo = 0; break;
      }
      const int hi = (k == 0) ? 1 : (k == 1) ? 2 : (k == 2) ? 2 : 3;
      const EdgeVertex ev = edgeVertex(m, axis, q[lo], val[lo], val[hi]);
      verts.push_back(ev);
      xs[nx++] = { ev.key, !in0 && in1 };
    }
    if (nx == 2)
    {
      if (xs[0].entry)
      {
        segs.push_back({ xs[0].key, xs[1].key });
      }
      else
      {
        segs.push_back({ xs[1].key, xs[0].key });
      }
      return;
    }
    // saddle: decide with the face-centre value of the bilinear interpolant
    const double centre = 0.25 * (val[0] + val[1] + val[2] + val[3]);
    const bool join = inside(centre);
    for (int k = 0; k < 4; ++k)
    {
      if (!xs[k].entry)
      {
        continue;
      }
      const int partner = join ? (k + 3) & 3 : (k + 1) & 3;
      segs.push_back({ xs[k].key, xs[partner].key });
    }
  }

  /// Bit mask of the faces (2*axis + side) of the leaf (d, c) that contain the edge vertex.
  static int faceMask(u64 key, int d, const I3& c)
  {
    const int m = static_cast<int>(key >> 59);
    const int axis = static_cast<int>((key >> 57) & 3);
    const I3 lo = demorton(key & ((u64(1) << 57) - 1));
    const int s = m - d;
    int mask = 0;
    for (int b = 0; b < 3; ++b)
    {
      if (b == axis)
      {
        continue;
      }
      if (lo[b] == (c[b] << s))
      {
        mask |= 1 << (2 * b);
      }
      if (lo[b] == ((c[b] + 1) << s))
      {
        mask |= 1 << (2 * b + 1);
      }
    }
    return mask;
  }

  void processLeaf(int d, const I3& c, ChunkOut& out, std::vector<Seg>& segs,
    std::vector<EdgeVertex>& posCache) const
  {
    segs.clear();
    posCache.clear();
    for (int a = 0; a < 3; ++a)
    {
      for (int side = 0; side < 2; ++side)
      {
        I3 F = c;
        F[a] += side;
        const std::size_t before = segs.size();
        faceSegments(d, a, F, segs, posCache);
        if (side == 0)
        {
          for (std::size_t k = before; k < segs.size(); ++k)
          {
            std::swap(segs[k].a, segs[k].b);
          }
        }
      }
    }
    if (segs.empty())
    {
      return;
    }
    out.verts.insert(out.verts.end(), posCache.begin(), posCache.end());
    // chain segments into closed loops (each vertex starts exactly one segment)
    std::sort(segs.begin(), segs.end(), [](const Seg& x, const Seg& y) { return x.a < y.a; });
    std::vector<char> used(segs.size(), 0);
    auto findFrom = [&](u64 k) -> std::ptrdiff_t {
      auto it = std::lower_bound(
        segs.begin(), segs.end(), k, [](const Seg& s, u64 key) { return s.a < key; });
      if (it == segs.end() || it->a != k)
      {
        return -1;
      }
      return it - segs.begin();
    };
    auto posOf = [&](u64 k) -> Vec3 {
      for (const EdgeVertex& e : posCache)
      {
        if (e.key == k)
        {
          return e.pos;
        }
      }
      return Vec3::Zero();
    };
    std::vector<u64> loop;
    for (std::size_t s0 = 0; s0 < segs.size(); ++s0)
    {
      if (used[s0])
      {
        continue;
      }
      loop.clear();
      std::ptrdiff_t s = static_cast<std::ptrdiff_t>(s0);
      while (s >= 0 && !used[s])
      {
        used[s] = 1;
        loop.push_back(segs[s].a);
        s = findFrom(segs[s].b);
      }
      const std::size_t k = loop.size();
      if (k < 3)
      {
        continue; // cannot happen for consistent input
      }
      if (k == 3)
      {
        out.tris.push_back({ loop[0], loop[1], loop[2] });
        continue;
      }
      // fan from a vertex whose diagonals do not lie on a leaf face (such a diagonal could be
      // used by the neighbour too and make an edge non-manifold); else a centre vertex
      std::vector<int> masks(k);
      for (std::size_t i = 0; i < k; ++i)
      {
        masks[i] = faceMask(loop[i], d, c);
      }
      int apex = -1;
      for (std::size_t a = 0; a < k && apex < 0; ++a)
      {
        bool ok = true;
        for (std::size_t j = 2; j + 1 < k && ok; ++j)
        {
          ok = (masks[a] & masks[(a + j) % k]) == 0;
        }
        if (ok)
        {
          apex = static_cast<int>(a);
        }
      }
      if (apex >= 0)
      {
        for (std::size_t j = 1; j + 1 < k; ++j)
        {
          out.tris.push_back({ loop[apex], loop[(apex + j) % k], loop[(apex + j + 1) % k] });
        }
      }
      else
      {
        Vec3 ctr = Vec3::Zero();
        for (u64 key : loop)
        {
          ctr += posOf(key);
        }
        ctr /= static_cast<double>(k);
        const u64 ci = kCentre | out.centres.size();
        out.centres.push_back(ctr);
        for (std::size_t j = 0; j < k; ++j)
        {
          out.tris.push_back({ ci, loop[j], loop[(j + 1) % k] });
        }
      }
    }
  }
  /// Extracts the iso-surface (unit-cube coordinates).
  TriangleMesh extract()
  {
    std::vector<std::pair<int, u64>> leaves;
    {
      std::size_t nLeaves = 0;
      for (int d = L0; d <= D; ++d)
      {
        nLeaves += static_cast<std::size_t>(
          std::count(lv[d].refined.begin(), lv[d].refined.end(), std::uint8_t(0)));
      }
      leaves.reserve(nLeaves);
    }
    for (int d = L0; d <= D; ++d)
    {
      const Level& L = lv[d];
      for (std::size_t i = 0; i < L.cells.size(); ++i)
      {
        if (!L.refined[i])
        {
          leaves.push_back({ d, L.cells[i] });
        }
      }
    }
    const std::size_t grain = 4096;
    std::vector<ChunkOut> outs(chunkCount(leaves.size(), grain));
    parallelChunks(
      leaves.size(), grain,
      [&](std::size_t ch, std::size_t b, std::size_t e) {
        std::vector<Seg> segs;
        std::vector<EdgeVertex> cache;
        ChunkOut& out = outs[ch];
        for (std::size_t li = b; li < e; ++li)
        {
          const int d = leaves[li].first;
          const Level& L = lv[d];
          const I3 c = demorton(leaves[li].second);
          int mask = 0;
          for (int k = 0, e8 = 0; k < 2; ++k)
            for (int j = 0; j < 2; ++j)
              for (int i = 0; i < 2; ++i, ++e8)
              {
                mask |= inside(nodeValue(d, { c[0] + i, c[1] + j, c[2] + k })) ? (1 << e8) : 0;
              }
          if (mask == 0 || mask == 255)
          {
            bool anyRefined = false;
            for (int a = 0; a < 3 && !anyRefined && d < D; ++a)
            {
              for (int s = -1; s <= 1; s += 2)
              {
                I3 q = c;
                q[a] += s;
                anyRefined = anyRefined || L.isRefined(q);
              }
            }
            if (!anyRefined)
            {
              continue;
            }
          }
          processLeaf(d, c, out, segs, cache);
        }
        // each edge vertex is seen by up to 4 leaves: deduplicate per chunk right away
        std::sort(out.verts.begin(), out.verts.end(),
          [](const EdgeVertex& x, const EdgeVertex& y) { return x.key < y.key; });
        out.verts.erase(std::unique(out.verts.begin(), out.verts.end(),
                          [](const EdgeVertex& x, const EdgeVertex& y) { return x.key == y.key; }),
          out.verts.end());
        out.verts.shrink_to_fit();
        out.tris.shrink_to_fit();
      },
      threads);
    // merge in chunk order: shared edge vertices by key, centre vertices appended
    std::vector<EdgeVertex> all;
    std::size_t nt = 0, nc = 0, nvAll = 0;
    for (const ChunkOut& o : outs)
    {
      nvAll += o.verts.size();
    }
    all.reserve(nvAll);
    for (ChunkOut& o : outs)
    {
      all.insert(all.end(), o.verts.begin(), o.verts.end());
      release(o.verts);
      nt += o.tris.size();
      nc += o.centres.size();
    }
    std::sort(all.begin(), all.end(),
      [](const EdgeVertex& x, const EdgeVertex& y) { return x.key < y.key; });
    all.erase(std::unique(all.begin(), all.end(),
                [](const EdgeVertex& x, const EdgeVertex& y) { return x.key == y.key; }),
      all.end());
    // Output layout (edge vertices, then per chunk its centres; triangles in chunk order) is
    // fixed by prefix sums, so the chunks fill their parts in parallel (the key lookups are
    // the bulk of the merge).
    const std::size_t nch = outs.size();
    std::vector<std::size_t> pointBase(nch), triBase(nch);
    {
      std::size_t pb = all.size(), tb = 0;
      for (std::size_t c = 0; c < nch; ++c)
      {
        pointBase[c] = pb;
        triBase[c] = tb;
        pb += outs[c].centres.size();
        tb += outs[c].tris.size();
      }
    }
    TriangleMesh mesh;
    mesh.points.resize(all.size() + nc);
    mesh.triangles.resize(nt);
    parallelFor(
      all.size(), [&](std::size_t i) { mesh.points[i] = all[i].pos; }, threads, 8192);
    parallelFor(
      nch,
      [&](std::size_t c) {
        const ChunkOut& o = outs[c];
        const std::size_t base = pointBase[c];
        std::copy(o.centres.begin(), o.centres.end(), mesh.points.begin() + base);
        Tri* dst = mesh.triangles.data() + triBase[c];
        for (const std::array<u64, 3>& t : o.tris)
        {
          Tri tri;
          for (int k = 0; k < 3; ++k)
          {
            if (t[k] & kCentre)
            {
              tri[k] = static_cast<std::int32_t>(base + (t[k] & ~kCentre));
            }
            else
            {
              auto it = std::lower_bound(all.begin(), all.end(), t[k],
                [](const EdgeVertex& x, u64 key) { return x.key < key; });
              tri[k] = static_cast<std::int32_t>(it - all.begin());
            }
          }
          *dst++ = tri;
        }
      },
      threads, 1);
    return mesh;
  }
};

void validate(
  const std::vector<Vec3>& points, const std::vector<Vec3>& normals, const PoissonOptions& o)
{
  if (points.size() < 10)
  {
    throw Error("reconstructScreenedPoisson: at least 10 points are needed, got " +
      std::to_string(points.size()));
  }
  if (normals.size() != points.size())
  {
    throw Error("reconstructScreenedPoisson: " + std::to_string(normals.size()) +
      " normals for " + std::to_string(points.size()) + " points");
  }
  if (!allFinite(points))
  {
    throw Error("reconstructScreenedPoisson: points contain NaN or Inf coordinates");
  }
  if (!allFinite(normals))
  {
    throw Error("reconstructScreenedPoisson: normals contain NaN or Inf (repair them with "
                "um::orientNormals)");
  }
  if (o.depth < 1 || o.depth > 12)
  {
    throw Error("reconstructScreenedPoisson: depth must be in 1..12, got " +
      std::to_string(o.depth));
  }
  if (!(o.samplesPerNode > 0) || !std::isfinite(o.samplesPerNode))
  {
    throw Error("reconstructScreenedPoisson: samplesPerNode must be > 0");
  }
  if (!(o.pointWeight >= 0) || !std::isfinite(o.pointWeight))
  {
    throw Error("reconstructScreenedPoisson: pointWeight must be >= 0");
  }
  if (!(o.scale >= 1.0) || !std::isfinite(o.scale))
  {
    throw Error("reconstructScreenedPoisson: scale must be >= 1");
  }
  if (o.fullDepth < 0 || o.fullDepth > 8)
  {
    throw Error("reconstructScreenedPoisson: fullDepth must be in 0..8");
  }
  if (o.cgIterations < 1 || !(o.cgTolerance > 0))
  {
    throw Error("reconstructScreenedPoisson: cgIterations must be >= 1, cgTolerance > 0");
  }
}
} // namespace

namespace
{
PoissonResult reconstruct(
  const std::vector<Vec3>& points, const std::vector<Vec3>& normals, const PoissonOptions& options)
{
  validate(points, normals, options);
  reportProgress(options.progress, 0.0);
  const bool verbose = std::getenv("UM_POISSON_VERBOSE") != nullptr;
  auto tick = std::chrono::steady_clock::now();
  auto stage = [&](const char* name) {
    if (verbose)
    {
      const auto now = std::chrono::steady_clock::now();
      long rss = 0, hwm = 0;
      if (FILE* st = std::fopen("/proc/self/status", "r"))
      {
        char line[256];
        while (std::fgets(line, sizeof line, st))
        {
          std::sscanf(line, "VmRSS: %ld", &rss);
          std::sscanf(line, "VmHWM: %ld", &hwm);
        }
        std::fclose(st);
      }
      std::fprintf(stderr, "[poisson] %-12s %.3f s  RSS %.1f MB  peak %.1f MB\n", name,
        std::chrono::duration<double>(now - tick).count(), rss / 1024.0, hwm / 1024.0);
      tick = now;
    }
  };
  Reconstructor R(options);
  R.D = options.depth;
  R.L0 = std::min(options.fullDepth, options.depth);
  R.threads = resolveThreads(options.threads);
  R.normalise(points, normals);
  R.sampleDepths();
  stage("depths");
  R.buildOctree();
  stage("octree");
  R.buildRhs();
  // No malloc_trim between stages: the solve and the extraction reuse the pages the earlier
  // stages freed; trimming handed them back, so they faulted in again (about 0.3 s at depth 10
  // on ahn3_02533, where first touches are expensive), and the peak is the same or lower
  // without it (the finest solve dominates). Freed pages are returned once, at the end.
  stage("rhs");
  R.solve();
  stage("solve");
  R.computeIso();
  for (Level& L : R.lv)
  {
    release(L.active);
    release(L.combo);
  }
  stage("iso");
  reportProgress(options.progress, 0.75);
  PoissonResult result;
  result.mesh = R.extract();
  stage("extract");
  result.isoValue = R.iso;
  result.maxDepthUsed = *std::max_element(R.sdepth.begin(), R.sdepth.end());
  reportProgress(options.progress, 0.9);
  // per-vertex arrays, computed in unit-cube coordinates
  const std::size_t nv = result.mesh.points.size();
  {
    const KdTree tree(R.P);
    const double radius = R.lv[R.D].h;
    result.sampleDistance.resize(nv);
    result.sampleDensity.resize(nv);
    if (options.outputNormals)
    {
      result.normals.resize(nv);
    }
    parallelChunks(
      nv, 2048,
      [&](std::size_t, std::size_t b, std::size_t e) {
        std::vector<std::uint32_t> idx;
        std::vector<double> d2;
        std::vector<std::pair<std::uint32_t, double>> within;
        for (std::size_t i = b; i < e; ++i)
        {
          const Vec3& p = result.mesh.points[i];
          tree.knn(p, 1, idx, d2);
          result.sampleDistance[i] =
            static_cast<float>((d2.empty() ? 0.0 : std::sqrt(d2[0])) * R.worldScale);
          tree.radius(p, radius, within, false);
          result.sampleDensity[i] = static_cast<float>(within.size());
          if (options.outputNormals)
          {
            // central differences over one leaf cell each way: smoother than the gradient of
            // the single trilinear cell the vertex lies on
            const double hl = R.lv[R.leafAt(p).first].h;
            Vec3 g;
            for (int a = 0; a < 3; ++a)
            {
              Vec3 q0 = p, q1 = p;
              q0[a] = std::max(0.0, p[a] - hl);
              q1[a] = std::min(1.0, p[a] + hl);
              g[a] = (R.evaluate(q1, nullptr) - R.evaluate(q0, nullptr)) / (q1[a] - q0[a]);
            }
            const double len = g.norm();
            result.normals[i] = len > 0 ? Vec3(g / len) : Vec3(0, 0, 1);
          }
        }
      },
      R.threads);
  }
  stage("per-vertex");
  for (Vec3& p : result.mesh.points)
  {
    p = (p - Vec3::Constant(0.5)) * R.worldScale + R.centre;
  }
  reportProgress(options.progress, 1.0);
  return result;
}
} // namespace

PoissonResult reconstructScreenedPoisson(
  const std::vector<Vec3>& points, const std::vector<Vec3>& normals, const PoissonOptions& options)
{
  PoissonResult result = reconstruct(points, normals, options);
  // the reconstruction's buffers are freed now: give their pages back to the system (glibc
  // keeps them otherwise, and the host application, ParaView, lives on)
  releaseMemory();
  return result;
}

void trimBySampleDistance(PoissonResult& result, double maxDistance, TrimRule rule)
{
  TriangleMesh& m = result.mesh;
  const std::size_t nv = m.points.size();
  if (result.sampleDistance.size() != nv)
  {
    throw Error("trimBySampleDistance: sampleDistance has " +
      std::to_string(result.sampleDistance.size()) + " values for " + std::to_string(nv) +
      " vertices");
  }
  std::vector<char> far(nv);
  for (std::size_t i = 0; i < nv; ++i)
  {
    far[i] = !(result.sampleDistance[i] <= maxDistance);
  }
  std::vector<Tri> kept;
  kept.reserve(m.triangles.size());
  for (const Tri& t : m.triangles)
  {
    const int nfar = far[t[0]] + far[t[1]] + far[t[2]];
    const bool remove = rule == TrimRule::AnyVertexFar ? nfar > 0 : nfar == 3;
    if (!remove)
    {
      kept.push_back(t);
    }
  }
  std::vector<std::int32_t> remap(nv, -1);
  std::int32_t next = 0;
  for (Tri& t : kept)
  {
    for (std::int32_t& v : t)
    {
      if (remap[v] < 0)
      {
        remap[v] = next++;
      }
    }
  }
  // keep the original vertex order among the survivors
  std::vector<std::int32_t> order(nv, -1);
  next = 0;
  for (std::size_t i = 0; i < nv; ++i)
  {
    if (remap[i] >= 0)
    {
      order[i] = next++;
    }
  }
  for (Tri& t : kept)
  {
    for (std::int32_t& v : t)
    {
      v = order[v];
    }
  }
  auto compact = [&](auto& arr) {
    if (arr.size() != nv)
    {
      return;
    }
    std::size_t w = 0;
    for (std::size_t i = 0; i < nv; ++i)
    {
      if (order[i] >= 0)
      {
        arr[w++] = arr[i];
      }
    }
    arr.resize(w);
  };
  compact(m.points);
  compact(result.normals);
  compact(result.sampleDistance);
  compact(result.sampleDensity);
  m.triangles.swap(kept);
}
} // namespace um
