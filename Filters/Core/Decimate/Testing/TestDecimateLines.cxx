// FeaturePenalty::Lines on a box with recessed windows made in code: its creases (dihedral 90
// degrees) are the feature edges, its corners and window corners are known.
#include "umDecimate.h"
#include "umDecimateTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

namespace
{
using um::Vec3;

// Box [0,W]x[0,D]x[0,H] on a grid of spacing h, with windows recessed by `recess` into the
// front wall (y = 0): window panels at y = recess, reveals between. Outward orientation.
struct WindowBox
{
  double W = 6, D = 4, H = 4, h = 0.125, recess = 0.25;
  // Windows on the front wall, in grid cells: [i0,i1) x [k0,k1) (x and z).
  std::vector<std::array<int, 4>> windows{ { 8, 20, 12, 22 }, { 28, 40, 12, 22 } };

  umtest::Welder w;
  void tri(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& out)
  {
    const std::int32_t ia = w.add(a), ib = w.add(b), ic = w.add(c);
    if ((b - a).cross(c - a).dot(out) >= 0)
      w.mesh.triangles.push_back({ ia, ib, ic });
    else
      w.mesh.triangles.push_back({ ia, ic, ib });
  }
  void quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& out)
  {
    tri(a, b, c, out);
    tri(a, c, d, out);
  }
  // Grid on the rectangle o + s*u + t*v, s in [0,U], t in [0,V], cells of size h; skip(i,j)
  // leaves a cell out.
  template <class Skip>
  void grid(
    const Vec3& o, const Vec3& u, const Vec3& v, double U, double V, const Vec3& out, Skip&& skip)
  {
    const int nu = static_cast<int>(std::lround(U / h)), nv = static_cast<int>(std::lround(V / h));
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j)
      {
        if (skip(i, j))
          continue;
        const Vec3 a = o + (i * h) * u + (j * h) * v, b = o + ((i + 1) * h) * u + (j * h) * v;
        const Vec3 c = o + ((i + 1) * h) * u + ((j + 1) * h) * v,
                   d = o + (i * h) * u + ((j + 1) * h) * v;
        quad(a, b, c, d, out);
      }
  }
  bool inWindow(int i, int k) const
  {
    for (const auto& win : windows)
      if (i >= win[0] && i < win[1] && k >= win[2] && k < win[3])
        return true;
    return false;
  }
  um::TriangleMesh make()
  {
    const Vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    const auto none = [](int, int) { return false; };
    grid(Vec3(0, 0, 0), X, Z, W, H, -Y, [&](int i, int k) { return inWindow(i, k); });
    grid(Vec3(0, D, 0), X, Z, W, H, Y, none);
    grid(Vec3(0, 0, 0), Y, Z, D, H, -X, none);
    grid(Vec3(W, 0, 0), Y, Z, D, H, X, none);
    grid(Vec3(0, 0, 0), X, Y, W, D, -Z, none);
    grid(Vec3(0, 0, H), X, Y, W, D, Z, none);
    const int nr = static_cast<int>(std::lround(recess / h));
    for (const auto& win : windows)
    {
      const double x0 = win[0] * h, x1 = win[1] * h, z0 = win[2] * h, z1 = win[3] * h;
      grid(Vec3(x0, recess, z0), X, Z, x1 - x0, z1 - z0, -Y, none);
      for (int r = 0; r < nr; ++r)
      {
        const double y0 = r * h, y1 = (r + 1) * h;
        for (double x = x0; x < x1 - 1e-9; x += h)
        {
          quad(Vec3(x, y0, z0), Vec3(x + h, y0, z0), Vec3(x + h, y1, z0), Vec3(x, y1, z0), Z);
          quad(Vec3(x, y0, z1), Vec3(x + h, y0, z1), Vec3(x + h, y1, z1), Vec3(x, y1, z1), -Z);
        }
        for (double z = z0; z < z1 - 1e-9; z += h)
        {
          quad(Vec3(x0, y0, z), Vec3(x0, y0, z + h), Vec3(x0, y1, z + h), Vec3(x0, y1, z), X);
          quad(Vec3(x1, y0, z), Vec3(x1, y0, z + h), Vec3(x1, y1, z + h), Vec3(x1, y1, z), -X);
        }
      }
    }
    return w.mesh;
  }
};

