// Tests of um::decimate on meshes generated in code. They assert correctness, never time.
#include "umDecimate.h"
#include "umDecimateRecords.h"
#include "umDecimateTestUtil.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>

namespace
{
using um::DecimateOptions;
using um::DecimateResult;
using um::TriangleMesh;
using um::Vec3;

// The collapses' own placements and rules, without the final fit (on by default; it moves
// the output points after the collapses and has its own tests in TestDecimateFit.cxx).
DecimateOptions ruleOptions()
{
  DecimateOptions opt;
  opt.fitIterations = 0;
  return opt;
}

// The defaults until 20 December 2026 (Garland-Heckbert cost, Additive penalty, line ends
// locked): the tests that use it assert properties of that mode (exact corners and planes from
// accumulated quadrics, the penalty on a feature mask, virtual pairs, which Lines refuses), so
// they keep testing it now that the default is Lindstrom-Turk lazy with Lines.
DecimateOptions ghAdditive()
{
  DecimateOptions opt = ruleOptions();
  opt.cost = um::DecimateCost::GarlandHeckbert;
  opt.ltTwoRing = true;
  opt.penalty = um::FeaturePenalty::Additive;
  opt.lockLineEnds = true;
  return opt;
}

bool samePoint(const Vec3& a, const Vec3& b)
{
  return a.x() == b.x() && a.y() == b.y() && a.z() == b.z();
}

using umtest::euler;

void expectClean(const TriangleMesh& m)
{
  std::vector<char> used(m.points.size(), 0);
  for (const auto& t : m.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<std::int32_t>(m.points.size()));
      used[t[k]] = 1;
    }
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
  }
  for (char u : used)
    EXPECT_TRUE(u);
}

void expectSourcesConsistent(const TriangleMesh& in, const DecimateResult& r)
{
  ASSERT_EQ(r.sourceA.size(), r.mesh.points.size());
  ASSERT_EQ(r.sourceB.size(), r.mesh.points.size());
  ASSERT_EQ(r.sourceT.size(), r.mesh.points.size());
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    ASSERT_GE(r.sourceA[i], 0);
    ASSERT_LT(r.sourceA[i], static_cast<std::int32_t>(in.points.size()));
    ASSERT_GE(r.sourceB[i], 0);
    ASSERT_LT(r.sourceB[i], static_cast<std::int32_t>(in.points.size()));
    EXPECT_GE(r.sourceT[i], 0.f);
    EXPECT_LE(r.sourceT[i], 1.f);
    if (r.sourceA[i] == r.sourceB[i] && r.sourceT[i] == 0.f)
      EXPECT_TRUE(samePoint(r.mesh.points[i], in.points[r.sourceA[i]]));
  }
}

// Every locked input vertex is an output vertex at exactly its input position.
void expectLockedKept(
  const TriangleMesh& in, const DecimateResult& r, const std::vector<std::int32_t>& locked)
{
  for (std::int32_t v : locked)
  {
    bool found = false;
    for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
      found = found ||
        (samePoint(r.mesh.points[i], in.points[v]) && r.sourceA[i] == v && r.sourceB[i] == v);
    EXPECT_TRUE(found) << "locked vertex " << v;
  }
}

// Adds uniform noise in [-a, a] to every coordinate (seeded: the same mesh every run).
void jitter(TriangleMesh& m, unsigned seed, double a)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-a, a);
  for (auto& p : m.points)
    p += Vec3(noise(rng), noise(rng), noise(rng));
}

// A mask marking every k-th point.
std::vector<std::uint8_t> everyNth(std::size_t n, std::size_t k)
{
  std::vector<std::uint8_t> mask(n, 0);
  for (std::size_t i = 0; i < n; i += k)
    mask[i] = 1;
  return mask;
}
} // namespace

// The ancestor normals of the flip check are stored in 32 bits; the check reads them back as a
// direction (scaled, for its sign test), which must stay within a few 1e-5 rad of the original.
TEST(Decimate, NormalCodeKeepsDirection)
{
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> dirs = { Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0),
    Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 1, -1e-9), Vec3(-1, 2, -3) };
  for (int i = 0; i < 20000; ++i)
    dirs.emplace_back(g(rng), g(rng), g(rng));
  double worst = 0;
  for (const Vec3& d : dirs)
  {
    const Vec3 n = d.normalized();
    const std::uint32_t code = um::detail::encodeNormal(3.0 * n);
    ASSERT_NE(code, um::detail::kNoNormal);
    const Vec3 back = um::detail::decodeNormalDirection(code);
    ASSERT_GT(back.norm(), 1e4);
    worst = std::max(worst, std::acos(std::min(1.0, back.normalized().dot(n))));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(um::detail::encodeNormal(Vec3::Zero()), um::detail::kNoNormal);
}

TEST(Decimate, CubeToCorners)
{
  const TriangleMesh cube = umtest::subdividedCube(8); // 768 faces, coordinates exact in binary
  DecimateOptions opt = ghAdditive();                  // LT places the corners 1 ulp off
  opt.targetFaces = 12;
  const DecimateResult r = um::decimate(cube, opt);
  expectClean(r.mesh);
  expectSourcesConsistent(cube, r);
  ASSERT_EQ(r.mesh.triangles.size(), 12u);
  ASSERT_EQ(r.mesh.points.size(), 8u);
  std::set<std::array<double, 3>> corners;
  for (const Vec3& p : r.mesh.points)
  {
    for (int a = 0; a < 3; ++a)
      EXPECT_TRUE(p[a] == 1.0 || p[a] == -1.0) << p.transpose();
    corners.insert({ p.x(), p.y(), p.z() });
  }
  EXPECT_EQ(corners.size(), 8u);
  EXPECT_EQ(umtest::edgeStats(r.mesh).boundary, 0u);
  EXPECT_EQ(umtest::edgeStats(r.mesh).nonManifold, 0u);
  EXPECT_EQ(umtest::orientationConflicts(r.mesh), 0u);
  // Outward normals, each face lies in a cube face.
  for (const auto& t : r.mesh.triangles)
  {
    const Vec3 n = umtest::faceNormal(r.mesh, t);
    const Vec3 c = (r.mesh.points[t[0]] + r.mesh.points[t[1]] + r.mesh.points[t[2]]) / 3.0;
    EXPECT_GT(n.dot(c), 0.0);
    int axis;
    n.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(std::abs(n[axis]), n.norm(), 1e-12);
  }
}

