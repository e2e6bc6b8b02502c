// The final fitting pass of a decimated mesh. See umDecimateFit.h.
#include "umDecimateFit.h"

#include "umMeshNormals.h"
#include "umParallel.h"
#include "umTriangleBVH.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace um
{
namespace
{
// One sample's answer of a round.
struct SampleHit
{
  std::int32_t tri = -1;
  float b[3] = { 0, 0, 0 };
  float u[3] = { 0, 0, 0 }; // unit direction from the closest point to the sample
  float dist = 0;
};

// Barycentrics of q (a point of triangle abc) clamped to the triangle; a degenerate triangle
// gives (1,0,0).
Eigen::Vector3d barycentric(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c)
{
  const Vec3 e0 = b - a, e1 = c - a, r = q - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1);
  const double d20 = r.dot(e0), d21 = r.dot(e1);
  const double den = d00 * d11 - d01 * d01;
  if (!(den > 1e-300))
  {
    return { 1, 0, 0 };
  }
  double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  v = std::max(0.0, v);
  w = std::max(0.0, w);
  double s = v + w;
  if (s > 1)
  {
    v /= s;
    w /= s;
    s = 1;
  }
  return { 1 - s, v, w };
}

// Vertex -> items CSR (items in order) from the vertices each item touches.
template <std::size_t K>
void vertexCsr(std::size_t nv, const std::vector<std::array<std::int32_t, K>>& items,
  std::vector<std::int32_t>& start, std::vector<std::int32_t>& list)
{
  start.assign(nv + 1, 0);
  list.resize(K * items.size());
  for (const auto& t : items)
  {
    for (std::size_t k = 0; k < K; ++k)
    {
      ++start[t[k] + 1];
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    start[v + 1] += start[v];
  }
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < items.size(); ++i)
  {
    for (std::size_t k = 0; k < K; ++k)
    {
      list[fill[items[i][k]]++] = static_cast<std::int32_t>(i);
    }
  }
}

// Items -> the entries that chose them (CSR, entries in order); choice < 0: none.
template <typename Choice>
void itemCsr(std::size_t nItems, std::size_t n, Choice&& choice, std::vector<std::int32_t>& start,
  std::vector<std::int32_t>& list)
{
  start.assign(nItems + 1, 0);
  list.resize(n);
  for (std::size_t s = 0; s < n; ++s)
  {
    const std::int32_t c = choice(s);
    if (c >= 0)
    {
      ++start[c + 1];
    }
  }
  for (std::size_t f = 0; f < nItems; ++f)
  {
    start[f + 1] += start[f];
  }
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t s = 0; s < n; ++s)
  {
    const std::int32_t c = choice(s);
    if (c >= 0)
    {
      list[fill[c]++] = static_cast<std::int32_t>(s);
    }
  }
}

double quality(const Vec3& a, const Vec3& b, const Vec3& c)
{
  const double l = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return l > 0 ? 2 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / l : 0;
}
} // namespace

FitResult fitToPoints(TriangleMesh& mesh, const std::vector<Vec3>& samples,
  const std::vector<std::int32_t>& sampleIds, const std::vector<std::uint8_t>& fixed,
  const FitOptions& opt)
{
  return fitToPoints(mesh, samples, sampleIds, fixed, opt, FitExtras());
}