// Mesh edges with two faces whose normals differ by more than `deg` degrees.
std::vector<std::array<std::int32_t, 2>> creaseEdges(const um::TriangleMesh& m, double deg)
{
  std::map<std::pair<std::int32_t, std::int32_t>, std::vector<std::size_t>> faces;
  for (std::size_t f = 0; f < m.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
    {
      std::int32_t a = m.triangles[f][k], b = m.triangles[f][(k + 1) % 3];
      if (a > b)
        std::swap(a, b);
      faces[{ a, b }].push_back(f);
    }
  const double c = std::cos(deg * M_PI / 180);
  std::vector<std::array<std::int32_t, 2>> out;
  for (const auto& e : faces)
  {
    if (e.second.size() != 2)
      continue;
    const Vec3 n0 = umtest::faceNormal(m, m.triangles[e.second[0]]).normalized();
    const Vec3 n1 = umtest::faceNormal(m, m.triangles[e.second[1]]).normalized();
    if (n0.dot(n1) < c)
      out.push_back({ e.first.first, e.first.second });
  }
  return out;
}

double distanceToSegment(const Vec3& p, const Vec3& a, const Vec3& b)
{
  const Vec3 d = b - a;
  const double t = std::clamp(d.dot(p - a) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

double signedVolume(const um::TriangleMesh& m)
{
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6.0;
  return v;
}

// Largest distance from the midpoints of the input's crease edges to the output surface.
double creaseMidpointError(const um::TriangleMesh& in,
  const std::vector<std::array<std::int32_t, 2>>& creases, const um::TriangleMesh& out)
{
  double worst = 0;
  for (const auto& e : creases)
  {
    const Vec3 p = 0.5 * (in.points[e[0]] + in.points[e[1]]);
    double best = 1e300;
    for (const auto& t : out.triangles)
      best = std::min(
        best, umtest::pointTriangleDist2(p, out.points[t[0]], out.points[t[1]], out.points[t[2]]));
    worst = std::max(worst, std::sqrt(best));
  }
  return worst;
}

struct LineSetup
{
  um::TriangleMesh mesh;
  std::vector<std::array<std::int32_t, 2>> creases;
  std::vector<int> degree; // feature edges per input point
  double diag = 0;
  LineSetup()
  {
    mesh = WindowBox().make();
    creases = creaseEdges(mesh, 30);
    degree.assign(mesh.points.size(), 0);
    for (const auto& e : creases)
    {
      ++degree[e[0]];
      ++degree[e[1]];
    }
    diag = std::sqrt(6 * 6 + 4 * 4 + 4 * 4);
  }
  // Moves the vertices off the creases along their wall's normal by up to `amp` (a fixed
  // pseudo-random sequence): a scan-like surface whose creases stay exact straight lines, so
  // that "on the line" can be tested to rounding while plain QEM has errors to trade.
  void roughenWalls(double amp)
  {
    std::vector<Vec3> n(mesh.points.size(), Vec3::Zero());
    for (const auto& t : mesh.triangles)
    {
      const Vec3 fn = umtest::faceNormal(mesh, t);
      for (int k = 0; k < 3; ++k)
        n[t[k]] += fn;
    }
    std::uint64_t x = 0x9E3779B97F4A7C15ull;
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
    {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      const double r = (static_cast<double>(x >> 11) / 9007199254740992.0) * 2 - 1;
      if (degree[v] == 0)
        mesh.points[v] += amp * r * n[v].normalized();
    }
  }
};

um::DecimateOptions linesOptions(const LineSetup& s, double keep)
{
  um::DecimateOptions opt;
  opt.penalty = um::FeaturePenalty::Lines;
  opt.featureEdges = s.creases;
  // Written for the Garland-Heckbert cost with locked line ends (the defaults until 20 December
  // 2026); LindstromTurkCostKeepsCornersAndLines and LineEndsStayUnlessFreed set their own. With
  // the LT cost, LineVertexNeverCollapsesAcrossItsLine sees output creases (> 30 deg) off the
  // input lines on the roughened walls.
  opt.cost = um::DecimateCost::GarlandHeckbert;
  opt.lockLineEnds = true;
  opt.targetReduction = 1 - keep;
  return opt;
}
} // namespace

TEST(DecimateLines, WindowBoxIsClosedManifoldWithKnownCreases)
{
  const LineSetup s;
  const auto st = umtest::edgeStats(s.mesh);
  EXPECT_EQ(st.nonManifold, 0u);
  EXPECT_EQ(st.boundary, 0u);
  EXPECT_EQ(umtest::orientationConflicts(s.mesh), 0u);
  // 12 box edges, 4 front window rims + 4 window panel rims + 4 reveal corners a window.
  std::size_t corners = 0;
  for (int d : s.degree)
    corners += d != 0 && d != 2;
  EXPECT_EQ(corners, 8u + 2 * 8u); // box corners, 4 rim + 4 panel corners a window
  EXPECT_NEAR(signedVolume(s.mesh), 6 * 4 * 4 - 2 * (1.5 * 1.25 * 0.25), 1e-9);
}

TEST(DecimateLines, CornersStayAndCreaseVerticesStayOnTheirLines)
{
  LineSetup s;
  s.roughenWalls(0.01);
  um::DecimateResult r = um::decimate(s.mesh, linesOptions(s, 0.03));
  const um::TriangleMesh& out = r.mesh;
  const auto st = umtest::edgeStats(out);
  EXPECT_EQ(st.nonManifold, 0u);
  EXPECT_EQ(st.boundary, 0u);
  EXPECT_EQ(umtest::orientationConflicts(out), 0u);
  EXPECT_GT(r.collapses, 0u);
  EXPECT_LT(out.triangles.size(), s.mesh.triangles.size() / 10);
  EXPECT_EQ(r.lineCorners, 24u);
  // Every corner kept at its exact input position.
  std::set<std::int32_t> kept;
  for (std::size_t i = 0; i < out.points.size(); ++i)
    if (r.sourceA[i] == r.sourceB[i])
      kept.insert(r.sourceA[i]);
  std::size_t lineOut = 0;
  std::printf("lines: %zu -> %zu faces, %zu collapses, rejected line %zu, crease error %g\n",
    s.mesh.triangles.size(), out.triangles.size(), r.collapses, r.rejectedLine,
    creaseMidpointError(s.mesh, s.creases, out));
  for (std::size_t v = 0; v < s.mesh.points.size(); ++v)
    if (s.degree[v] != 0 && s.degree[v] != 2)
      EXPECT_TRUE(kept.count(static_cast<std::int32_t>(v))) << "corner " << v << " lost";
  // Every output vertex that comes from a crease vertex lies on the input's creases.
  for (std::size_t i = 0; i < out.points.size(); ++i)
  {
    if (s.degree[r.sourceA[i]] == 0)
      continue;
    ++lineOut;
    double best = 1e300;
    for (const auto& e : s.creases)
      best =
        std::min(best, distanceToSegment(out.points[i], s.mesh.points[e[0]], s.mesh.points[e[1]]));
    EXPECT_LE(best, 1e-9 * s.diag) << "output vertex " << i;
  }
  // The lines were simplified, not frozen.
  std::size_t lineIn = 0;
  for (int d : s.degree)
    lineIn += d != 0;
  EXPECT_LT(lineOut, lineIn / 3);
  // The creases are where they were, so is the volume (no face turned over).
  EXPECT_LE(creaseMidpointError(s.mesh, s.creases, out), 1e-9 * s.diag);
  EXPECT_NEAR(signedVolume(out), signedVolume(s.mesh), 1e-3 * signedVolume(s.mesh));
}

TEST(DecimateLines, WithoutTheLinesTheCreasesAreRounded)
{
  // The same budget in plain QEM: the creases move (the figure the Lines test must beat).
  LineSetup s;
  s.roughenWalls(0.01);
  um::DecimateOptions opt = linesOptions(s, 0.03);
  opt.penalty = um::FeaturePenalty::Additive; // no mask: plain QEM
  const um::DecimateResult r = um::decimate(s.mesh, opt);
  std::printf("plain: %zu faces, crease error %g\n", r.mesh.triangles.size(),
    creaseMidpointError(s.mesh, s.creases, r.mesh));
  EXPECT_GT(creaseMidpointError(s.mesh, s.creases, r.mesh), 1e-4 * s.diag);
}

TEST(DecimateLines, LineVertexNeverCollapsesAcrossItsLine)
{
  // Every output vertex descending from a line vertex still has a crease vertex as both
  // sources, and every input line vertex either survives or went into a neighbour on its line:
  // the output's crease edges (dihedral > 30) only join vertices that lie on one input line.
  LineSetup s;
  s.roughenWalls(0.01);
  const um::DecimateResult r = um::decimate(s.mesh, linesOptions(s, 0.05));
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    const bool a = s.degree[r.sourceA[i]] != 0, b = s.degree[r.sourceB[i]] != 0;
    EXPECT_EQ(a, b) << "output vertex " << i << " mixes a line and a non-line source";
  }
  const auto outCreases = creaseEdges(r.mesh, 30);
  EXPECT_FALSE(outCreases.empty());
  for (const auto& e : outCreases)
  {
    // Both ends on the same input crease segment direction: the output crease edge lies on
    // the input creases (its midpoint too), so it was not cut across a line.
    const Vec3 m = 0.5 * (r.mesh.points[e[0]] + r.mesh.points[e[1]]);
    double best = 1e300;
    for (const auto& c : s.creases)
      best = std::min(best, distanceToSegment(m, s.mesh.points[c[0]], s.mesh.points[c[1]]));
    EXPECT_LE(best, 1e-9 * s.diag);
  }
}

TEST(DecimateLines, BadFeatureEdgesAreRefused)
{
  const LineSetup s;
  um::DecimateOptions opt = linesOptions(s, 0.5);
  opt.featureEdges.push_back({ 0, static_cast<std::int32_t>(s.mesh.points.size()) });
  EXPECT_THROW(um::decimate(s.mesh, opt), um::Error);
  opt = linesOptions(s, 0.5);
  opt.featureEdgeWeight = -1;
  EXPECT_THROW(um::decimate(s.mesh, opt), um::Error);
}

TEST(DecimateLines, OtherModesIgnoreTheFeatureEdges)
{
  const LineSetup s;
  um::DecimateOptions a = linesOptions(s, 0.2);
  a.penalty = um::FeaturePenalty::Additive;
  um::DecimateOptions b = a;
  b.featureEdges.clear();
  const auto ra = um::decimate(s.mesh, a), rb = um::decimate(s.mesh, b);
  EXPECT_EQ(ra.mesh.triangles, rb.mesh.triangles);
  EXPECT_EQ(ra.mesh.points, rb.mesh.points);
}

TEST(DecimateLines, ParallelPhaseKeepsTheRulesAndIgnoresTheThreadCount)
{
  LineSetup s;
  s.roughenWalls(0.01);
  um::DecimateOptions opt = linesOptions(s, 0.05);
  opt.partitions = 4;
  opt.threads = 1;
  const um::DecimateResult a = um::decimate(s.mesh, opt);
  opt.threads = 3;
  const um::DecimateResult b = um::decimate(s.mesh, opt);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.points, b.mesh.points);
  EXPECT_EQ(umtest::edgeStats(a.mesh).nonManifold, 0u);
  EXPECT_LE(creaseMidpointError(s.mesh, s.creases, a.mesh), 1e-9 * s.diag);
}