// The boundary search runs with the initial costs, or before them when virtual pairs need the
// boundary locks first. Both must give the same quadrics and costs: the mean vertex cost (of the
// edges only, so independent of the virtual pairs, of which a distance this small finds none)
// is compared bit for bit, on a bumpy grid (its border) with a hole (a second border).
TEST(Decimate, BoundarySearchSameWithAndWithoutVirtualPairs)
{
  TriangleMesh g = umtest::grid(
    40, 40, 1.0, 1.0, [](double x, double y) { return 0.2 * std::sin(7 * x) * std::cos(4 * y); });
  std::vector<um::Tri> kept;
  for (const um::Tri& t : g.triangles)
  {
    const Vec3 c = (g.points[t[0]] + g.points[t[1]] + g.points[t[2]]) / 3.0;
    if ((c.head<2>() - Eigen::Vector2d(0.4, 0.6)).norm() > 0.15)
      kept.push_back(t);
  }
  g.triangles = kept;
  for (const bool constraints : { true, false })
    for (const bool lock : { false, true })
    {
      SCOPED_TRACE(std::string("constraints ") + (constraints ? "on" : "off") + ", lock " +
        (lock ? "on" : "off"));
      DecimateOptions opt = ghAdditive(); // virtual pairs: not with Lines
      opt.targetReduction = 0.5;
      opt.boundaryConstraints = constraints;
      opt.lockBoundary = lock;
      opt.preventNonManifold = false; // required with virtual pairs
      opt.preserveTopology = false;
      const DecimateResult a = um::decimate(g, opt);
      opt.virtualPairDistance = 1e-9;
      const DecimateResult b = um::decimate(g, opt);
      EXPECT_EQ(b.virtualPairs, 0u);
      EXPECT_GT(a.meanVertexCost, 0.0);
      EXPECT_EQ(a.meanVertexCost, b.meanVertexCost);
    }
}

TEST(Decimate, PlanarGridKeepsBoundary)
{
  const int n = 24;
  const TriangleMesh g = umtest::grid(n, n, 3.0, 2.0, [](double, double) { return 0.0; });
  for (const bool quality : { true, false })
  {
    DecimateOptions opt = ghAdditive(); // maxError in GH units (squared distance)
    opt.targetFaces = 2;
    opt.maxError = 1e-12; // only collapses that do not change the shape
    if (!quality)
      opt.minTriangleQuality = 0;
    const DecimateResult r = um::decimate(g, opt);
    expectClean(r.mesh);
    expectSourcesConsistent(g, r);
    EXPECT_LE(r.mesh.triangles.size(), quality ? g.triangles.size() / 20 : 4u)
      << "quality check " << quality;
    // The four corners exactly.
    for (const Vec3 c : { Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 2, 0), Vec3(0, 2, 0) })
    {
      bool found = false;
      for (const Vec3& p : r.mesh.points)
        found = found || samePoint(p, c);
      EXPECT_TRUE(found) << c.transpose();
    }
    const auto st = umtest::edgeStats(r.mesh);
    EXPECT_EQ(st.nonManifold, 0u);
    // Boundary vertices stay on the boundary lines; with no quality limit, every vertex does.
    std::set<std::int32_t> bv;
    {
      std::map<std::uint64_t, int> cnt;
      for (const auto& t : r.mesh.triangles)
        for (int k = 0; k < 3; ++k)
          ++cnt[umtest::edgeKey(t[k], t[(k + 1) % 3])];
      for (const auto& [k, c] : cnt)
        if (c == 1)
        {
          bv.insert(static_cast<std::int32_t>(k >> 32));
          bv.insert(static_cast<std::int32_t>(k & 0xffffffffu));
        }
    }
    for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    {
      const Vec3& p = r.mesh.points[i];
      EXPECT_EQ(p.z(), 0.0);
      const bool onBoundary = p.x() == 0.0 || p.x() == 3.0 || p.y() == 0.0 || p.y() == 2.0;
      if (bv.count(static_cast<std::int32_t>(i)) || !quality)
        EXPECT_TRUE(onBoundary) << p.transpose();
    }
    // Area is preserved: the boundary polygon is the rectangle; no flips.
    double area = 0;
    for (const auto& t : r.mesh.triangles)
    {
      const Vec3 nn = umtest::faceNormal(r.mesh, t);
      EXPECT_GT(nn.z(), 0.0);
      area += 0.5 * nn.norm();
    }
    EXPECT_NEAR(area, 6.0, 1e-9);
    EXPECT_EQ(euler(r.mesh), 1);
  }
}

TEST(Decimate, SphereStaysClosedManifold)
{
  const TriangleMesh s = umtest::icosphere(5); // 20480 faces
  for (const int partitions : { 1, 6 })
  {
    SCOPED_TRACE("partitions " + std::to_string(partitions));
    DecimateOptions opt = ruleOptions();
    opt.partitions = partitions;
    opt.targetReduction = 0.99;
    const DecimateResult r = um::decimate(s, opt);
    expectClean(r.mesh);
    expectSourcesConsistent(s, r);
    const std::size_t target = static_cast<std::size_t>(std::ceil(s.triangles.size() * 0.01));
    EXPECT_LE(r.mesh.triangles.size(), target);
    EXPECT_GE(r.mesh.triangles.size() + 2, target);
    const auto st = umtest::edgeStats(r.mesh);
    EXPECT_EQ(st.boundary, 0u);
    EXPECT_EQ(st.nonManifold, 0u);
    EXPECT_EQ(umtest::orientationConflicts(r.mesh), 0u);
    EXPECT_EQ(euler(r.mesh), euler(s));
    EXPECT_EQ(euler(r.mesh), 2);
    for (const auto& t : r.mesh.triangles)
    {
      const Vec3 c = (r.mesh.points[t[0]] + r.mesh.points[t[1]] + r.mesh.points[t[2]]) / 3.0;
      EXPECT_GT(umtest::faceNormal(r.mesh, t).normalized().dot(c.normalized()), 0.5);
    }
    for (const Vec3& p : r.mesh.points)
      EXPECT_NEAR(p.norm(), 1.0, 0.05);
  }
}

// Nothing can collapse: the queues (the global one, and each lane's in the parallel phase) are
// empty, and the mesh comes back whole.
TEST(Decimate, AllLockedGivesInputBack)
{
  const TriangleMesh g = umtest::grid(40, 40, 1.0, 1.0, [](double x, double y) { return x * y; });
  for (const int partitions : { 1, 4 })
  {
    SCOPED_TRACE("partitions " + std::to_string(partitions));
    DecimateOptions opt = ruleOptions();
    opt.targetReduction = 0.9;
    opt.partitions = partitions;
    opt.lockedMask.assign(g.points.size(), 1);
    const DecimateResult r = um::decimate(g, opt);
    EXPECT_EQ(r.collapses, 0u);
    EXPECT_TRUE(r.targetNotReached);
    EXPECT_EQ(r.mesh.triangles.size(), g.triangles.size());
    EXPECT_EQ(r.mesh.points.size(), g.points.size());
  }
}

