#include "umCreaseAngle.h"

#include "umParallel.h"
#include "umPointTriangle.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace um
{
namespace
{
constexpr std::size_t kMaxNeighbourhood = 4096;
constexpr double kDegrees = 180.0 / 3.14159265358979323846;

/// Per-thread "visited" stamps over the faces: one array per worker thread, reused across
/// queries (an increasing epoch marks the current query), so a query costs its neighbourhood
/// only. The stamps never influence a result, only whether a face is tested twice.
struct Stamps
{
  std::vector<std::uint32_t> mark;
  std::uint32_t epoch = 0;
  std::vector<std::int32_t> queue;

  void begin(std::size_t faces)
  {
    if (mark.size() < faces)
    {
      mark.assign(faces, 0);
      epoch = 0;
    }
    if (++epoch == 0)
    {
      std::fill(mark.begin(), mark.end(), 0);
      epoch = 1;
    }
    queue.clear();
  }
};

Stamps& threadStamps()
{
  thread_local Stamps s;
  return s;
}

/// Whether the triangle comes within sqrt(r2) of p: a corner inside is enough, a bounding
/// sphere outside rules it out, only the rest needs the exact point-triangle distance.
bool withinRadius(const TriangleMesh& mesh, const Tri& t, const Vec3& p, double r2)
{
  const Vec3& a = mesh.points[static_cast<std::size_t>(t[0])];
  const Vec3& b = mesh.points[static_cast<std::size_t>(t[1])];
  const Vec3& c = mesh.points[static_cast<std::size_t>(t[2])];
  const double da = (a - p).squaredNorm(), db = (b - p).squaredNorm(), dc = (c - p).squaredNorm();
  if (da <= r2 || db <= r2 || dc <= r2)
  {
    return true;
  }
  const Vec3 centre = (a + b + c) / 3.0;
  const double reach = std::sqrt(std::max((a - centre).squaredNorm(),
                         std::max((b - centre).squaredNorm(), (c - centre).squaredNorm()))) +
    std::sqrt(r2);
  if ((centre - p).squaredNorm() > reach * reach)
  {
    return false;
  }
  return pointTriangleDistanceSquared(p, a, b, c) <= r2;
}

double angleBetween(const Vec3& a, const Vec3& b)
{
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kDegrees;
}
} // namespace

CreaseAngle creaseAngleAt(const TriangleMesh& mesh, const MeshTopology& topo, const Vec3& p,
  const std::vector<std::int32_t>& seeds, double radius, const Vec3* across)
{
  Stamps& st = threadStamps();
  st.begin(topo.faceArea.size());
  const double r2 = radius * radius;
  for (std::int32_t f : seeds)
  {
    if (f >= 0 && st.mark[static_cast<std::size_t>(f)] != st.epoch)
    {
      st.mark[static_cast<std::size_t>(f)] = st.epoch;
      st.queue.push_back(f);
    }
  }
  for (std::size_t q = 0; q < st.queue.size() && st.queue.size() < kMaxNeighbourhood; ++q)
  {
    const Tri& tri = mesh.triangles[static_cast<std::size_t>(st.queue[q])];
    for (int k = 0; k < 3; ++k)
    {
      const std::size_t v = static_cast<std::size_t>(tri[k]);
      for (std::uint32_t i = topo.vertexFaceOffset[v]; i < topo.vertexFaceOffset[v + 1]; ++i)
      {
        const std::int32_t g = topo.vertexFaces[i];
        std::uint32_t& m = st.mark[static_cast<std::size_t>(g)];
        if (m == st.epoch)
        {
          continue;
        }
        m = st.epoch;
        if (withinRadius(mesh, mesh.triangles[static_cast<std::size_t>(g)], p, r2))
        {
          st.queue.push_back(g);
        }
      }
    }
  }

  CreaseAngle out;
  if (across)
  {
    out.across = *across;
  }
  else
  {
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    Vec3 normal = Vec3::Zero();
    for (std::int32_t f : st.queue)
    {
      const Vec3& n = topo.faceNormal[static_cast<std::size_t>(f)];
      const double a = topo.faceArea[static_cast<std::size_t>(f)];
      m += a * n * n.transpose();
      normal += a * n;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(m);
    // The normals rotate about the crease direction (smallest eigenvalue); the split plane
    // holds it and the mean normal (not the largest eigenvector: for two equal planes the two
    // largest eigenvalues are equal and that vector could be one of the normals).
    const Vec3 crease = eig.eigenvectors().col(0);
    const Vec3 b = crease.cross(normal);
    const double len = b.norm();
    if (!(len > 0) || !std::isfinite(len))
    {
      return out; // no face with area: no angle
    }
    out.across = b / len;
  }
  Vec3 sumPos = Vec3::Zero(), sumNeg = Vec3::Zero();
  for (std::int32_t f : st.queue)
  {
    const std::size_t i = static_cast<std::size_t>(f);
    const Vec3 w = topo.faceArea[i] * topo.faceNormal[i];
    if (out.across.dot(topo.faceCentroid[i] - p) > 0)
    {
      sumPos += w;
    }
    else
    {
      sumNeg += w;
    }
  }
  if (sumPos.squaredNorm() > 0 && sumNeg.squaredNorm() > 0)
  {
    out.degrees = angleBetween(sumPos, sumNeg);
  }
  return out;
}

SharpEdgeSet classifyEdges(const TriangleMesh& mesh, const MeshTopology& topo,
  double thresholdDegrees, double radius, int threads)
{
  SharpEdgeSet s;
  const std::size_t ne = topo.edges.size();
  s.midpointAngle.assign(ne, 0.0);
  parallelChunks(
    ne, 256,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::int32_t> seeds(2);
      for (std::size_t i = b; i < e; ++i)
      {
        if (topo.edgeFaceCount[i] != 2)
        {
          continue;
        }
        seeds[0] = topo.edgeFaces[i][0];
        seeds[1] = topo.edgeFaces[i][1];
        const Vec3 mid = 0.5 *
          (mesh.points[static_cast<std::size_t>(topo.edges[i][0])] +
            mesh.points[static_cast<std::size_t>(topo.edges[i][1])]);
        s.midpointAngle[i] = creaseAngleAt(mesh, topo, mid, seeds, radius).degrees;
      }
    },
    threads);
  for (std::size_t i = 0; i < ne; ++i)
  {
    const std::int32_t id = static_cast<std::int32_t>(i);
    if (topo.edgeFaceCount[i] == 1)
    {
      s.boundary.push_back(id);
    }
    else if (topo.edgeFaceCount[i] >= 3)
    {
      s.nonManifold.push_back(id);
    }
    else if (s.midpointAngle[i] >= thresholdDegrees)
    {
      s.sharp.push_back(id);
    }
  }
  return s;
}

std::vector<Vec3> sampleEdges(const TriangleMesh& mesh, const MeshTopology& topo,
  const std::vector<std::int32_t>& edges, double step, std::vector<std::int32_t>* edgeOfSample)
{
  std::vector<Vec3> out;
  if (edgeOfSample)
  {
    edgeOfSample->clear();
  }
  for (std::size_t k = 0; k < edges.size(); ++k)
  {
    const auto& e = topo.edges[static_cast<std::size_t>(edges[k])];
    const Vec3& a = mesh.points[static_cast<std::size_t>(e[0])];
    const Vec3& b = mesh.points[static_cast<std::size_t>(e[1])];
    const double parts = std::max(1.0, std::ceil((b - a).norm() / step));
    const int n = static_cast<int>(std::min(parts, 1e6));
    for (int j = 0; j < n; ++j)
    {
      out.push_back(a + ((j + 0.5) / n) * (b - a));
      if (edgeOfSample)
      {
        edgeOfSample->push_back(static_cast<std::int32_t>(k));
      }
    }
  }
  return out;
}

namespace
{
/// The threshold and local-maximum test of a crest point.
bool isCrest(const TriangleMesh& mesh, const MeshTopology& topo, const Vec3& p,
  const std::vector<std::int32_t>& seeds, double thresholdDegrees, double radius, double shift)
{
  const CreaseAngle c = creaseAngleAt(mesh, topo, p, seeds, radius);
  if (!(c.degrees >= thresholdDegrees))
  {
    return false;
  }
  return creaseAngleAt(mesh, topo, p + shift * c.across, seeds, radius, &c.across).degrees <=
    c.degrees &&
    creaseAngleAt(mesh, topo, p - shift * c.across, seeds, radius, &c.across).degrees <= c.degrees;
}
} // namespace

std::vector<std::int32_t> creaseVertices(const TriangleMesh& mesh, const MeshTopology& topo,
  const SharpEdgeSet& edges, double thresholdDegrees, double radius, double shift, int threads)
{
  const std::size_t nv = mesh.points.size();
  std::vector<std::uint8_t> candidate(nv, 0);
  for (std::size_t i = 0; i < topo.edges.size(); ++i)
  {
    if (topo.edgeFaceCount[i] == 2 && edges.midpointAngle[i] >= 0.5 * thresholdDegrees)
    {
      candidate[static_cast<std::size_t>(topo.edges[i][0])] = 1;
      candidate[static_cast<std::size_t>(topo.edges[i][1])] = 1;
    }
  }
  std::vector<std::uint8_t> keep(nv, 0);
  parallelChunks(
    nv, 256,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::int32_t> seeds;
      for (std::size_t v = b; v < e; ++v)
      {
        if (!candidate[v])
        {
          continue;
        }
        seeds.assign(topo.vertexFaces.begin() + topo.vertexFaceOffset[v],
          topo.vertexFaces.begin() + topo.vertexFaceOffset[v + 1]);
        keep[v] = isCrest(mesh, topo, mesh.points[v], seeds, thresholdDegrees, radius, shift);
      }
    },
    threads);
  std::vector<std::int32_t> out;
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (keep[v])
    {
      out.push_back(static_cast<std::int32_t>(v));
    }
  }
  return out;
}