TEST(DecimateLines, LineEndsStayUnlessFreed)
{
  // A tent roof (ridge y = 2, slopes 0.5) with part of its ridge, x in [1, 3], as a line with two
  // open ends.
  um::TriangleMesh m =
    umtest::grid(32, 32, 4, 4, [](double, double y) { return 0.5 - 0.5 * std::abs(y - 2); });
  const auto id = [](int i, int j) { return static_cast<std::int32_t>(j * 33 + i); };
  um::DecimateOptions opt;
  opt.penalty = um::FeaturePenalty::Lines;
  for (int i = 8; i < 24; ++i)
    opt.featureEdges.push_back({ id(i, 16), id(i + 1, 16) });
  opt.targetReduction = 0.97;
  for (bool lockEnds : { true, false })
  {
    opt.lockLineEnds = lockEnds;
    const um::DecimateResult r = um::decimate(m, opt);
    EXPECT_EQ(r.lineCorners, lockEnds ? 2u : 0u);
    std::set<std::int32_t> kept;
    for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    {
      if (r.sourceA[i] == r.sourceB[i])
        kept.insert(r.sourceA[i]);
      const std::int32_t s = r.sourceA[i];
      if (s % 33 >= 8 && s % 33 <= 24 && s / 33 == 16)
        EXPECT_LE(distanceToSegment(r.mesh.points[i], Vec3(1, 2, 0.5), Vec3(3, 2, 0.5)), 1e-12);
    }
    const bool endsKept = kept.count(id(8, 16)) && kept.count(id(24, 16));
    EXPECT_EQ(endsKept, lockEnds);
  }
}