// A locked vertex never disappears, whatever the safeguards: without them a collapse may remove
// every face of a vertex, here the apex of a lone triangle and of a fin on a grid edge (found by
// fuzzing: both vanished unless both safeguards were on).
TEST(Decimate, LockedVerticesNeverDisappear)
{
  TriangleMesh tri;
  tri.points = { Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0) };
  tri.triangles = { { 0, 1, 2 } };
  TriangleMesh fin = umtest::grid(4, 4, 1.0, 1.0, [](double, double) { return 0.0; });
  const um::Tri t = fin.triangles[10];
  fin.points.push_back(0.5 * (fin.points[t[0]] + fin.points[t[1]]) + Vec3(0, 0, 0.3));
  fin.triangles.push_back({ t[0], t[1], static_cast<std::int32_t>(fin.points.size() - 1) });
  for (const TriangleMesh* m : { &tri, &fin })
    for (const bool manifold : { false, true })
      for (const bool topology : { false, true })
        for (const bool byFeature : { false, true })
        {
          SCOPED_TRACE(std::string(m == &tri ? "triangle" : "grid with fin") +
            (manifold ? ", preventNonManifold" : "") + (topology ? ", preserveTopology" : "") +
            (byFeature ? ", feature mask with Lock" : ", lockedMask"));
          const std::size_t apex = m->points.size() - 1;
          std::vector<std::uint8_t> mask(m->points.size(), 0);
          mask[apex] = 1;
          DecimateOptions opt = ruleOptions();
          opt.targetFaces = 0;
          opt.preventNonManifold = manifold;
          opt.preserveTopology = topology;
          if (byFeature)
          {
            opt.featureMask = mask;
            opt.penalty = um::FeaturePenalty::Lock;
          }
          else
          {
            opt.lockedMask = mask;
          }
          const DecimateResult r = um::decimate(*m, opt);
          bool kept = false;
          for (const Vec3& p : r.mesh.points)
            kept = kept || samePoint(p, m->points[apex]);
          EXPECT_TRUE(kept);
          EXPECT_FALSE(r.mesh.triangles.empty());
        }
}

// Every point at one position: every collapse costs 0 and, without a valence limit, one vertex
// swallowed the others, each collapse next to it re-checking its growing ring (quadratic time,
// found by fuzzing: 8 s for 20k faces). The limit holds on the output, and the decimation still
// reaches its target with a valid mesh.
TEST(Decimate, CoincidentPointsKeepValenceBounded)
{
  TriangleMesh s = umtest::icosphere(4); // 5120 faces
  for (Vec3& p : s.points)
    p = Vec3(0.3, 0.2, 0.1);
  for (const int limit : { 64, 16 })
  {
    SCOPED_TRACE("maxValence " + std::to_string(limit));
    DecimateOptions opt = ruleOptions();
    opt.targetReduction = 0.9;
    opt.maxValence = limit;
    const DecimateResult r = um::decimate(s, opt);
    EXPECT_FALSE(r.targetNotReached);
    EXPECT_GT(r.rejectedValence, 0u);
    std::vector<int> faces(r.mesh.points.size(), 0);
    for (const auto& t : r.mesh.triangles)
      for (const std::int32_t v : t)
        ++faces[v];
    EXPECT_LE(*std::max_element(faces.begin(), faces.end()), limit);
    const auto st = umtest::edgeStats(r.mesh);
    EXPECT_EQ(st.nonManifold, 0u);
  }
}

// Progress stays in [0,1] even when the parallel phase overshoots a target close to the input
// size (found by fuzzing: 1.1625 was reported for 12 faces to remove of 2450 with 8 ranges).
TEST(Decimate, ProgressStaysInRange)
{
  const TriangleMesh g =
    umtest::grid(36, 36, 1.0, 1.0, [](double x, double y) { return 0.01 * (x * x - y); });
  for (const int remove : { 12, 200 })
  {
    DecimateOptions opt = ruleOptions();
    opt.targetFaces = static_cast<long long>(g.triangles.size()) - remove;
    opt.partitions = 8;
    opt.threads = 1;
    double lo = 1, hi = 0;
    opt.progress = [&](double f)
    {
      lo = std::min(lo, f);
      hi = std::max(hi, f);
      return true;
    };
    um::decimate(g, opt);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
    EXPECT_EQ(hi, 1.0);
  }
}

TEST(Decimate, LockedVerticesSurvive)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  TriangleMesh g = umtest::grid(
    30, 30, 1.0, 1.0, [&](double x, double y) { return 0.1 * std::sin(6 * x) * std::cos(5 * y); });
  for (auto& p : g.points)
    p.z() += noise(rng);
  DecimateOptions opt = ruleOptions();
  opt.targetReduction = 0.95;
  opt.lockedMask.assign(g.points.size(), 0);
  std::vector<std::int32_t> locked;
  for (std::size_t i = 0; i < g.points.size(); i += 37)
  {
    opt.lockedMask[i] = 1;
    locked.push_back(static_cast<std::int32_t>(i));
  }
  const DecimateResult r = um::decimate(g, opt);
  expectClean(r.mesh);
  expectSourcesConsistent(g, r);
  expectLockedKept(g, r, locked);
  // Feature vertices in Lock mode behave the same.
  DecimateOptions lockF = ruleOptions();
  lockF.targetReduction = 0.95;
  lockF.featureMask = opt.lockedMask;
  lockF.penalty = um::FeaturePenalty::Lock;
  const DecimateResult r2 = um::decimate(g, lockF);
  for (std::int32_t v : locked)
  {
    bool found = false;
    for (const Vec3& p : r2.mesh.points)
      found = found || samePoint(p, g.points[v]);
    EXPECT_TRUE(found) << "Lock-mode feature vertex " << v;
  }
}

namespace
{
TriangleMesh bumpyGrid(int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.004, 0.004);
  TriangleMesh g = umtest::grid(
    n, n, 1.0, 1.0, [&](double x, double y) { return 0.05 * std::sin(9 * x) * std::sin(7 * y); });
  for (auto& p : g.points)
    p.z() += noise(rng);
  return g;
}

// Fraction of the marked (resp. unmarked) input points still present at their input position.
std::pair<double, double> survival(
  const TriangleMesh& in, const DecimateResult& r, const std::vector<std::uint8_t>& mask)
{
  std::vector<char> kept(in.points.size(), 0);
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    if (r.sourceA[i] == r.sourceB[i] && r.sourceT[i] == 0.f)
      kept[r.sourceA[i]] = 1;
  double a = 0, na = 0, b = 0, nb = 0;
  for (std::size_t v = 0; v < in.points.size(); ++v)
  {
    if (mask[v])
    {
      a += kept[v];
      ++na;
    }
    else
    {
      b += kept[v];
      ++nb;
    }
  }
  return { a / na, b / nb };
}
} // namespace

