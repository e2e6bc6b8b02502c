// The final fitting pass of a decimated mesh. See umDecimateFit.h.
#include "umDecimateFit.h"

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
  if (opt.iterations <= 0 || nf == 0 || ns == 0)
  {
    return res;
  }
  const auto sample = [&](std::size_t s) -> const Vec3&
  { return sampleIds.empty() ? samples[s] : samples[sampleIds[s]]; };
  const int threads = opt.threads;
  const double cosMax = std::cos(std::min(180.0, std::max(0.0, opt.maxTurnDeg)) * M_PI / 180.0);

  // Faces by vertex (CSR, in face order).
  std::vector<std::int32_t> vfStart(nv + 1, 0), vf(3 * nf);
  for (const Tri& t : mesh.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ++vfStart[t[k] + 1];
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    vfStart[v + 1] += vfStart[v];
  }
  {
    std::vector<std::int32_t> fill(vfStart.begin(), vfStart.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
    {
      for (int k = 0; k < 3; ++k)
      {
        vf[fill[mesh.triangles[f][k]]++] = static_cast<std::int32_t>(f);
      }
    }
  }
  const auto faceNormal = [&](const std::vector<Vec3>& P, std::size_t f) -> Vec3
  {
    const Tri& t = mesh.triangles[f];
    return (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);
  };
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
  std::vector<std::int32_t> sfStart(nf + 1), sf(ns);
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
    std::fill(sfStart.begin(), sfStart.end(), 0);
    for (const SampleHit& x : hits)
    {
      if (x.tri >= 0)
      {
        ++sfStart[x.tri + 1];
      }
    }
    for (std::size_t f = 0; f < nf; ++f)
    {
      sfStart[f + 1] += sfStart[f];
    }
    {
      std::vector<std::int32_t> fill(sfStart.begin(), sfStart.end() - 1);
      for (std::size_t s = 0; s < ns; ++s)
      {
        if (hits[s].tri >= 0)
        {
          sf[fill[hits[s].tri]++] = static_cast<std::int32_t>(s);
        }
      }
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
          for (std::int32_t j = sfStart[f]; j < sfStart[f + 1]; ++j)
          {
            const SampleHit& x = hits[sf[j]];
            const double w = x.b[k];
            if (w <= 0)
            {
              continue;
            }
            const Vec3 u(x.u[0], x.u[1], x.u[2]);
            A.noalias() += w * (u * u.transpose());
            g += (w * x.dist) * u;
            W += w;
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