std::vector<Vec3> creaseSamples(const TriangleMesh& mesh, const MeshTopology& topo,
  const SharpEdgeSet& edges, double thresholdDegrees, double radius, double step, double shift,
  int threads, std::vector<std::int32_t>* sampleEdge)
{
  std::vector<std::int32_t> candidates;
  for (std::size_t i = 0; i < topo.edges.size(); ++i)
  {
    if (topo.edgeFaceCount[i] == 2 && edges.midpointAngle[i] >= 0.5 * thresholdDegrees)
    {
      candidates.push_back(static_cast<std::int32_t>(i));
    }
  }
  std::vector<std::int32_t> owner;
  const std::vector<Vec3> all = sampleEdges(mesh, topo, candidates, step, &owner);
  std::vector<std::uint8_t> keep(all.size(), 0);
  parallelChunks(
    all.size(), 64,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::int32_t> seeds(2);
      for (std::size_t i = b; i < e; ++i)
      {
        const std::size_t edge = static_cast<std::size_t>(candidates[owner[i]]);
        seeds[0] = topo.edgeFaces[edge][0];
        seeds[1] = topo.edgeFaces[edge][1];
        keep[i] = isCrest(mesh, topo, all[i], seeds, thresholdDegrees, radius, shift);
      }
    },
    threads);
  std::vector<Vec3> out;
  if (sampleEdge)
  {
    sampleEdge->clear();
  }
  for (std::size_t i = 0; i < all.size(); ++i)
  {
    if (keep[i])
    {
      out.push_back(all[i]);
      if (sampleEdge)
      {
        sampleEdge->push_back(candidates[owner[i]]);
      }
    }
  }
  return out;
}
} // namespace um