TEST(Decimate, PenalisedVerticesSurviveMoreOften)
{
  const TriangleMesh g = bumpyGrid(60, 3);
  std::mt19937 rng(11);
  std::vector<std::uint8_t> mask(g.points.size(), 0);
  for (auto& m : mask)
    m = static_cast<std::uint8_t>(rng() & 1u);
  for (um::FeaturePenalty mode :
    { um::FeaturePenalty::Additive, um::FeaturePenalty::Multiplicative })
  {
    DecimateOptions opt = ghAdditive(); // Lines ignores the mask
    opt.targetReduction = 0.6;
    opt.featureMask = mask;
    opt.penalty = mode;
    const DecimateResult r = um::decimate(g, opt);
    expectClean(r.mesh);
    expectSourcesConsistent(g, r);
    EXPECT_GT(r.meanVertexCost, 0.0);
    const auto [feat, plain] = survival(g, r, mask);
    EXPECT_GT(feat, 3.0 * plain) << "mode " << int(mode) << " feature " << feat << " plain "
                                 << plain;
    EXPECT_GT(feat, 0.1) << "mode " << int(mode) << " plain " << plain;
    if (mode == um::FeaturePenalty::Additive)
      EXPECT_GE(r.additivePenalty, r.meanVertexCost); // Current reference: only grows
  }
  // A large additive penalty keeps nearly all feature points while there are other collapses.
  {
    DecimateOptions opt = ghAdditive(); // Lines ignores the mask
    opt.targetReduction = 0.3;
    opt.featureMask = mask;
    opt.penaltyScale = 1e6;
    const DecimateResult r = um::decimate(g, opt);
    const auto [feat, plain] = survival(g, r, mask);
    EXPECT_GT(feat, 0.95) << "plain " << plain;
  }
  // Without a mask, the same halves survive alike.
  DecimateOptions none = ghAdditive();
  none.targetReduction = 0.6;
  const DecimateResult r0 = um::decimate(g, none);
  const auto [a, b] = survival(g, r0, mask);
  EXPECT_LT(std::abs(a - b), 0.05);
}

// UV sphere like vtkSphereSource (thetaResolution nt, phiResolution np): poles + rings.
TriangleMesh uvSphere(int nt, int np)
{
  TriangleMesh m;
  m.points.push_back(Vec3(0, 0, 1));
  for (int j = 1; j < np; ++j)
  {
    const double phi = M_PI * j / np;
    for (int i = 0; i < nt; ++i)
    {
      const double th = 2 * M_PI * i / nt;
      m.points.push_back(
        Vec3(std::sin(phi) * std::cos(th), std::sin(phi) * std::sin(th), std::cos(phi)));
    }
  }
  m.points.push_back(Vec3(0, 0, -1));
  const auto ring = [&](int j, int i) { return 1 + (j - 1) * nt + (i % nt); };
  const int south = static_cast<int>(m.points.size()) - 1;
  for (int i = 0; i < nt; ++i)
  {
    m.triangles.push_back({ 0, ring(1, i), ring(1, i + 1) });
    for (int j = 1; j + 1 < np; ++j)
    {
      m.triangles.push_back({ ring(j, i), ring(j + 1, i), ring(j + 1, i + 1) });
      m.triangles.push_back({ ring(j, i), ring(j + 1, i + 1), ring(j, i + 1) });
    }
    m.triangles.push_back({ ring(np - 1, i), south, ring(np - 1, i + 1) });
  }
  return m;
}

// Output vertices descending (by survival) from marked / unmarked input vertices.
std::pair<std::size_t, std::size_t> markedCounts(
  const DecimateResult& r, const std::vector<std::uint8_t>& mask)
{
  std::size_t a = 0, b = 0;
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    const std::int32_t s = r.sourceT[i] < 0.5f ? r.sourceA[i] : r.sourceB[i];
    (mask[s] ? a : b)++;
  }
  return { a, b };
}

// The measured problem: the input-time additive penalty (thesis eq. 4.5) becomes negligible as the
// quadric costs grow; the Current reference keeps protecting the marked half at a 10% budget.
TEST(Decimate, AdditivePenaltyTracksCurrentCost)
{
  const TriangleMesh s = uvSphere(80, 79); // = vtkSphereSource 80x80
  ASSERT_EQ(s.triangles.size(), 12480u);
  std::vector<std::uint8_t> mask(s.points.size(), 0);
  for (std::size_t v = 0; v < s.points.size(); ++v)
    mask[v] = s.points[v].x() > 0 ? 1 : 0;
  const std::size_t target = static_cast<std::size_t>(std::ceil(s.triangles.size() * 0.1));
  std::map<int, std::pair<std::size_t, std::size_t>> counts;
  struct Case
  {
    um::PenaltyReference ref;
    double scale;
  };
  for (const Case cs :
    { Case{ um::PenaltyReference::Current, 1.0 }, Case{ um::PenaltyReference::Current, 2.0 },
      Case{ um::PenaltyReference::Input, 1.0 }, Case{ um::PenaltyReference::Input, 10.0 } })
  {
    const um::PenaltyReference ref = cs.ref;
    for (const int partitions : { 1, 4 })
    {
      SCOPED_TRACE("reference " + std::to_string(int(ref)) + " scale " + std::to_string(cs.scale) +
        " partitions " + std::to_string(partitions));
      DecimateOptions opt = ruleOptions();
      opt.targetReduction = 0.9;
      opt.featureMask = mask;
      opt.penalty = um::FeaturePenalty::Additive;
      opt.penaltyScale = cs.scale;
      opt.penaltyReference = ref;
      opt.partitions = partitions;
      const DecimateResult r = um::decimate(s, opt);
      expectClean(r.mesh);
      expectSourcesConsistent(s, r);
      EXPECT_FALSE(r.targetNotReached);
      EXPECT_LE(r.mesh.triangles.size(), target);
      EXPECT_GE(r.mesh.triangles.size() + 2, target);
      const auto st = umtest::edgeStats(r.mesh);
      EXPECT_EQ(st.boundary, 0u);
      EXPECT_EQ(st.nonManifold, 0u);
      EXPECT_EQ(umtest::orientationConflicts(r.mesh), 0u);
      EXPECT_EQ(euler(r.mesh), 2);
      EXPECT_GT(r.meanVertexCost, 0.0);
      const auto c = markedCounts(r, mask);
      std::printf("reference %d scale %g partitions %d: marked %zu unmarked %zu, penalty %g "
                  "(input mean vertex cost %g)\n",
        int(ref), cs.scale, partitions, c.first, c.second, r.additivePenalty, r.meanVertexCost);
      if (ref == um::PenaltyReference::Current)
      {
        // Measured (alpha 1/16, 25% penalty steps, area weighting 0.5): scale 1 -> 385/241 (p1),
        // 374/252 (p4); scale 2 -> 571/55 (p1), 584/42 (p4).
        // Scale 1 is not a 3x protection on a sphere: see the header (h^6 cost scaling).
        EXPECT_GE(c.first, (cs.scale >= 2 ? 3.0 : 1.3) * c.second);
        EXPECT_GT(r.additivePenalty, 100 * cs.scale * r.meanVertexCost);
      }
      else
      {
        // Thesis-literal: the constant input-time penalty makes (nearly) no difference.
        EXPECT_DOUBLE_EQ(r.additivePenalty, cs.scale * r.meanVertexCost);
        EXPECT_LT(c.first, 1.2 * c.second);
        EXPECT_GT(c.first, 0.8 * c.second);
      }
    }
  }
}