FitResult fitToPoints(TriangleMesh& mesh, const std::vector<Vec3>& samples,
  const std::vector<std::int32_t>& sampleIds, const std::vector<std::uint8_t>& fixed,
  const FitOptions& opt, const FitExtras& ex)
{
  FitResult res;
  const std::size_t nv = mesh.points.size(), nf = mesh.triangles.size();
  if (!fixed.empty() && fixed.size() != nv)
  {
    throw Error("fitToPoints: fixed has " + std::to_string(fixed.size()) + " entries for " +
      std::to_string(nv) + " points");
  }
  const std::size_t ns = sampleIds.empty() ? samples.size() : sampleIds.size();
  for (const std::int32_t id : sampleIds)
  {
    if (id < 0 || static_cast<std::size_t>(id) >= samples.size())
    {
      throw Error("fitToPoints: sample index out of range");
    }
  }
  if (!ex.sampleWeights.empty() && ex.sampleWeights.size() != ns)
  {
    throw Error("fitToPoints: sampleWeights has " + std::to_string(ex.sampleWeights.size()) +
      " entries for " + std::to_string(ns) + " samples");
  }
  if (!ex.sampleNormals.empty() && ex.sampleNormals.size() != ns)
  {
    throw Error("fitToPoints: sampleNormals has " + std::to_string(ex.sampleNormals.size()) +
      " entries for " + std::to_string(ns) + " samples");
  }
  if (opt.iterations <= 0 || nf == 0 || ns == 0)
  {
    return res;
  }
  const bool normals = opt.normalWeight > 0 && !ex.sampleNormals.empty();
  std::vector<Vec3> target(normals ? nf : 0);
  const auto sample = [&](std::size_t s) -> const Vec3&
  { return sampleIds.empty() ? samples[s] : samples[sampleIds[s]]; };
  const int threads = opt.threads;
  const double cosMax = std::cos(std::min(180.0, std::max(0.0, opt.maxTurnDeg)) * M_PI / 180.0);

  // Faces by vertex (CSR, in face order).
  std::vector<std::int32_t> vfStart, vf;
  vertexCsr(nv, mesh.triangles, vfStart, vf);
  const auto faceNormal = [&](const std::vector<Vec3>& P, std::size_t f)
  { return areaNormal(P, mesh.triangles[f]); };
  // Unit normals before the fit (zero for a face of no area: no turn check).
  std::vector<Vec3> n0(nf);
  parallelFor(
    nf,
    [&](std::size_t f)
    {
      const Vec3 n = faceNormal(mesh.points, f);
      const double l = n.norm();
      n0[f] = l > 0 ? Vec3(n / l) : Vec3::Zero();
    },
    threads, 4096);

  std::vector<SampleHit> hits(ns);
  std::vector<std::int32_t> sfStart, sf;
  std::vector<Vec3> d(nv), next(nv);
  std::vector<double> q0(nf);
  std::vector<std::uint8_t> bad(nf);
  const std::size_t grain = 4096;
  for (int round = 0; round < opt.iterations; ++round)
  {
    const TriangleBVH bvh(mesh, 4, threads);
    parallelFor(
      ns,
      [&](std::size_t s)
      {
        const Vec3& p = sample(s);
        const TriangleBVH::Hit h = bvh.closestWithHint(p, hits[s].tri);
        SampleHit& x = hits[s];
        x.tri = h.triangle;
        if (h.triangle < 0)
        {
          return;
        }
        const Tri& t = mesh.triangles[h.triangle];
        const Eigen::Vector3d b =
          barycentric(h.point, mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
        Vec3 u = p - h.point;
        const double dist = u.norm();
        if (dist > 0)
        {
          u /= dist;
        }
        else
        {
          u = n0[h.triangle];
        }
        for (int k = 0; k < 3; ++k)
        {
          x.b[k] = static_cast<float>(b[k]);
          x.u[k] = static_cast<float>(u[k]);
        }
        x.dist = static_cast<float>(dist);
      },
      threads, grain);
    const double sum2 = parallelReduce(
      ns, grain, 0.0,
      [&](std::size_t b, std::size_t e)
      {
        double a = 0;
        for (std::size_t s = b; s < e; ++s)
        {
          a += double(hits[s].dist) * hits[s].dist;
        }
        return a;
      },
      [](double a, double b) { return a + b; }, threads);
    if (round == 0)
    {
      res.meanSquaredBefore = sum2 / double(ns);
    }
    res.meanSquaredLastRound = sum2 / double(ns);
    // Samples by face (counting sort, in sample order).
    itemCsr(
      nf, ns, [&](std::size_t i) { return hits[i].tri; }, sfStart, sf);
    if (normals)
    {
      parallelFor(
        nf,
        [&](std::size_t f)
        {
          Vec3 n = Vec3::Zero();
          for (std::int32_t j = sfStart[f]; j < sfStart[f + 1]; ++j)
          {
            n += ex.sampleNormals[sf[j]];
          }
          const double l = n.norm();
          target[f] = l > 0 ? Vec3(n / l) : Vec3::Zero();
        },
        threads, 4096);
    }
    // The Jacobi moves.
    parallelFor(
      nv,
      [&](std::size_t v)
      {
        d[v] = Vec3::Zero();
        if ((!fixed.empty() && fixed[v]) || vfStart[v] == vfStart[v + 1])
        {
          return;
        }
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Vec3 g = Vec3::Zero();
        double W = 0, edge = 0;
        int edges = 0;
        for (std::int32_t i = vfStart[v]; i < vfStart[v + 1]; ++i)
        {
          const std::int32_t f = vf[i];
          const Tri& t = mesh.triangles[f];
          const int k = t[0] == std::int32_t(v) ? 0 : t[1] == std::int32_t(v) ? 1 : 2;
          edge += (mesh.points[t[(k + 1) % 3]] - mesh.points[v]).norm();
          ++edges;
          double wf = 0;
          for (std::int32_t j = sfStart[f]; j < sfStart[f + 1]; ++j)
          {
            const SampleHit& x = hits[sf[j]];
            const double w =
              ex.sampleWeights.empty() ? x.b[k] : double(x.b[k]) * ex.sampleWeights[sf[j]];
            if (w <= 0)
            {
              continue;
            }
            const Vec3 u(x.u[0], x.u[1], x.u[2]);
            A.noalias() += w * (u * u.transpose());
            g += (w * x.dist) * u;
            W += w;
            wf += w;
          }
          if (normals && wf > 0 && !target[f].isZero(0))
          {
            // Toward the plane through the face's centroid with the samples' mean normal.
            const Vec3& mf = target[f];
            const Vec3 c =
              (mesh.points[t[0]] + mesh.points[t[1]] + mesh.points[t[2]]) / 3.0 - mesh.points[v];
            A.noalias() += (opt.normalWeight * wf) * (mf * mf.transpose());
            g += (opt.normalWeight * wf * mf.dot(c)) * mf;
          }
        }
        if (W <= 0)
        {
          return;
        }
        A.diagonal().array() += opt.pull * W;
        Vec3 m = A.ldlt().solve(g);
        const double cap = opt.stepCap * edge / edges;
        const double l = m.norm();
        if (!std::isfinite(l))
        {
          return;
        }
        if (l > cap)
        {
          m *= cap / l;
        }
        d[v] = m;
      },
      threads, 1024);
    // Refuse the moves that flip or degenerate a face, until none does.
    parallelFor(
      nf,
      [&](std::size_t f)
      {
        const Tri& t = mesh.triangles[f];
        q0[f] = quality(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]]);
      },
      threads, 4096);
    for (;;)
    {
      parallelFor(
        nv, [&](std::size_t v) { next[v] = mesh.points[v] + d[v]; }, threads, 4096);
      parallelFor(
        nf,
        [&](std::size_t f)
        {
          const Tri& t = mesh.triangles[f];
          bad[f] = 0;
          if (d[t[0]].isZero(0) && d[t[1]].isZero(0) && d[t[2]].isZero(0))
          {
            return;
          }
          const Vec3 n = faceNormal(next, f);
          const double l = n.norm();
          const double q = quality(next[t[0]], next[t[1]], next[t[2]]);
          if (!(l > 0) || q < std::min(opt.minQuality, q0[f]) ||
            (!n0[f].isZero(0) && n.dot(n0[f]) < cosMax * l))
          {
            bad[f] = 1;
          }
        },
        threads, 4096);
      const std::size_t refused = parallelReduce(
        nv, grain, std::size_t(0),
        [&](std::size_t b, std::size_t e)
        {
          std::size_t c = 0;
          for (std::size_t v = b; v < e; ++v)
          {
            if (d[v].isZero(0))
            {
              continue;
            }
            for (std::int32_t i = vfStart[v]; i < vfStart[v + 1]; ++i)
            {
              if (bad[vf[i]])
              {
                d[v] = Vec3::Zero();
                ++c;
                break;
              }
            }
          }
          return c;
        },
        [](std::size_t a, std::size_t b) { return a + b; }, threads);
      res.refused += refused;
      if (refused == 0)
      {
        break;
      }
    }
    res.moved = 0;
    for (std::size_t v = 0; v < nv; ++v)
    {
      if (!d[v].isZero(0))
      {
        mesh.points[v] = next[v];
        ++res.moved;
      }
    }
  }
  return res;
}
} // namespace um
