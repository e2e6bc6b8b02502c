#include "umFeatureLines.h"

#include "umParallel.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <queue>
#include <string>
#include <utility>

namespace um
{
namespace
{
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::uint8_t kDetectorCorner = 3; // um::Corner of umStructureTensorFeatures.h

/// Vertex -> incident faces (faces with a repeated index are left out), in face order.
struct VertexFaces
{
  std::vector<std::int64_t> offset;
  std::vector<std::int32_t> faces;
  std::size_t size(std::int32_t v) const { return std::size_t(offset[v + 1] - offset[v]); }
  const std::int32_t* begin(std::int32_t v) const { return faces.data() + offset[v]; }
  const std::int32_t* end(std::int32_t v) const { return faces.data() + offset[v + 1]; }
};

bool degenerate(const Tri& t)
{
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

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

/// Sorted distinct neighbours of v.
void neighbours(std::int32_t v, const VertexFaces& vf, const std::vector<Tri>& tris,
  std::vector<std::int32_t>& out)
{
  out.clear();
  for (const std::int32_t* f = vf.begin(v); f != vf.end(v); ++f)
  {
    for (std::int32_t w : tris[*f])
    {
      if (w != v)
      {
        out.push_back(w);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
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
  float angle = 0;                 ///< degrees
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

/// Step 3 test: v lies on the border of S, has >= 2 neighbours in S and they are connected
/// through the edges of v's link.
bool removable(std::int32_t v, const std::vector<std::uint8_t>& inS, const VertexFaces& vf,
  const std::vector<Tri>& tris, std::vector<std::int32_t>& nb, std::vector<std::int32_t>& parent)
{
  neighbours(v, vf, tris, nb);
  std::size_t inCount = 0;
  for (std::int32_t w : nb)
  {
    inCount += inS[w] ? 1 : 0;
  }
  const bool openLink = vf.size(v) != nb.size(); // border or non-manifold vertex
  if (inCount < 2 || (inCount == nb.size() && !openLink))
  {
    return false;
  }
  parent.resize(nb.size());
  for (std::size_t i = 0; i < nb.size(); ++i)
  {
    parent[i] = static_cast<std::int32_t>(i);
  }
  auto find = [&](std::int32_t i) {
    while (parent[i] != i)
    {
      i = parent[i] = parent[parent[i]];
    }
    return i;
  };
  auto index = [&](std::int32_t w) {
    return static_cast<std::int32_t>(std::lower_bound(nb.begin(), nb.end(), w) - nb.begin());
  };
  std::size_t components = inCount;
  for (const std::int32_t* f = vf.begin(v); f != vf.end(v); ++f)
  {
    std::int32_t a = -1, b = -1;
    for (std::int32_t w : tris[*f])
    {
      if (w != v)
      {
        (a < 0 ? a : b) = w;
      }
    }
    if (inS[a] && inS[b])
    {
      const std::int32_t ra = find(index(a)), rb = find(index(b));
      if (ra != rb)
      {
        parent[ra] = rb;
        --components;
      }
    }
  }
  return components == 1;
}

/// The line graph: edges between kept vertices, with per-vertex incidence lists.
struct LineGraph
{
  std::vector<std::array<std::int32_t, 2>> edge;
  std::vector<std::uint8_t> alive;
  std::vector<std::int32_t> nodeOf;                  ///< per input point, -1 if not a node
  std::vector<std::int32_t> vertexOf;                ///< per node
  std::vector<std::vector<std::int32_t>> incident;   ///< per node: edge ids

  int degree(std::int32_t node) const
  {
    int d = 0;
    for (std::int32_t e : incident[node])
    {
      d += alive[e] ? 1 : 0;
    }
    return d;
  }
  std::int32_t other(std::int32_t e, std::int32_t vertex) const
  {
    return edge[e][0] == vertex ? edge[e][1] : edge[e][0];
  }
  /// The alive edge of a degree-2 node other than `from`.
  std::int32_t nextEdge(std::int32_t node, std::int32_t from) const
  {
    for (std::int32_t e : incident[node])
    {
      if (alive[e] && e != from)
      {
        return e;
      }
    }
    return -1;
  }
};

double edgeLength(const std::vector<Vec3>& pts, const std::array<std::int32_t, 2>& e)
{
  return (pts[e[1]] - pts[e[0]]).norm();
}

/// From end vertex `start` along degree-2 nodes: the edges walked and the vertex reached.
struct Walk
{
  std::vector<std::int32_t> edges;
  std::int32_t last = -1;
  double length = 0;
};

Walk walkFrom(const LineGraph& g, const std::vector<Vec3>& pts, std::int32_t startVertex,
  std::int32_t firstEdge)
{
  Walk w;
  std::int32_t vtx = startVertex, e = firstEdge;
  while (e >= 0)
  {
    w.edges.push_back(e);
    w.length += edgeLength(pts, g.edge[e]);
    vtx = g.other(e, vtx);
    if (vtx == startVertex || g.degree(g.nodeOf[vtx]) != 2)
    {
      break;
    }
    e = g.nextEdge(g.nodeOf[vtx], e);
  }
  w.last = vtx;
  return w;
}

void checkOption(bool ok, const char* what)
{
  if (!ok)
  {
    throw Error(std::string("extractFeatureLines: ") + what);
  }
}
} // namespace

FeatureLineResult extractFeatureLines(const std::vector<Vec3>& points,
  const std::vector<Tri>& triangles, const std::vector<std::uint8_t>& featureMask,
  const FeatureLineOptions& options)
{
  const std::size_t nv = points.size();
  checkOption(featureMask.empty() || featureMask.size() == nv,
    "the feature mask must have one value per point (or be empty)");
  checkOption(nv < std::size_t(INT32_MAX), "too many points");
  checkOption(allFinite(points), "a point coordinate is NaN or infinite");
  for (const Tri& t : triangles)
  {
    for (std::int32_t v : t)
    {
      checkOption(v >= 0 && std::size_t(v) < nv, "a triangle refers to a point that does not exist");
    }
  }
  auto finiteNonNeg = [](double x) { return std::isfinite(x) && x >= 0; };
  checkOption(finiteNonNeg(options.spacing), "spacing must be finite and >= 0");
  checkOption(std::isfinite(options.creaseScale) && options.creaseScale > 0,
    "creaseScale must be finite and > 0");
  checkOption(finiteNonNeg(options.creaseAngle) && options.creaseAngle <= 180,
    "creaseAngle must be in [0, 180]");
  checkOption(finiteNonNeg(options.maxDirectionDeviation) && options.maxDirectionDeviation <= 90,
    "maxDirectionDeviation must be in [0, 90]");
  checkOption(finiteNonNeg(options.spurLength), "spurLength must be finite and >= 0");
  checkOption(finiteNonNeg(options.gapLength), "gapLength must be finite and >= 0");
  checkOption(std::isfinite(options.weakCreaseFactor) && options.weakCreaseFactor > 0 &&
      options.weakCreaseFactor <= 1,
    "weakCreaseFactor must be in (0, 1]");
  checkOption(options.maskDilation >= 0 && options.maskDilation <= 64, "maskDilation must be in [0, 64]");
  checkOption(finiteNonNeg(options.minLineLength), "minLineLength must be finite and >= 0");
  checkOption(options.minLineEdges >= 0, "minLineEdges must be >= 0");
  checkOption(finiteNonNeg(options.cornerAngle) && options.cornerAngle <= 180,
    "cornerAngle must be in [0, 180]");
  checkOption(finiteNonNeg(options.cornerScale), "cornerScale must be finite and >= 0");

  FeatureLineResult result;
  result.isCorner.assign(nv, 0);
  result.creaseAngle.assign(nv, 0.f);
  const int threads = options.threads;
  const std::size_t nf = triangles.size();
  reportProgress(options.progress, 0.0);

  // Face normals scaled by area; spacing = mean edge length (chunk sums in chunk order).
  std::vector<Vec3> normalArea(nf);
  constexpr std::size_t kGrain = 4096;
  std::vector<double> chunkLength(chunkCount(nf, kGrain), 0.0);
  parallelChunks(
    nf, kGrain,
    [&](std::size_t c, std::size_t b, std::size_t e) {
      double sum = 0;
      for (std::size_t f = b; f < e; ++f)
      {
        const Vec3& p0 = points[triangles[f][0]];
        const Vec3& p1 = points[triangles[f][1]];
        const Vec3& p2 = points[triangles[f][2]];
        normalArea[f] = degenerate(triangles[f]) ? Vec3::Zero() : Vec3(0.5 * (p1 - p0).cross(p2 - p0));
        sum += (p1 - p0).norm() + (p2 - p1).norm() + (p0 - p2).norm();
      }
      chunkLength[c] = sum;
    },
    threads);
  double h = options.spacing;
  if (!(h > 0))
  {
    double sum = 0;
    for (double s : chunkLength)
    {
      sum += s;
    }
    h = nf ? sum / (3.0 * nf) : 0.0;
  }
  result.spacing = h;
  if (!(h > 0) || nf == 0)
  {
    return result;
  }
  const VertexFaces vf = buildVertexFaces(nv, triangles);
  reportProgress(options.progress, 0.1);

  // Step 1: crease angle and direction at scale, for the masked vertices.
  // The mask grown by maskDilation rings: the detector's bands have gaps of a vertex or two.
  std::vector<std::uint8_t> grown;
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
        [&](std::size_t v) {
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
  auto masked = [&](std::size_t v) { return grown.empty() || grown[v] != 0; };
  std::vector<std::int32_t> todo;
  packIndices(nv, 8192, masked, todo, threads);
  std::vector<std::array<float, 3>> direction(nv, std::array<float, 3>{ 0.f, 0.f, 0.f });
  std::vector<std::uint8_t> cornerLike(nv, 0);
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
      [&](std::size_t, std::size_t b, std::size_t e) {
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

  // Step 2: candidates, with hysteresis: theta >= creaseAngle, or theta >= weakCreaseFactor *
  // creaseAngle and connected to such a vertex through others.
  std::vector<std::uint8_t> inS(nv, 0);
  {
    const float minAngle = static_cast<float>(options.creaseAngle);
    const float weakAngle = static_cast<float>(options.creaseAngle * options.weakCreaseFactor);
    std::vector<std::int32_t> stack, nb;
    for (std::int32_t v : todo)
    {
      if (result.creaseAngle[v] >= minAngle && vf.size(v) > 0)
      {
        inS[v] = 1;
        stack.push_back(v);
      }
    }
    while (!stack.empty())
    {
      const std::int32_t v = stack.back();
      stack.pop_back();
      neighbours(v, vf, triangles, nb);
      for (std::int32_t w : nb)
      {
        if (!inS[w] && masked(std::size_t(w)) && result.creaseAngle[w] >= weakAngle)
        {
          inS[w] = 1;
          stack.push_back(w);
        }
      }
    }
    for (std::int32_t v : todo)
    {
      result.candidateVertices += inS[v];
    }
  }
  reportProgress(options.progress, 0.82);

  // Step 3: ordered thinning, weakest first (ties: lower id first).
  {
    using Item = std::pair<float, std::int32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    for (std::int32_t v : todo)
    {
      if (inS[v])
      {
        heap.emplace(result.creaseAngle[v], v);
      }
    }
    std::vector<std::int32_t> nb, parent;
    while (!heap.empty())
    {
      const std::int32_t v = heap.top().second;
      heap.pop();
      if (!inS[v] || !removable(v, inS, vf, triangles, nb, parent))
      {
        continue;
      }
      inS[v] = 0;
      for (std::int32_t w : nb)
      {
        if (inS[w])
        {
          heap.emplace(result.creaseAngle[w], w);
        }
      }
    }
  }
  reportProgress(options.progress, 0.9);

  // Step 4: line graph.
  LineGraph g;
  g.nodeOf.assign(nv, -1);
  const double cosDev = std::cos(options.maxDirectionDeviation * kDeg);
  auto follows = [&](std::int32_t v, const Vec3& d) {
    if (cornerLike[v])
    {
      return true;
    }
    const auto& t = direction[v];
    return std::abs(d[0] * t[0] + d[1] * t[1] + d[2] * t[2]) >= cosDev;
  };
  {
    std::vector<std::int32_t> nb;
    for (std::int32_t v : todo)
    {
      if (!inS[v])
      {
        continue;
      }
      neighbours(v, vf, triangles, nb);
      for (std::int32_t w : nb)
      {
        if (w > v && inS[w])
        {
          const Vec3 d = (points[w] - points[v]).normalized();
          if (follows(v, d) || follows(w, d))
          {
            g.edge.push_back({ v, w });
          }
        }
      }
    }
  }
  g.alive.assign(g.edge.size(), 1);
  for (std::size_t e = 0; e < g.edge.size(); ++e)
  {
    for (std::int32_t v : g.edge[e])
    {
      if (g.nodeOf[v] < 0)
      {
        g.nodeOf[v] = static_cast<std::int32_t>(g.vertexOf.size());
        g.vertexOf.push_back(v);
        g.incident.emplace_back();
      }
      g.incident[g.nodeOf[v]].push_back(static_cast<std::int32_t>(e));
    }
  }
  auto findEdge = [&](std::int32_t a, std::int32_t b) -> std::int32_t {
    if (g.nodeOf[a] < 0)
    {
      return -1;
    }
    for (std::int32_t e : g.incident[g.nodeOf[a]])
    {
      if (g.alive[e] && g.other(e, a) == b)
      {
        return e;
      }
    }
    return -1;
  };
  // Faces with all three edges on lines (a line is one edge wide): the weakest corner (lowest
  // crease angle, the one off the ridge) loses the longer of its two edges, so that the line
  // runs along the direct edge and the corner is left as a stub for the spur cut.
  for (const Tri& t : triangles)
  {
    if (degenerate(t) || !inS[t[0]] || !inS[t[1]] || !inS[t[2]])
    {
      continue;
    }
    std::array<std::int32_t, 3> es{ findEdge(t[0], t[1]), findEdge(t[1], t[2]),
      findEdge(t[2], t[0]) };
    if (es[0] < 0 || es[1] < 0 || es[2] < 0)
    {
      continue;
    }
    int weak = 0;
    for (int k = 1; k < 3; ++k)
    {
      const float ak = result.creaseAngle[t[k]], aw = result.creaseAngle[t[weak]];
      if (ak < aw || (ak == aw && t[k] < t[weak]))
      {
        weak = k;
      }
    }
    // edges at t[weak]: es[weak] (weak, weak+1) and es[(weak+2)%3] (weak+2, weak)
    const std::int32_t e1 = es[weak], e2 = es[(weak + 2) % 3];
    const double l1 = edgeLength(points, g.edge[e1]), l2 = edgeLength(points, g.edge[e2]);
    g.alive[(l1 > l2 || (l1 == l2 && e1 > e2)) ? e1 : e2] = 0;
  }

  // Step 4b: bridge gaps. From each line end (in vertex id order) a breadth-first walk over the
  // mesh, within gapLength of the end and not through line vertices, looks for a vertex of
  // another piece ahead of the end (within 45 degrees of the line's direction over its last
  // cornerScale spacings) whose crease runs the same way (within 45 degrees, or a corner-like
  // vertex): the gap of a crease, not a stub meeting another crease. The walk's path to the
  // first one found becomes line edges.
  if (options.gapLength > 0 && !g.vertexOf.empty())
  {
    const double gapMax = options.gapLength * h;
    const double armBack = std::max(options.cornerScale, 1.0) * h;
    std::vector<std::int32_t> piece(g.vertexOf.size());
    for (std::size_t i = 0; i < piece.size(); ++i)
    {
      piece[i] = static_cast<std::int32_t>(i);
    }
    auto findPiece = [&](std::int32_t i) {
      while (piece[i] != i)
      {
        i = piece[i] = piece[piece[i]];
      }
      return i;
    };
    auto unite = [&](std::int32_t a, std::int32_t b) { piece[findPiece(a)] = findPiece(b); };
    for (std::size_t e = 0; e < g.edge.size(); ++e)
    {
      if (g.alive[e])
      {
        unite(g.nodeOf[g.edge[e][0]], g.nodeOf[g.edge[e][1]]);
      }
    }
    auto nodeFor = [&](std::int32_t v) {
      if (g.nodeOf[v] < 0)
      {
        g.nodeOf[v] = static_cast<std::int32_t>(g.vertexOf.size());
        g.vertexOf.push_back(v);
        g.incident.emplace_back();
        piece.push_back(g.nodeOf[v]);
      }
      return g.nodeOf[v];
    };
    auto onLine = [&](std::int32_t v) { return g.nodeOf[v] >= 0 && g.degree(g.nodeOf[v]) > 0; };
    std::vector<std::int32_t> ends;
    for (std::size_t n = 0; n < g.vertexOf.size(); ++n)
    {
      if (g.degree(std::int32_t(n)) == 1)
      {
        ends.push_back(g.vertexOf[n]);
      }
    }
    std::sort(ends.begin(), ends.end());
    const double cos45 = std::sqrt(0.5);
    std::vector<std::int32_t> queue, nb;
    std::vector<std::pair<std::int32_t, std::int32_t>> parentOf; // (vertex, parent), sorted
    for (std::int32_t v : ends)
    {
      const std::int32_t n = g.nodeOf[v];
      if (g.degree(n) != 1)
      {
        continue;
      }
      // the line's direction at its end
      std::int32_t back = v, e = g.nextEdge(n, -1);
      double walked = 0;
      while (e >= 0 && walked < armBack)
      {
        const std::int32_t next = g.other(e, back);
        walked += edgeLength(points, g.edge[e]);
        back = next;
        if (back == v || g.degree(g.nodeOf[back]) != 2)
        {
          break;
        }
        e = g.nextEdge(g.nodeOf[back], e);
      }
      const Vec3 dir = points[v] - points[back];
      if (!(dir.norm() > 0))
      {
        continue;
      }
      const Vec3 d = dir.normalized();
      const std::int32_t own = findPiece(n);
      queue.assign(1, v);
      parentOf.assign(1, { v, -1 });
      std::int32_t target = -1;
      auto parent = [&](std::int32_t w) -> std::int32_t {
        for (const auto& pw : parentOf)
        {
          if (pw.first == w)
          {
            return pw.second;
          }
        }
        return -2; // not visited
      };
      for (std::size_t q = 0; q < queue.size() && target < 0; ++q)
      {
        neighbours(queue[q], vf, triangles, nb);
        for (std::int32_t w : nb)
        {
          if (parent(w) != -2)
          {
            continue;
          }
          const Vec3 off = points[w] - points[v];
          if (off.norm() > gapMax)
          {
            continue;
          }
          parentOf.emplace_back(w, queue[q]);
          if (onLine(w))
          {
            const auto& t = direction[w];
            const bool parallel = cornerLike[w] ||
              std::abs(d[0] * t[0] + d[1] * t[1] + d[2] * t[2]) >= cos45;
            if (findPiece(g.nodeOf[w]) != own && off.dot(d) >= cos45 * off.norm() && parallel)
            {
              target = w;
              break;
            }
            continue; // do not walk through lines
          }
          queue.push_back(w);
        }
      }
      if (target < 0)
      {
        continue;
      }
      for (std::int32_t w = target; w != v;)
      {
        const std::int32_t pw = parent(w);
        const std::int32_t a = std::min(w, pw), b = std::max(w, pw);
        const std::int32_t id = static_cast<std::int32_t>(g.edge.size());
        g.edge.push_back({ a, b });
        g.alive.push_back(1);
        g.incident[nodeFor(a)].push_back(id);
        g.incident[nodeFor(b)].push_back(id);
        unite(g.nodeOf[a], g.nodeOf[b]);
        w = pw;
      }
    }
  }

  // Step 5a: cut short free branches off junctions, shortest first, until none is left.
  const double spurMax = options.spurLength * h;
  for (;;)
  {
    std::vector<std::pair<double, std::int32_t>> spurs; // (length, end node)
    for (std::size_t n = 0; n < g.vertexOf.size(); ++n)
    {
      if (g.degree(std::int32_t(n)) == 1)
      {
        const Walk w = walkFrom(g, points, g.vertexOf[n], g.nextEdge(std::int32_t(n), -1));
        if (w.length < spurMax && g.degree(g.nodeOf[w.last]) >= 3)
        {
          spurs.emplace_back(w.length, std::int32_t(n));
        }
      }
    }
    if (spurs.empty())
    {
      break;
    }
    std::sort(spurs.begin(), spurs.end());
    for (const auto& s : spurs)
    {
      if (g.degree(s.second) != 1)
      {
        continue;
      }
      const Walk w = walkFrom(g, points, g.vertexOf[s.second], g.nextEdge(s.second, -1));
      if (w.length < spurMax && g.degree(g.nodeOf[w.last]) >= 3)
      {
        for (std::int32_t e : w.edges)
        {
          g.alive[e] = 0;
        }
      }
    }
  }

  // Step 5b: drop connected pieces that are too short.
  {
    std::vector<std::uint8_t> seen(g.vertexOf.size(), 0);
    std::vector<std::int32_t> stack, pieceEdges;
    for (std::size_t n0 = 0; n0 < g.vertexOf.size(); ++n0)
    {
      if (seen[n0] || g.degree(std::int32_t(n0)) == 0)
      {
        continue;
      }
      seen[n0] = 1;
      stack.assign(1, std::int32_t(n0));
      pieceEdges.clear();
      double length = 0;
      while (!stack.empty())
      {
        const std::int32_t n = stack.back();
        stack.pop_back();
        for (std::int32_t e : g.incident[n])
        {
          if (!g.alive[e])
          {
            continue;
          }
          const std::int32_t m = g.nodeOf[g.other(e, g.vertexOf[n])];
          if (g.vertexOf[n] < g.vertexOf[m])
          {
            pieceEdges.push_back(e);
            length += edgeLength(points, g.edge[e]);
          }
          if (!seen[m])
          {
            seen[m] = 1;
            stack.push_back(m);
          }
        }
      }
      if (length < options.minLineLength * h ||
        pieceEdges.size() < static_cast<std::size_t>(options.minLineEdges))
      {
        for (std::int32_t e : pieceEdges)
        {
          g.alive[e] = 0;
        }
      }
    }
  }
  reportProgress(options.progress, 0.95);

  // Step 6 and 7: chains between nodes of degree != 2 (and loops), corners, polylines.
  std::vector<std::uint8_t> used(g.edge.size(), 0);
  std::vector<std::vector<std::int32_t>> chains; // vertex ids; a loop repeats its first id
  auto walkChain = [&](std::int32_t startVertex, std::int32_t e) {
    std::vector<std::int32_t> chain{ startVertex };
    std::int32_t vtx = startVertex;
    while (e >= 0 && !used[e])
    {
      used[e] = 1;
      vtx = g.other(e, vtx);
      chain.push_back(vtx);
      if (vtx == startVertex || g.degree(g.nodeOf[vtx]) != 2)
      {
        break;
      }
      e = g.nextEdge(g.nodeOf[vtx], e);
    }
    chains.push_back(std::move(chain));
  };
  std::vector<std::int32_t> order(g.vertexOf.begin(), g.vertexOf.end());
  std::sort(order.begin(), order.end());
  for (std::int32_t v : order)
  {
    const std::int32_t n = g.nodeOf[v];
    const int d = g.degree(n);
    if (d == 0 || d == 2)
    {
      continue;
    }
    result.isCorner[v] = 1;
    std::vector<std::int32_t> inc;
    for (std::int32_t e : g.incident[n])
    {
      if (g.alive[e] && !used[e])
      {
        inc.push_back(e);
      }
    }
    std::sort(inc.begin(), inc.end(),
      [&](std::int32_t a, std::int32_t b) { return g.other(a, v) < g.other(b, v); });
    for (std::int32_t e : inc)
    {
      if (!used[e])
      {
        walkChain(v, e);
      }
    }
  }
  for (std::int32_t v : order) // loops: every node of degree 2
  {
    const std::int32_t n = g.nodeOf[v];
    if (g.degree(n) != 2)
    {
      continue;
    }
    std::int32_t first = -1;
    for (std::int32_t e : g.incident[n])
    {
      if (g.alive[e] && !used[e] && (first < 0 || g.other(e, v) < g.other(first, v)))
      {
        first = e;
      }
    }
    if (first >= 0)
    {
      walkChain(v, first);
    }
  }

  // Corners along chains: sharp turns (largest of each run) and detector corner runs.
  const double arm = std::max(options.cornerScale * h, 1e-300);
  const double cosTurn = std::cos(options.cornerAngle * kDeg);
  for (const std::vector<std::int32_t>& chain : chains)
  {
    const bool loop = chain.size() > 2 && chain.front() == chain.back();
    const std::size_t m = loop ? chain.size() - 1 : chain.size(); // distinct vertices
    if (m < 3)
    {
      continue;
    }
    auto at = [&](std::ptrdiff_t i) -> const Vec3& {
      const std::ptrdiff_t mm = static_cast<std::ptrdiff_t>(m);
      return points[chain[static_cast<std::size_t>(((i % mm) + mm) % mm)]];
    };
    // cosine of the turn at each vertex (1 = straight)
    std::vector<double> turnCos(m, 1.0);
    const std::size_t first = loop ? 0 : 1, last = loop ? m : m - 1;
    for (std::size_t i = first; i < last; ++i)
    {
      const Vec3& p = at(std::ptrdiff_t(i));
      std::ptrdiff_t a = std::ptrdiff_t(i), b = std::ptrdiff_t(i);
      double la = 0, lb = 0;
      while (la < arm && (loop ? (std::ptrdiff_t(i) - a) < std::ptrdiff_t(m / 2) : a > 0))
      {
        la += (at(a) - at(a - 1)).norm();
        --a;
      }
      while (lb < arm && (loop ? (b - std::ptrdiff_t(i)) < std::ptrdiff_t(m / 2) : b + 1 < std::ptrdiff_t(m)))
      {
        lb += (at(b + 1) - at(b)).norm();
        ++b;
      }
      const Vec3 u = p - at(a), w = at(b) - p;
      // only where both arms have their full length: near a chain's end the turn is the mesh's
      // zigzag, and the end is a corner anyway
      if (la >= arm && lb >= arm && u.norm() > 0 && w.norm() > 0)
      {
        turnCos[i] = u.dot(w) / (u.norm() * w.norm());
      }
    }
    // runs of sharp turns: keep the sharpest (smallest cosine, lowest index on ties)
    auto markRuns = [&](const std::vector<std::uint8_t>& flag, bool sharpest) {
      std::size_t start = 0;
      if (loop)
      {
        // start the scan at a vertex outside any run (if there is one)
        while (start < m && flag[start])
        {
          ++start;
        }
        if (start == m)
        {
          return; // the whole loop is one run: no distinguished vertex
        }
      }
      std::size_t k = 0;
      while (k < m)
      {
        const std::size_t i = (start + k) % m;
        if (!flag[i])
        {
          ++k;
          continue;
        }
        std::vector<std::size_t> run;
        while (k < m && flag[(start + k) % m])
        {
          run.push_back((start + k) % m);
          ++k;
        }
        std::size_t pick = run[run.size() / 2];
        if (sharpest)
        {
          pick = run[0];
          for (std::size_t j : run)
          {
            if (turnCos[j] < turnCos[pick])
            {
              pick = j;
            }
          }
        }
        result.isCorner[chain[pick]] = 1;
      }
    };
    // Sharp turns, sharpest first, none within `arm` (along the line) of one already taken: a
    // zigzag of the mesh around one bend gives one corner, not several.
    std::vector<double> along(m + 1, 0.0);
    for (std::size_t i = 1; i <= m; ++i)
    {
      along[i] = along[i - 1] + (at(std::ptrdiff_t(i)) - at(std::ptrdiff_t(i) - 1)).norm();
    }
    std::vector<std::size_t> sharp;
    for (std::size_t i = first; i < last; ++i)
    {
      if (turnCos[i] <= cosTurn)
      {
        sharp.push_back(i);
      }
    }
    std::sort(sharp.begin(), sharp.end(), [&](std::size_t a, std::size_t b) {
      return turnCos[a] < turnCos[b] || (turnCos[a] == turnCos[b] && a < b);
    });
    std::vector<std::size_t> taken;
    for (std::size_t i : sharp)
    {
      bool free = true;
      for (std::size_t j : taken)
      {
        double d = std::abs(along[i] - along[j]);
        if (loop)
        {
          d = std::min(d, along[m] - d);
        }
        free = free && d >= arm;
      }
      if (free)
      {
        taken.push_back(i);
        result.isCorner[chain[i]] = 1;
      }
    }
    std::vector<std::uint8_t> flag(m, 0);
    if (options.useDetectorCorners && !featureMask.empty())
    {
      for (std::size_t i = 0; i < m; ++i)
      {
        flag[i] = (i >= first && i < last && featureMask[chain[i]] == kDetectorCorner &&
                  cornerLike[chain[i]])
          ? 1
          : 0;
      }
      markRuns(flag, false);
    }
  }

  // Polylines: chains cut at corners; a loop with corners starts at its first corner.
  for (const std::vector<std::int32_t>& chain : chains)
  {
    std::vector<std::int32_t> c = chain;
    const bool loop = c.size() > 2 && c.front() == c.back();
    if (loop)
    {
      c.pop_back();
      const auto it = std::find_if(
        c.begin(), c.end(), [&](std::int32_t v) { return result.isCorner[v] != 0; });
      if (it != c.end())
      {
        std::rotate(c.begin(), it, c.end());
      }
      c.push_back(c.front());
    }
    std::vector<std::int32_t> line{ c[0] };
    for (std::size_t i = 1; i < c.size(); ++i)
    {
      line.push_back(c[i]);
      if (result.isCorner[c[i]] || i + 1 == c.size())
      {
        const std::int32_t id = static_cast<std::int32_t>(result.lines.size());
        for (std::size_t j = 0; j + 1 < line.size(); ++j)
        {
          result.edges.push_back({ line[j], line[j + 1] });
          result.edgeLine.push_back(id);
        }
        result.lines.push_back(std::move(line));
        line.assign(1, c[i]);
      }
    }
  }
  reportProgress(options.progress, 1.0);
  return result;
}
} // namespace um