// The same smooth bumps on [0,1]^2, tessellated twice as finely for x < 0.5 as for x > 0.5
// (2/3 of the grid columns lie in the left half).
TriangleMesh halfFineGrid(int n)
{
  TriangleMesh g = umtest::grid(n, n, 1.0, 1.0, [](double, double) { return 0.0; });
  for (auto& p : g.points)
  {
    const double u = p.x();
    p.x() = u < 2.0 / 3.0 ? 0.75 * u : 0.5 + 1.5 * (u - 2.0 / 3.0);
    p.z() = 0.05 * std::sin(9 * p.x()) * std::sin(7 * p.y());
  }
  return g;
}

TEST(Decimate, AreaWeighting)
{
  const TriangleMesh g = halfFineGrid(60);
  // Output vertices in the finely tessellated half per output vertex in the other half.
  std::map<double, double> ratio;
  for (double w : { 0.0, 0.5, 1.0 })
  {
    SCOPED_TRACE("areaWeighting " + std::to_string(w));
    DecimateOptions opt = ghAdditive(); // areaWeighting weights GH's quadrics only
    opt.targetReduction = 0.9;
    opt.areaWeighting = w;
    const DecimateResult r = um::decimate(g, opt);
    expectClean(r.mesh);
    EXPECT_FALSE(r.targetNotReached);
    EXPECT_GT(r.meanVertexCost, 0.0);
    double left = 0, right = 0;
    for (const Vec3& p : r.mesh.points)
      (p.x() < 0.5 ? left : right) += 1;
    ratio[w] = left / right;
    std::printf("areaWeighting %g: output vertices fine half / coarse half %.3f\n", w, ratio[w]);
  }
  // Area weights make the costs independent of the tessellation, so both halves end up about
  // alike; equal weights per face make the finer half weigh more, so it keeps more vertices.
  // Measured: 0.889 (1), 0.980 (0.5), 1.130 (0).
  EXPECT_NEAR(ratio[1.0], 1.0, 0.15);
  EXPECT_GT(ratio[0.5], ratio[1.0] + 0.045);
  EXPECT_GT(ratio[0.0], ratio[0.5] + 0.075);

  TriangleMesh m = umtest::grid(4, 4, 1, 1, [](double, double) { return 0.0; });
  for (double bad : { -0.1, 1.5, std::numeric_limits<double>::quiet_NaN() })
  {
    DecimateOptions opt = ruleOptions();
    opt.areaWeighting = bad;
    EXPECT_THROW(um::decimate(m, opt), um::Error);
  }
}

TEST(Decimate, TargetFaceCount)
{
  const TriangleMesh g = bumpyGrid(50, 5); // 5000 faces
  for (std::int64_t target : { 4000, 2501, 1000, 333, 50 })
  {
    DecimateOptions opt = ruleOptions();
    opt.targetFaces = target;
    const DecimateResult r = um::decimate(g, opt);
    EXPECT_LE(static_cast<std::int64_t>(r.mesh.triangles.size()), target);
    EXPECT_GE(static_cast<std::int64_t>(r.mesh.triangles.size()), target - 2);
    EXPECT_FALSE(r.targetNotReached);
    EXPECT_EQ(umtest::edgeStats(r.mesh).nonManifold, 0u);
    EXPECT_EQ(euler(r.mesh), 1);
  }
  DecimateOptions red = ruleOptions();
  red.targetReduction = 0.75;
  const DecimateResult r = um::decimate(g, red);
  EXPECT_LE(r.mesh.triangles.size(), 1250u);
  EXPECT_GE(r.mesh.triangles.size(), 1248u);
}

TEST(Decimate, MaxErrorStopsEarly)
{
  const TriangleMesh g = bumpyGrid(40, 9);
  DecimateOptions opt = ruleOptions();
  opt.targetFaces = 0;
  opt.maxError = 0;
  const DecimateResult r = um::decimate(g, opt);
  EXPECT_TRUE(r.targetNotReached);
  EXPECT_GT(r.mesh.triangles.size(), g.triangles.size() / 2);
}

TEST(Decimate, Deterministic)
{
  TriangleMesh s = umtest::icosphere(5);
  jitter(s, 1, 0.003);
  const std::vector<std::uint8_t> mask = everyNth(s.points.size(), 5);
  for (const int partitions : { 1, 4 })
  {
    DecimateOptions opt = ghAdditive(); // with the mask read (Lines ignores it)
    opt.targetReduction = 0.9;
    opt.featureMask = mask;
    opt.partitions = partitions;
    opt.threads = 1;
    const DecimateResult a = um::decimate(s, opt);
    opt.threads = 2;
    const DecimateResult b = um::decimate(s, opt);
    opt.threads = 5;
    const DecimateResult c = um::decimate(s, opt);
    for (const DecimateResult* o : { &b, &c })
    {
      ASSERT_EQ(a.mesh.points.size(), o->mesh.points.size());
      ASSERT_EQ(a.mesh.triangles, o->mesh.triangles);
      for (std::size_t i = 0; i < a.mesh.points.size(); ++i)
        ASSERT_TRUE(samePoint(a.mesh.points[i], o->mesh.points[i]));
      EXPECT_EQ(a.sourceA, o->sourceA);
      EXPECT_EQ(a.sourceB, o->sourceB);
      EXPECT_EQ(a.sourceT, o->sourceT);
      EXPECT_EQ(a.meanVertexCost, o->meanVertexCost);
      EXPECT_EQ(a.additivePenalty, o->additivePenalty); // default: Additive, Current reference
      EXPECT_EQ(a.collapses, o->collapses);
    }
  }
}

