#include "umFeatureLines.h"
#include "umFeatureLinesTestMeshes.h"
#include "umStructureTensorFeatures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <map>
#include <set>

namespace
{
using um::Vec3;
using umtest::Segment;

struct LineScore
{
  double coverage = 0;    ///< share of crease samples (every h/2) with a line edge within tol
  double worstCrease = 1; ///< the same, for the worst crease longer than 5 h
  double precision = 0;   ///< share of line edges whose midpoint is within tol of a crease
  std::size_t edges = 0, lines = 0, corners = 0;
};

double pointSegment(const Vec3& p, const Vec3& a, const Vec3& b)
{
  return umtest::distanceToSegment(p, Segment{ a, b });
}

LineScore score(const um::FeatureLineResult& r, const std::vector<Vec3>& pts,
  const std::vector<Segment>& creases, double h, double tol)
{
  LineScore s;
  s.edges = r.edges.size();
  s.lines = r.lines.size();
  s.corners = static_cast<std::size_t>(std::count(r.isCorner.begin(), r.isCorner.end(), 1));
  std::size_t near = 0;
  for (const auto& e : r.edges)
  {
    near += umtest::distanceToCreases(0.5 * (pts[e[0]] + pts[e[1]]), creases) <= tol ? 1 : 0;
  }
  s.precision = r.edges.empty() ? 0 : double(near) / r.edges.size();
  std::size_t samples = 0, covered = 0;
  for (const Segment& c : creases)
  {
    const int m = std::max(1, int(std::lround((c.b - c.a).norm() / (0.5 * h))));
    std::size_t cs = 0, cc = 0;
    for (int t = 0; t <= m; ++t)
    {
      const Vec3 q = c.a + (c.b - c.a) * (double(t) / m);
      ++cs;
      for (const auto& e : r.edges)
      {
        if (pointSegment(q, pts[e[0]], pts[e[1]]) <= tol)
        {
          ++cc;
          break;
        }
      }
    }
    samples += cs;
    covered += cc;
    if ((c.b - c.a).norm() > 5 * h)
      s.worstCrease = std::min(s.worstCrease, double(cc) / cs);
  }
  s.coverage = samples ? double(covered) / samples : 0;
  return s;
}

/// Share of the given corners with a corner vertex within tol.
double cornersFound(const um::FeatureLineResult& r, const std::vector<Vec3>& pts,
  const std::vector<Vec3>& corners, double tol)
{
  std::size_t found = 0;
  for (const Vec3& c : corners)
  {
    for (std::size_t v = 0; v < pts.size(); ++v)
    {
      if (r.isCorner[v] && (pts[v] - c).norm() <= tol)
      {
        ++found;
        break;
      }
    }
  }
  return corners.empty() ? 1 : double(found) / corners.size();
}

/// The structural contract: every edge is a mesh edge, listed once, lines are chains of their
/// edges, no face has all three edges on lines, line ends are corners.
void expectWellFormed(const um::FeatureLineResult& r, const um::TriangleMesh& m)
{
  std::set<std::pair<int, int>> meshEdges, lineEdges;
  for (const um::Tri& t : m.triangles)
    for (int a = 0; a < 3; ++a)
      meshEdges.emplace(std::min(t[a], t[(a + 1) % 3]), std::max(t[a], t[(a + 1) % 3]));
  ASSERT_EQ(r.edges.size(), r.edgeLine.size());
  for (const auto& e : r.edges)
  {
    const std::pair<int, int> k(std::min(e[0], e[1]), std::max(e[0], e[1]));
    EXPECT_TRUE(meshEdges.count(k)) << "not a mesh edge " << e[0] << "-" << e[1];
    EXPECT_TRUE(lineEdges.insert(k).second) << "edge listed twice " << e[0] << "-" << e[1];
  }
  std::size_t k = 0;
  for (std::size_t l = 0; l < r.lines.size(); ++l)
  {
    const auto& line = r.lines[l];
    ASSERT_GE(line.size(), 2u);
    EXPECT_TRUE(r.isCorner[line.front()] || line.front() == line.back()) << "line " << l;
    EXPECT_TRUE(r.isCorner[line.back()] || line.front() == line.back()) << "line " << l;
    for (std::size_t i = 0; i + 1 < line.size(); ++i, ++k)
    {
      ASSERT_LT(k, r.edges.size());
      EXPECT_EQ(r.edges[k][0], line[i]);
      EXPECT_EQ(r.edges[k][1], line[i + 1]);
      EXPECT_EQ(r.edgeLine[k], std::int32_t(l));
    }
  }
  EXPECT_EQ(k, r.edges.size());
  std::size_t fullFaces = 0;
  for (const um::Tri& t : m.triangles)
  {
    int on = 0;
    for (int a = 0; a < 3; ++a)
      on +=
        lineEdges.count({ std::min(t[a], t[(a + 1) % 3]), std::max(t[a], t[(a + 1) % 3]) }) ? 1 : 0;
    fullFaces += on == 3 ? 1 : 0;
  }
  EXPECT_EQ(fullFaces, 0u) << "faces with three line edges (a line two edges wide)";
}

/// Vertices with three or more line edges.
std::size_t junctions(const um::FeatureLineResult& r)
{
  std::map<int, int> degree;
  for (const auto& e : r.edges)
  {
    ++degree[e[0]];
    ++degree[e[1]];
  }
  std::size_t j = 0;
  for (const auto& d : degree)
    j += d.second >= 3 ? 1 : 0;
  return j;
}

um::FeatureLineResult linesOf(
  const um::TriangleMesh& m, const um::FeatureLineOptions& o = {}, bool detectorMask = true)
{
  std::vector<std::uint8_t> mask;
  if (detectorMask)
  {
    mask = um::computeStructureTensorFeatures(m.points).featureClass;
  }
  return um::extractFeatureLines(m.points, m.triangles, mask, o);
}

/// With UM_FEATURE_LINES_DUMP=<folder> set: <folder>/<name>_mesh.vtk (mesh, crease angle,
/// corners) and <folder>/<name>_lines.vtk (the polylines), legacy VTK, to look at a failure.
void dump(const std::string& name, const um::TriangleMesh& m, const um::FeatureLineResult& r)
{
  const char* dir = std::getenv("UM_FEATURE_LINES_DUMP");
  if (!dir)
    return;
  auto header = [&](std::ofstream& f)
  {
    f << "# vtk DataFile Version 3.0\n"
      << name << "\nASCII\nDATASET POLYDATA\nPOINTS " << m.points.size() << " double\n";
    for (const Vec3& p : m.points)
      f << p[0] << " " << p[1] << " " << p[2] << "\n";
  };
  std::ofstream mesh(std::string(dir) + "/" + name + "_mesh.vtk");
  header(mesh);
  mesh << "POLYGONS " << m.triangles.size() << " " << 4 * m.triangles.size() << "\n";
  for (const um::Tri& t : m.triangles)
    mesh << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  mesh << "POINT_DATA " << m.points.size()
       << "\nSCALARS CreaseAngle float 1\nLOOKUP_TABLE default\n";
  for (float a : r.creaseAngle)
    mesh << a << "\n";
  mesh << "SCALARS IsCorner int 1\nLOOKUP_TABLE default\n";
  for (auto c : r.isCorner)
    mesh << int(c) << "\n";
  std::ofstream lines(std::string(dir) + "/" + name + "_lines.vtk");
  header(lines);
  std::size_t total = 0;
  for (const auto& l : r.lines)
    total += l.size() + 1;
  lines << "LINES " << r.lines.size() << " " << total << "\n";
  for (const auto& l : r.lines)
  {
    lines << l.size();
    for (auto v : l)
      lines << " " << v;
    lines << "\n";
  }
  lines << "CELL_DATA " << r.lines.size()
        << "\nSCALARS FeatureLineId int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < r.lines.size(); ++i)
    lines << i << "\n";
}

void print(const char* name, const LineScore& s, const um::FeatureLineResult& r)
{
  std::printf("[%s] h=%.4g candidates %zu -> edges %zu lines %zu corners %zu junctions %zu: "
              "coverage %.3f (worst crease %.3f) precision %.3f\n",
    name, r.spacing, r.candidateVertices, s.edges, s.lines, s.corners, junctions(r), s.coverage,
    s.worstCrease, s.precision);
}
} // namespace

