// Iso-surface extraction of the screened Poisson reconstruction: marching squares on every
// leaf face (on its finest subdivision), canonical edge vertices, per-leaf loops triangulated.
// See umScreenedPoisson.h for why the result is watertight and manifold.
#include "umPoissonInternal.h"

#include <algorithm>
#include <array>

namespace um
{
namespace detail
{
namespace poisson
{
namespace
{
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
constexpr u64 kCentre = u64(1) << 63;

/// The extraction's read-only view of the reconstruction.
class Extractor
{
public:
  explicit Extractor(const Reconstructor& r)
    : lv(r.lv.data())
    , D(r.D)
    , L0(r.L0)
    , threads(r.threads)
    , iso(r.iso)
  {
  }

  /// Extracts the iso-surface (unit-cube coordinates).
  TriangleMesh run() const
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
      [&](std::size_t ch, std::size_t b, std::size_t e)
      {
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
      [&](std::size_t c)
      {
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

private:
  const Level* lv;
  int D, L0, threads;
  double iso;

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
  void faceSegments(
    int m, int a, const I3& F, std::vector<Seg>& segs, std::vector<EdgeVertex>& verts) const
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
        case 0:
          axis = u;
          lo = 0;
          break;
        case 1:
          axis = v;
          lo = 1;
          break;
        case 2:
          axis = u;
          lo = 3;
          break;
        default:
          axis = v;
          lo = 0;
          break;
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
    auto findFrom = [&](u64 k) -> std::ptrdiff_t
    {
      auto it = std::lower_bound(
        segs.begin(), segs.end(), k, [](const Seg& s, u64 key) { return s.a < key; });
      if (it == segs.end() || it->a != k)
      {
        return -1;
      }
      return it - segs.begin();
    };
    auto posOf = [&](u64 k) -> Vec3
    {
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
};
} // namespace

TriangleMesh Reconstructor::extract() const
{
  return Extractor(*this).run();
}
} // namespace poisson
} // namespace detail
} // namespace um