TEST(Decimate, BadInputThrows)
{
  DecimateOptions opt = ruleOptions();
  EXPECT_THROW(um::decimate(TriangleMesh{}, opt), um::Error);
  TriangleMesh m = umtest::grid(2, 2, 1, 1, [](double, double) { return 0.0; });
  TriangleMesh nan = m;
  nan.points[3].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(um::decimate(nan, opt), um::Error);
  TriangleMesh inf = m;
  inf.points[1].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(um::decimate(inf, opt), um::Error);
  {
    DecimateOptions negative = ruleOptions();
    negative.maxValence = -1;
    EXPECT_THROW(um::decimate(m, negative), um::Error);
  }
  for (const int rounds : { -1, 101 })
  {
    DecimateOptions fit = ruleOptions();
    fit.fitIterations = rounds;
    EXPECT_THROW(um::decimate(m, fit), um::Error) << rounds;
  }
  {
    DecimateOptions fit = ruleOptions();
    fit.fitIterations = 100;
    EXPECT_NO_THROW(um::decimate(m, fit));
    fit.fitFeatureWeight = -1;
    EXPECT_THROW(um::decimate(m, fit), um::Error);
    fit.fitFeatureWeight = 4;
    fit.fitNormalWeight = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(um::decimate(m, fit), um::Error);
  }
  TriangleMesh bad = m;
  bad.triangles[2][1] = static_cast<std::int32_t>(m.points.size());
  EXPECT_THROW(um::decimate(bad, opt), um::Error);
  bad.triangles[2][1] = -1;
  EXPECT_THROW(um::decimate(bad, opt), um::Error);
  // The triangles are checked in parallel chunks of 65536: the error names the first bad one,
  // whatever its chunk and the number of threads.
  TriangleMesh big = umtest::grid(200, 200, 1, 1, [](double, double) { return 0.0; });
  ASSERT_GT(big.triangles.size(), 75000u);
  big.triangles[75000][0] = -7;
  big.triangles[70001][2] = static_cast<std::int32_t>(big.points.size()) + 3;
  for (const int threads : { 1, 2, 3 })
  {
    DecimateOptions t = ruleOptions();
    t.threads = threads;
    try
    {
      um::decimate(big, t);
      ADD_FAILURE() << "no error with " << threads << " threads";
    }
    catch (const um::Error& e)
    {
      EXPECT_NE(std::string(e.what()).find(
                  "triangle 70001 has point index " + std::to_string(big.points.size() + 3)),
        std::string::npos)
        << e.what();
    }
  }
  DecimateOptions mask = ruleOptions();
  mask.featureMask.assign(m.points.size() + 1, 1);
  EXPECT_THROW(um::decimate(m, mask), um::Error);
  DecimateOptions lock = ruleOptions();
  lock.lockedMask.assign(m.points.size() - 1, 1);
  EXPECT_THROW(um::decimate(m, lock), um::Error);
  DecimateOptions red = ruleOptions();
  red.targetReduction = 1.0;
  EXPECT_THROW(um::decimate(m, red), um::Error);
  TriangleMesh noFaces = m;
  noFaces.triangles.clear();
  EXPECT_THROW(um::decimate(noFaces, opt), um::Error);
  // Huge extents overflow the costs (a sphere of radius 1e18 came back undecimated); a huge
  // offset with a small extent is fine.
  TriangleMesh huge = umtest::icosphere(3);
  for (auto& p : huge.points)
    p *= 1e18;
  EXPECT_THROW(um::decimate(huge, opt), um::Error);
  TriangleMesh far = umtest::icosphere(3);
  for (auto& p : far.points)
    p += Vec3(1e12, -1e12, 1e12);
  const DecimateResult rf = um::decimate(far, opt);
  EXPECT_FALSE(rf.targetNotReached);
  EXPECT_LT(rf.mesh.triangles.size(), far.triangles.size() / 5);
  // Aborting through the progress callback.
  DecimateOptions ab = ruleOptions();
  ab.progress = [](double f) { return f < 0.05; };
  EXPECT_THROW(um::decimate(umtest::icosphere(3), ab), um::Aborted);
}

TEST(Decimate, ChecksCanBeSwitchedOff)
{
  const TriangleMesh g = bumpyGrid(30, 2);
  DecimateOptions opt = ruleOptions();
  opt.targetReduction = 0.9;
  opt.maxNormalDeviationDeg = 0;
  opt.minTriangleQuality = 0;
  opt.boundaryConstraints = false;
  const DecimateResult r = um::decimate(g, opt);
  expectClean(r.mesh);
  EXPECT_EQ(r.rejectedNormal, 0u);
  EXPECT_EQ(r.rejectedQuality, 0u);
  EXPECT_LE(r.mesh.triangles.size(), static_cast<std::size_t>(std::ceil(0.1 * g.triangles.size())));
}

TEST(Decimate, LockBoundaryKeepsAllBoundaryPoints)
{
  const TriangleMesh g = bumpyGrid(20, 4);
  DecimateOptions opt = ruleOptions();
  opt.targetReduction = 0.9;
  opt.lockBoundary = true;
  const DecimateResult r = um::decimate(g, opt);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    const Vec3& p = r.mesh.points[i];
    if (p.x() == 0.0 || p.x() == 1.0 || p.y() == 0.0 || p.y() == 1.0)
      ++kept;
  }
  EXPECT_EQ(kept, 80u); // 4 * 20 boundary points of the 21 x 21 grid
}

TEST(Decimate, PointDataSourcesInterpolate)
{
  const TriangleMesh g = bumpyGrid(40, 8);
  // partitions 4: the sources go through the compaction after round 1 of the parallel phase
  for (const int partitions : { 1, 4 })
  {
    SCOPED_TRACE("partitions " + std::to_string(partitions));
    DecimateOptions opt = ruleOptions();
    opt.targetReduction = 0.9;
    opt.partitions = partitions;
    const DecimateResult r = um::decimate(g, opt);
    expectSourcesConsistent(g, r);
    std::size_t moved = 0;
    const double h = 1.0 / 40;
    for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    {
      const Vec3 lerp = (1.0 - r.sourceT[i]) * g.points[r.sourceA[i]] +
        static_cast<double>(r.sourceT[i]) * g.points[r.sourceB[i]];
      EXPECT_LT((r.mesh.points[i] - lerp).norm(), 4 * h) << i;
      moved += r.sourceA[i] != r.sourceB[i];
    }
    EXPECT_GT(moved, 0u);
  }
}

TEST(Decimate, DegenerateAndUnreferencedInput)
{
  TriangleMesh g = bumpyGrid(20, 6);
  const std::size_t faces = g.triangles.size();
  g.triangles.push_back({ 3, 3, 4 });   // repeated index: ignored
  g.points.emplace_back(5.0, 5.0, 5.0); // unreferenced: dropped
  g.triangles.push_back({ 0, 1, 21 });  // duplicates an existing face's vertices
  DecimateOptions opt = ruleOptions();
  opt.targetFaces = static_cast<std::int64_t>(faces / 4);
  const DecimateResult r = um::decimate(g, opt);
  expectClean(r.mesh);
  expectSourcesConsistent(g, r);
  for (const Vec3& p : r.mesh.points)
    EXPECT_FALSE(p.x() == 5.0 && p.y() == 5.0);
  EXPECT_LE(r.mesh.triangles.size(), faces / 4);
}

