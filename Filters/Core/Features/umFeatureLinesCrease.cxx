// Step 1 of the feature lines (umFeatureLines.h): the crease angle and direction at scale of
// every masked vertex, from a distance-limited walk over the mesh. This is where the time goes
// (~ (r/h)^2 faces per vertex), so the walk keeps its visit marks in per-worker scratch.
#include "umFeatureLinesInternal.h"

#include "umParallel.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>

namespace um::detail::featurelines
{
VertexFaces buildVertexFaces(std::size_t nv, const std::vector<Tri>& tris)
{
  VertexFaces vf;
  vf.offset.assign(nv + 1, 0);
  for (const Tri& t : tris)
  {
    if (!degenerate(t))
    {
      for (std::int32_t v : t)
      {
        ++vf.offset[v + 1];
      }
    }
  }
  for (std::size_t i = 1; i <= nv; ++i)
  {
    vf.offset[i] += vf.offset[i - 1];
  }
  vf.faces.resize(static_cast<std::size_t>(vf.offset[nv]));
  std::vector<std::int64_t> fill(vf.offset.begin(), vf.offset.end() - 1);
  for (std::size_t f = 0; f < tris.size(); ++f)
  {
    if (!degenerate(tris[f]))
    {
      for (std::int32_t v : tris[f])
      {
        vf.faces[static_cast<std::size_t>(fill[v]++)] = static_cast<std::int32_t>(f);
      }
    }
  }
  return vf;
}

/// Visit marks of one worker for the breadth-first walks of step 1; reused from a pool so that
/// the memory is (number of concurrent workers) x (V + F), not per chunk.
struct WalkScratch
{
  std::vector<std::uint32_t> vertexMark, faceMark;
  std::uint32_t stamp = 0;
  std::vector<std::int32_t> queue, faces;
  void next()
  {
    if (++stamp == 0)
    {
      std::fill(vertexMark.begin(), vertexMark.end(), 0);
      std::fill(faceMark.begin(), faceMark.end(), 0);
      stamp = 1;
    }
  }
};

class ScratchPool
{
public:
  ScratchPool(std::size_t nv, std::size_t nf)
    : Nv(nv)
    , Nf(nf)
  {
  }
  std::unique_ptr<WalkScratch> take()
  {
    std::lock_guard<std::mutex> lock(Mutex);
    if (!Free.empty())
    {
      std::unique_ptr<WalkScratch> s = std::move(Free.back());
      Free.pop_back();
      return s;
    }
    auto s = std::make_unique<WalkScratch>();
    s->vertexMark.assign(Nv, 0);
    s->faceMark.assign(Nf, 0);
    return s;
  }
  void give(std::unique_ptr<WalkScratch> s)
  {
    std::lock_guard<std::mutex> lock(Mutex);
    Free.push_back(std::move(s));
  }

private:
  std::size_t Nv, Nf;
  std::mutex Mutex;
  std::vector<std::unique_ptr<WalkScratch>> Free;
};

struct CreaseTensor
{
  float angle = 0;                  ///< degrees
  std::array<float, 3> direction{}; ///< eigenvector of the smallest eigenvalue
  bool cornerLike = false;
};

/// Step 1 for vertex v: the faces reached within distance r; their normal tensor gives the
/// crease direction t, the angle is the one between the mean normals of the two sides of the
/// plane through v spanned by t and the mean normal (faces within deadBand of it left out).
CreaseTensor creaseAt(std::int32_t v, double r, double deadBand, const std::vector<Vec3>& pts,
  const std::vector<Tri>& tris, const VertexFaces& vf, const std::vector<Vec3>& faceNormalArea,
  WalkScratch& s)
{
  s.next();
  const Vec3& pv = pts[v];
  const double r2 = r * r;
  Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
  Vec3 meanNormal = Vec3::Zero();
  double area = 0;
  s.queue.clear();
  s.faces.clear();
  s.queue.push_back(v);
  s.vertexMark[v] = s.stamp;
  for (std::size_t q = 0; q < s.queue.size(); ++q)
  {
    const std::int32_t u = s.queue[q];
    for (const std::int32_t* f = vf.begin(u); f != vf.end(u); ++f)
    {
      if (s.faceMark[*f] == s.stamp)
      {
        continue;
      }
      s.faceMark[*f] = s.stamp;
      const Vec3& na = faceNormalArea[*f]; // normal times area
      const double a = na.norm();
      if (a > 0)
      {
        T.noalias() += na * na.transpose() / a;
        meanNormal += na;
        area += a;
        s.faces.push_back(*f);
      }
      for (std::int32_t w : tris[*f])
      {
        if (s.vertexMark[w] != s.stamp && (pts[w] - pv).squaredNorm() <= r2)
        {
          s.vertexMark[w] = s.stamp;
          s.queue.push_back(w);
        }
      }
    }
  }
  CreaseTensor c;
  if (!(area > 0))
  {
    return c;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(T / area);
  const Eigen::Vector3d mu = es.eigenvalues().cwiseMax(0.0); // ascending
  if (!(mu[2] > 0))
  {
    return c;
  }
  const Vec3 t = es.eigenvectors().col(0);
  c.direction = { float(t[0]), float(t[1]), float(t[2]) };
  c.cornerLike = mu[0] > 0.25 * mu[1] && mu[0] > 0.03 * mu[2];
  // Split across the crease: the side normal is perpendicular to t and to the mean normal (or,
  // where the mean normal vanishes or is along t, the eigenvector of mu1).
  Vec3 across = t.cross(meanNormal);
  if (!(across.squaredNorm() > 1e-12 * meanNormal.squaredNorm()) || !(meanNormal.squaredNorm() > 0))
  {
    across = t.cross(Vec3(es.eigenvectors().col(2)));
  }
  across.normalize();
  Vec3 side[2] = { Vec3::Zero(), Vec3::Zero() };
  for (std::int32_t f : s.faces)
  {
    const Tri& tri = tris[f];
    const double d = ((pts[tri[0]] + pts[tri[1]] + pts[tri[2]]) / 3.0 - pv).dot(across);
    if (std::abs(d) > deadBand)
    {
      side[d > 0 ? 1 : 0] += faceNormalArea[f];
    }
  }
  const double n0 = side[0].norm(), n1 = side[1].norm();
  if (n0 > 0 && n1 > 0)
  {
    const double cosine = std::clamp(side[0].dot(side[1]) / (n0 * n1), -1.0, 1.0);
    c.angle = static_cast<float>(std::acos(cosine) / kDeg);
  }
  return c;
}

CreaseField computeCreaseField(const std::vector<Vec3>& points, const std::vector<Tri>& triangles,
  const VertexFaces& vf, const std::vector<Vec3>& normalArea,
  const std::vector<std::uint8_t>& featureMask, const FeatureLineOptions& options, double h,
  FeatureLineResult& result)
{
  CreaseField field;
  const std::size_t nv = points.size(), nf = triangles.size();
  const int threads = options.threads;
  std::vector<std::uint8_t>& grown = field.grown;
  // Step 1: crease angle and direction at scale, for the masked vertices.
  // The mask grown by maskDilation rings: the detector's bands have gaps of a vertex or two.
  if (!featureMask.empty())
  {
    grown.resize(nv);
    for (std::size_t v = 0; v < nv; ++v)
    {
      grown[v] = featureMask[v] != 0 ? 1 : 0;
    }
    for (int ring = 0; ring < options.maskDilation; ++ring)
    {
      std::vector<std::uint8_t> next(grown);
      parallelFor(
        nv,
        [&](std::size_t v)
        {
          if (grown[v])
          {
            return;
          }
          for (const std::int32_t* f = vf.begin(std::int32_t(v)); f != vf.end(std::int32_t(v)); ++f)
          {
            for (std::int32_t w : triangles[*f])
            {
              if (grown[w])
              {
                next[v] = 1;
                return;
              }
            }
          }
        },
        threads);
      grown.swap(next);
    }
  }
  auto masked = [&](std::size_t v) { return field.masked(v); };
  std::vector<std::int32_t>& todo = field.todo;
  packIndices(nv, 8192, masked, todo, threads);
  std::vector<std::array<float, 3>>& direction = field.direction;
  direction.assign(nv, std::array<float, 3>{ 0.f, 0.f, 0.f });
  std::vector<std::uint8_t>& cornerLike = field.cornerLike;
  cornerLike.assign(nv, 0);
  {
    ScratchPool pool(nv, nf);
    const double r = options.creaseScale * h;
    const double deadBand = 0.25 * h;
    const std::size_t grain = 256;
    const std::size_t chunks = chunkCount(todo.size(), grain);
    std::atomic<std::size_t> done{ 0 };
    std::atomic<bool> stop{ false };
    parallelChunks(
      todo.size(), grain,
      [&](std::size_t, std::size_t b, std::size_t e)
      {
        if (stop.load())
        {
          return;
        }
        std::unique_ptr<WalkScratch> s = pool.take();
        for (std::size_t i = b; i < e; ++i)
        {
          const std::int32_t v = todo[i];
          const CreaseTensor c = creaseAt(v, r, deadBand, points, triangles, vf, normalArea, *s);
          result.creaseAngle[v] = c.angle;
          direction[v] = c.direction;
          cornerLike[v] = c.cornerLike ? 1 : 0;
        }
        pool.give(std::move(s));
        const std::size_t d = ++done;
        if (options.progress && !options.progress(0.1 + 0.7 * double(d) / double(chunks)))
        {
          stop.store(true);
        }
      },
      threads);
    if (stop.load())
    {
      throw Aborted();
    }
  }
  return field;
}
} // namespace um::detail::featurelines