// Exact creases on mesh edges: the lines must lie on them and cover them.
TEST(FeatureLines, BoxWithWindowsExact)
{
  const umtest::BoxWithWindows b = umtest::makeBoxWithWindows();
  const um::FeatureLineResult r = linesOf(b.mesh);
  const LineScore s = score(r, b.mesh.points, b.creases, b.h, 0.5 * b.h);
  print("box exact", s, r);
  dump("box_exact", b.mesh, r);
  expectWellFormed(r, b.mesh);
  EXPECT_GE(s.coverage, 0.9);
  EXPECT_GE(s.worstCrease, 0.75);
  EXPECT_GE(s.precision, 0.97);
  EXPECT_EQ(cornersFound(r, b.mesh.points, b.boxCorners, 1.5 * b.h), 1.0);
  const double windows = cornersFound(r, b.mesh.points, b.windowCorners, 1.5 * b.h);
  std::printf("[box exact] window corners found %.3f\n", windows);
  EXPECT_GE(windows, 0.9);
}

// Creases rounded over one or two edges and normal noise of 5% h, as on a Poisson mesh.
TEST(FeatureLines, BoxWithWindowsRoundedNoisy)
{
  umtest::BoxWithWindows b = umtest::makeBoxWithWindows();
  umtest::roundAndRoughen(b.mesh, b.h, 2, 0.05);
  const um::FeatureLineResult r = linesOf(b.mesh);
  const LineScore s = score(r, b.mesh.points, b.creases, b.h, 1.0 * b.h);
  print("box rounded+noisy", s, r);
  dump("box_rounded", b.mesh, r);
  expectWellFormed(r, b.mesh);
  EXPECT_GE(s.coverage, 0.92);
  EXPECT_GE(s.precision, 0.97);
  // The smoothing itself pulls the box corners inwards (by up to about h).
  for (double tol : { 1.5, 2.0, 2.5, 3.0 })
    std::printf("[box rounded+noisy] box corners within %.1f h: %.3f, window corners %.3f\n", tol,
      cornersFound(r, b.mesh.points, b.boxCorners, tol * b.h),
      cornersFound(r, b.mesh.points, b.windowCorners, tol * b.h));
  EXPECT_EQ(cornersFound(r, b.mesh.points, b.boxCorners, 2.0 * b.h), 1.0);
  EXPECT_GE(cornersFound(r, b.mesh.points, b.windowCorners, 2.0 * b.h), 0.9);
}