// Poisson meshes have a few hundred zero-area triangles (mostly two coincident vertices). They
// have no normal; while the normal check compared against it, every collapse whose ring held
// one was refused and 16 of the 61 in this mesh reached its 10% output (90 of 343 in d11).
TEST(Decimate, ZeroAreaInputFacesDoNotSurvive)
{
  const char* shared = std::getenv("URBANMESH_SHARED");
  const std::string path =
    std::string(shared ? shared : "") + "/data/meshes/ahn3_02533_poisson_d10.ply";
  if (!shared || !std::ifstream(path))
    GTEST_SKIP() << "shared data not found: " << path;
  const TriangleMesh g = umtest::readPly(path);
  auto zeroArea = [](const TriangleMesh& m)
  {
    std::size_t n = 0;
    for (const auto& t : m.triangles)
    {
      const Vec3 a = m.points[t[1]] - m.points[t[0]], b = m.points[t[2]] - m.points[t[0]];
      if (a.cross(b).squaredNorm() <= 1e-24 * a.squaredNorm() * b.squaredNorm() ||
        a.cross(b).squaredNorm() == 0)
        ++n;
    }
    return n;
  };
  ASSERT_GE(zeroArea(g), 40u);
  DecimateOptions opt = ruleOptions();
  opt.targetReduction = 0.9;
  const DecimateResult r = um::decimate(g, opt);
  expectClean(r.mesh);
  EXPECT_EQ(zeroArea(r.mesh), 0u);
  const auto st = umtest::edgeStats(r.mesh);
  EXPECT_EQ(st.nonManifold, 0u);
  EXPECT_EQ(umtest::orientationConflicts(r.mesh), 0u);
}

TEST(Decimate, NonManifoldInputDoesNotGetWorse)
{
  // Two grids sharing their first row of cells' edge line, plus a fin on one edge.
  TriangleMesh g = bumpyGrid(16, 1);
  const auto n0 = static_cast<std::int32_t>(g.points.size());
  const std::int32_t a = 8, b = 9; // an interior edge (i=8..9, j=0) on the boundary row
  g.points.emplace_back(8.5 / 16, 0.0, 0.3);
  g.triangles.push_back({ a, b, n0 });
  g.points.emplace_back(8.5 / 16, 0.0, -0.3);
  g.triangles.push_back({ b, a, n0 + 1 }); // edge a-b now has 3 faces
  const auto before = umtest::edgeStats(g);
  ASSERT_GE(before.nonManifold, 1u);
  DecimateOptions opt = ruleOptions();
  opt.targetReduction = 0.8;
  const DecimateResult r = um::decimate(g, opt);
  expectClean(r.mesh);
  EXPECT_LE(umtest::edgeStats(r.mesh).nonManifold, before.nonManifold);
  EXPECT_LT(r.mesh.triangles.size(), g.triangles.size() / 2);
}

namespace
{
// Two cubes [-1,1]^3, each face a 4 x 4 grid (spacing 0.5), the second shifted by 2 + gap
// along x: two closed components whose facing sides (x = 1 and x = 1 + gap) are `gap` apart.
TriangleMesh twoCubes(double gap)
{
  TriangleMesh a = umtest::subdividedCube(4);
  const TriangleMesh b = a;
  const auto n = static_cast<std::int32_t>(a.points.size());
  for (const Vec3& p : b.points)
    a.points.push_back(p + Vec3(2.0 + gap, 0, 0));
  for (const auto& t : b.triangles)
    a.triangles.push_back({ t[0] + n, t[1] + n, t[2] + n });
  return a;
}

// Connected components (through shared vertices) of the faces of m.
std::size_t components(const TriangleMesh& m)
{
  std::vector<std::int32_t> up(m.points.size());
  for (std::size_t i = 0; i < up.size(); ++i)
    up[i] = static_cast<std::int32_t>(i);
  auto find = [&](std::int32_t x)
  {
    while (up[x] != x)
      x = up[x] = up[up[x]];
    return x;
  };
  for (const auto& t : m.triangles)
  {
    up[find(t[1])] = find(t[0]);
    up[find(t[2])] = find(t[0]);
  }
  std::set<std::int32_t> roots;
  for (const auto& t : m.triangles)
    roots.insert(find(t[0]));
  return roots.size();
}

DecimateOptions virtualOptions(double t)
{
  DecimateOptions opt = ghAdditive(); // Lines refuses virtual pairs
  opt.virtualPairDistance = t;
  opt.preventNonManifold = false;
  opt.preserveTopology = false;
  // Below 24 faces (the two 12-face cubes, reached by zero-cost collapses on the flat sides)
  // only the virtual pairs of the facing corners are cheap.
  opt.targetFaces = 20;
  return opt;
}

void expectSame(const DecimateResult& a, const DecimateResult& b)
{
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  for (std::size_t i = 0; i < a.mesh.points.size(); ++i)
    ASSERT_TRUE(samePoint(a.mesh.points[i], b.mesh.points[i])) << i;
  EXPECT_EQ(a.sourceA, b.sourceA);
  EXPECT_EQ(a.sourceB, b.sourceB);
  EXPECT_EQ(a.sourceT, b.sourceT);
  EXPECT_EQ(a.collapses, b.collapses);
}
} // namespace

TEST(Decimate, VirtualPairsNeedSafeguardsOff)
{
  const TriangleMesh g = twoCubes(0.1);
  DecimateOptions opt = ghAdditive(); // Lines refuses virtual pairs
  opt.virtualPairDistance = 0.15;
  EXPECT_THROW(um::decimate(g, opt), um::Error); // both on (defaults)
  opt.preventNonManifold = false;
  EXPECT_THROW(um::decimate(g, opt), um::Error);
  opt.preventNonManifold = true;
  opt.preserveTopology = false;
  EXPECT_THROW(um::decimate(g, opt), um::Error);
  try
  {
    um::decimate(g, opt);
  }
  catch (const um::Error& e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find("preventNonManifold"), std::string::npos) << what;
    EXPECT_NE(what.find("preserveTopology"), std::string::npos) << what;
  }
  opt.preventNonManifold = false;
  EXPECT_NO_THROW(um::decimate(g, opt));
  opt.virtualPairDistance = std::numeric_limits<double>::infinity();
  EXPECT_THROW(um::decimate(g, opt), um::Error);
  // Memory cap: every vertex paired with every other one.
  opt.virtualPairDistance = 10;
  EXPECT_THROW(um::decimate(g, opt), um::Error);
}