TEST(DecimateLines, LindstromTurkCostKeepsCornersAndLines)
{
  LineSetup s;
  s.roughenWalls(0.01);
  // Exact LT with locked line ends, and the defaults (LT lazy, free line ends) given the lines.
  um::DecimateOptions exact = linesOptions(s, 0.05);
  exact.cost = um::DecimateCost::LindstromTurk;
  exact.ltTwoRing = true;
  um::DecimateOptions defaults;
  EXPECT_EQ(defaults.cost, um::DecimateCost::LindstromTurk);
  EXPECT_FALSE(defaults.ltTwoRing);
  EXPECT_EQ(defaults.penalty, um::FeaturePenalty::Lines);
  EXPECT_FALSE(defaults.lockLineEnds);
  defaults.featureEdges = s.creases;
  defaults.targetReduction = 0.95;
  for (const um::DecimateOptions* opt : { &exact, &defaults })
  {
    SCOPED_TRACE(opt == &exact ? "exact LT, line ends locked" : "defaults");
    const um::DecimateResult r = um::decimate(s.mesh, *opt);
    const um::TriangleMesh& out = r.mesh;
    EXPECT_LT(out.triangles.size(), s.mesh.triangles.size() / 10);
    EXPECT_EQ(umtest::edgeStats(out).nonManifold, 0u);
    EXPECT_EQ(umtest::orientationConflicts(out), 0u);
    EXPECT_GT(r.lineCorners, 0u);
    std::set<std::int32_t> kept;
    for (std::size_t i = 0; i < out.points.size(); ++i)
      if (r.sourceA[i] == r.sourceB[i] && out.points[i] == s.mesh.points[r.sourceA[i]])
        kept.insert(r.sourceA[i]);
    // Junctions always stay; line ends only when locked.
    for (std::size_t v = 0; v < s.mesh.points.size(); ++v)
      if (s.degree[v] >= 3 || (opt->lockLineEnds && s.degree[v] == 1))
        EXPECT_TRUE(kept.count(static_cast<std::int32_t>(v))) << "corner " << v << " lost";
    for (std::size_t i = 0; i < out.points.size(); ++i)
    {
      if (s.degree[r.sourceA[i]] == 0)
        continue;
      double best = 1e300;
      for (const auto& e : s.creases)
        best = std::min(
          best, distanceToSegment(out.points[i], s.mesh.points[e[0]], s.mesh.points[e[1]]));
      EXPECT_LE(best, 1e-9 * s.diag) << "output vertex " << i;
    }
    EXPECT_LE(creaseMidpointError(s.mesh, s.creases, out), 1e-9 * s.diag);
  }
}