// A crease angle alone (no detector mask) finds the same creases.
TEST(FeatureLines, BoxWithoutMask)
{
  umtest::BoxWithWindows b = umtest::makeBoxWithWindows();
  umtest::roundAndRoughen(b.mesh, b.h, 2, 0.05);
  const um::FeatureLineResult r = linesOf(b.mesh, {}, false);
  const LineScore s = score(r, b.mesh.points, b.creases, b.h, 1.0 * b.h);
  print("box no mask", s, r);
  expectWellFormed(r, b.mesh);
  EXPECT_GE(s.coverage, 0.92);
  EXPECT_GE(s.precision, 0.97);
}

TEST(FeatureLines, NoisyPlaneHasNoLines)
{
  const um::TriangleMesh m = umtest::makeNoisyPlane(80, 0.1, 0.1, 0.2);
  for (bool detector : { true, false })
  {
    const um::FeatureLineResult r = linesOf(m, {}, detector);
    std::printf("[noisy plane, %s] candidates %zu edges %zu\n", detector ? "detector" : "no mask",
      r.candidateVertices, r.edges.size());
    EXPECT_EQ(r.edges.size(), 0u);
    EXPECT_EQ(std::count(r.isCorner.begin(), r.isCorner.end(), 1), 0);
  }
}