TEST(Decimate, VirtualPairsEndWithLazyLindstromTurk)
{
  // The lazy LT re-key used to update the faces' cached costs only, so a virtual pair kept its
  // stale lower cost and was popped again forever: the run must end and join the parts.
  const TriangleMesh g = twoCubes(0.1);
  DecimateOptions o = virtualOptions(0.15);
  o.cost = um::DecimateCost::LindstromTurk;
  o.ltTwoRing = false;
  const DecimateResult r = um::decimate(g, o);
  expectClean(r.mesh);
  expectSourcesConsistent(g, r);
  EXPECT_EQ(r.mesh.triangles.size(), 20u);
  EXPECT_GT(r.virtualCollapses, 0u);
  EXPECT_EQ(components(r.mesh), 1u);
}

TEST(Decimate, VirtualPairsJoinSeparateParts)
{
  const TriangleMesh g = twoCubes(0.1);
  ASSERT_EQ(components(g), 2u);
  const DecimateResult r = um::decimate(g, virtualOptions(0.15));
  expectClean(r.mesh);
  expectSourcesConsistent(g, r);
  EXPECT_EQ(r.mesh.triangles.size(), 20u);
  EXPECT_EQ(r.virtualPairs, 25u); // the facing 5 x 5 grids, point to point (diagonals: 0.51)
  EXPECT_GT(r.virtualCollapses, 0u);
  EXPECT_EQ(components(r.mesh), 1u);
  // Some output vertex has faces on both sides of the gap.
  bool both = false;
  for (std::size_t v = 0; v < r.mesh.points.size() && !both; ++v)
  {
    bool left = false, right = false;
    for (const auto& t : r.mesh.triangles)
    {
      if (t[0] != static_cast<std::int32_t>(v) && t[1] != static_cast<std::int32_t>(v) &&
        t[2] != static_cast<std::int32_t>(v))
        continue;
      const Vec3 c = (r.mesh.points[t[0]] + r.mesh.points[t[1]] + r.mesh.points[t[2]]) / 3.0;
      left = left || c.x() < 1.0; // strictly inside the left cube's side of the gap
      right = right || c.x() > 1.1;
    }
    both = left && right;
  }
  EXPECT_TRUE(both);

  // Without virtual pairs, or with a distance below the gap, the parts stay separate (and the
  // output is that of the edge-only decimation).
  const DecimateResult e = um::decimate(g, virtualOptions(0));
  EXPECT_EQ(components(e.mesh), 2u);
  EXPECT_EQ(e.virtualPairs, 0u);
  const DecimateResult s = um::decimate(g, virtualOptions(0.05));
  EXPECT_EQ(s.virtualPairs, 0u);
  EXPECT_EQ(components(s.mesh), 2u);
  expectSame(e, s);
}

TEST(Decimate, VirtualPairsDeterministic)
{
  TriangleMesh g = twoCubes(0.1);
  jitter(g, 5, 0.01);
  const std::vector<std::uint8_t> mask = everyNth(g.points.size(), 7);
  DecimateOptions opt = virtualOptions(0.6); // also the diagonals across the gap
  opt.targetFaces = -1;
  opt.targetReduction = 0.9;
  opt.featureMask = mask;
  opt.threads = 1;
  const DecimateResult a = um::decimate(g, opt);
  EXPECT_GT(a.virtualPairs, 25u);
  EXPECT_GT(a.virtualCollapses, 0u);
  opt.threads = 2;
  const DecimateResult b = um::decimate(g, opt);
  expectSame(a, b);
  EXPECT_EQ(a.virtualPairs, b.virtualPairs);
  EXPECT_EQ(a.virtualCollapses, b.virtualCollapses);
  opt.partitions = 4; // ignored with virtual pairs
  const DecimateResult c = um::decimate(g, opt);
  expectSame(a, c);
}

TEST(Decimate, VirtualPairsKeepLockedVerticesExact)
{
  const TriangleMesh g = twoCubes(0.1);
  const std::size_t half = g.points.size() / 2;
  // Lock the facing side of the left cube: virtual pairs collapse onto their locked end.
  DecimateOptions opt = virtualOptions(0.15);
  opt.lockedMask.assign(g.points.size(), 0);
  std::vector<std::int32_t> locked;
  for (std::size_t v = 0; v < half; ++v)
    if (g.points[v].x() == 1.0)
    {
      opt.lockedMask[v] = 1;
      locked.push_back(static_cast<std::int32_t>(v));
    }
  ASSERT_EQ(locked.size(), 25u);
  const DecimateResult r = um::decimate(g, opt);
  expectClean(r.mesh);
  EXPECT_EQ(r.virtualPairs, 25u);
  EXPECT_GT(r.virtualCollapses, 0u);
  EXPECT_EQ(components(r.mesh), 1u);
  expectLockedKept(g, r, locked);
  // Lock the facing side of the right cube too: two locked vertices never merge, so there is
  // no candidate left and the parts stay separate.
  for (std::size_t v = half; v < g.points.size(); ++v)
    if (g.points[v].x() == 1.1)
      opt.lockedMask[v] = 1;
  const DecimateResult r2 = um::decimate(g, opt);
  EXPECT_EQ(r2.virtualPairs, 0u);
  EXPECT_EQ(components(r2.mesh), 2u);
}

TEST(Decimate, VirtualPairsWeldCoincidentVertices)
{
  // A bumpy grid cut along the column i = 10 into two halves that do not share their seam
  // vertices (an unwelded mesh): a tiny distance welds the 21 coincident pairs first (they cost
  // 0) and the result is one component.
  const int n = 20;
  TriangleMesh g = bumpyGrid(n, 9);
  std::vector<std::int32_t> copy(g.points.size(), -1);
  for (int j = 0; j <= n; ++j)
  {
    const std::int32_t v = j * (n + 1) + n / 2;
    copy[v] = static_cast<std::int32_t>(g.points.size());
    g.points.push_back(g.points[v]);
  }
  for (auto& t : g.triangles)
  {
    const Vec3 c = (g.points[t[0]] + g.points[t[1]] + g.points[t[2]]) / 3.0;
    if (c.x() > 0.5)
      for (auto& v : t)
        if (copy[v] >= 0)
          v = copy[v];
  }
  ASSERT_EQ(components(g), 2u);
  DecimateOptions opt = virtualOptions(1e-9);
  opt.targetFaces = -1;
  opt.targetReduction = 0.5;
  const DecimateResult r = um::decimate(g, opt);
  expectClean(r.mesh);
  expectSourcesConsistent(g, r);
  EXPECT_EQ(r.virtualPairs, 21u);
  EXPECT_EQ(r.virtualCollapses, 21u);
  EXPECT_EQ(components(r.mesh), 1u);
  EXPECT_EQ(umtest::edgeStats(r.mesh).nonManifold, 0u);
}
