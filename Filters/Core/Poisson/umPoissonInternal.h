// The state of one screened Poisson reconstruction (um::reconstructScreenedPoisson) and the
// small hot helpers its steps share. Internal to um_poisson.
//
// Data layout (level d = depth d of the octree over the unit cube, all arrays linear):
//   lv[d].cells   Morton keys of the cells of depth d, sorted; refined[i]: cell i has children
//   lv[d].nodes   Morton keys of the cells' corners: the active nodes (the unknowns of level d)
//                 first, then the hanging ones (their value is the coarser level's function)
//   lv[d].nbr     27 neighbours per active node, built only while the level is solved
//   lv[d].x, b    nodal values of the implicit function, right-hand side
//   splats[d]     sparse (node, vector) splats of the samples whose depth is d
//
// Steps, in the order the driver (umScreenedPoisson.cxx) runs them:
//   umPoissonOctree.cxx    normalise, sampleDepths, buildOctree (cells, nodes, neighbour tables)
//   umPoissonStencils.cxx  the finite-element stencils of a level, buildRhs, screening
//   umPoissonSolve.cxx     solve (cascadic CG), prolong, evaluate, computeIso
//   umPoissonExtract.cxx   extract (marching squares on leaf faces, loops, triangles)
// Invariants they rely on: refinement is nested (a cell's children exist together), a hanging
// node takes the coarser level's value, an edge crossing has one canonical vertex.
#pragma once

#include "umPoissonIndex.h"
#include "umScreenedPoisson.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

namespace um
{
namespace detail
{
namespace poisson
{
/// Releases a vector's storage (`v = {}` would only clear it and keep the capacity).
template <class V>
inline void release(V& v)
{
  V().swap(v);
}

/// UM_POISSON_VERBOSE set: stages, level sizes and memory are printed to stderr.
inline bool verbose()
{
  return std::getenv("UM_POISSON_VERBOSE") != nullptr;
}

/// Resident and peak resident size of the process in MB (verbose diagnostics; 0 if unknown).
struct ProcessMemory
{
  double rssMB = 0, peakMB = 0;
};
ProcessMemory processMemory();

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

inline int boundaryCase(int c, int res)
{
  return c == 0 ? 0 : (c == res ? 2 : 1);
}

/// Laplacian (27 per combo) and gradient-mass (27 x 3 per combo) stencils of one level: exact
/// integrals of products of trilinear hat functions, combo = boundary case per axis (3^3).
struct Stencils
{
  std::vector<double> L; // [combo][27]
  std::vector<Vec3> G;   // [combo][27]: integral of grad(B_i) B_j
  explicit Stencils(double h);
};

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

/// Indices of the 27 nodes around node i (at c) of L, in offsetIndex order, -1 when absent:
/// the same as L.findNode, row[13] = i.
inline void neighbours27(const Level& L, std::size_t i, const I3& c, std::int32_t* row)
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
  /// per level: (node, area * normal * trilinear weight) of the samples of that depth, sorted
  /// by node; from buildRhs until the solve has used them
  std::vector<std::vector<std::pair<std::int32_t, Vec3>>> splats;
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

  // umPoissonOctree.cxx
  /// Maps the samples into the unit cube (recentred, scaled by the bounding cube * scale).
  void normalise(const std::vector<Vec3>& points, const std::vector<Vec3>& normals);
  /// Depth and area of each sample from a smoothed kNN density.
  void sampleDepths();
  /// Levels 0..D: cells, refinement, nodes.
  void buildOctree();
  /// Nodes of a level from its cells: active ones first, boundary cases.
  void buildNodes(Level& L);
  /// 27-neighbour tables of the active nodes (built per level when needed, then released).
  void buildNbr(Level& L);

  // umPoissonStencils.cxx
  /// Splats of every level and the part of each level's right-hand side that comes from the
  /// samples at that depth or deeper (the solve adds the shallower ones).
  void buildRhs();
  /// The samples inside the cells of L with their corner weights (the screening term).
  Screening screening(const Level& L) const;

  // umPoissonSolve.cxx
  /// Values of the nodes of level d from level d-1 (all of them, or only the hanging ones).
  void prolong(int d, bool ghostsOnly);
  /// Cascadic solve, level 0 to D.
  void solve();
  /// Leaf containing p (unit cube): level and cell.
  std::pair<int, I3> leafAt(const Vec3& p) const;
  /// The implicit function at p (unit cube), and its gradient in the leaf if grad.
  double evaluate(const Vec3& p, Vec3* grad) const;
  /// Iso-value; hanging nodes from the final coarse values; cube boundary forced outside.
  void computeIso();

  // umPoissonExtract.cxx
  /// The iso-surface, in unit-cube coordinates.
  TriangleMesh extract() const;
};
} // namespace poisson
} // namespace detail
} // namespace um