TEST(FeatureLines, SmoothSphereHasNoLines)
{
  const um::TriangleMesh m = umtest::makeSphere(30, 1.0);
  for (bool detector : { true, false })
  {
    const um::FeatureLineResult r = linesOf(m, {}, detector);
    const float maxAngle = *std::max_element(r.creaseAngle.begin(), r.creaseAngle.end());
    std::printf("[sphere, %s] candidates %zu edges %zu, largest crease angle %.1f\n",
      detector ? "detector" : "no mask", r.candidateVertices, r.edges.size(), maxAngle);
    EXPECT_EQ(r.edges.size(), 0u);
  }
}

// Pieces shorter than minLineLength go: with a length larger than the box nothing is left.
TEST(FeatureLines, ShortLinesDropped)
{
  const umtest::BoxWithWindows b = umtest::makeBoxWithWindows();
  um::FeatureLineOptions o;
  o.minLineLength = 1000;
  EXPECT_EQ(linesOf(b.mesh, o).edges.size(), 0u);
  o.minLineLength = 0;
  o.minLineEdges = 0;
  o.spurLength = 0;
  EXPECT_GT(linesOf(b.mesh, o).edges.size(), 0u);
}

TEST(FeatureLines, SameResultForAnyThreadCount)
{
  umtest::BoxWithWindows b = umtest::makeBoxWithWindows();
  umtest::roundAndRoughen(b.mesh, b.h, 2, 0.05);
  const auto mask = um::computeStructureTensorFeatures(b.mesh.points).featureClass;
  um::FeatureLineOptions o;
  o.threads = 1;
  const um::FeatureLineResult a = um::extractFeatureLines(b.mesh.points, b.mesh.triangles, mask, o);
  o.threads = 4;
  const um::FeatureLineResult c = um::extractFeatureLines(b.mesh.points, b.mesh.triangles, mask, o);
  EXPECT_EQ(a.edges, c.edges);
  EXPECT_EQ(a.edgeLine, c.edgeLine);
  EXPECT_EQ(a.isCorner, c.isCorner);
  EXPECT_EQ(a.lines, c.lines);
  EXPECT_EQ(a.creaseAngle, c.creaseAngle);
  EXPECT_GT(a.edges.size(), 0u);
}

TEST(FeatureLines, BadInput)
{
  const um::TriangleMesh m = umtest::makeNoisyPlane(4, 1.0, 0, 0);
  EXPECT_THROW(
    um::extractFeatureLines(m.points, m.triangles, std::vector<std::uint8_t>(3, 1)), um::Error);
  std::vector<um::Tri> bad = m.triangles;
  bad[0][1] = static_cast<std::int32_t>(m.points.size());
  EXPECT_THROW(um::extractFeatureLines(m.points, bad, {}), um::Error);
  um::FeatureLineOptions o;
  o.creaseScale = 0;
  EXPECT_THROW(um::extractFeatureLines(m.points, m.triangles, {}, o), um::Error);
  std::vector<Vec3> nan = m.points;
  nan[2][0] = std::nan("");
  EXPECT_THROW(um::extractFeatureLines(nan, m.triangles, {}), um::Error);
  // No triangles: no lines, no error.
  EXPECT_TRUE(um::extractFeatureLines(m.points, {}, {}).edges.empty());
  o = um::FeatureLineOptions();
  o.progress = [](double) { return false; };
  EXPECT_THROW(um::extractFeatureLines(m.points, m.triangles, {}, o), um::Aborted);
}
