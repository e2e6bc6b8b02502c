// The glb writer read back by our own reader: counts, indices, positions at UTM magnitudes.
#include "umGlb.h"
#include "umGlbReader.h"
#include "umKdTree.h"
#include "umSyntheticBuilding.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using um::Vec3;

// The synthetic building moved to RD/UTM-like coordinates (float32 would keep only ~3 cm there).
um::GlbMesh utmBuilding(const Vec3& shift = Vec3(85123.456, 446789.012, 3.5))
{
  um::GlbMesh m;
  m.mesh = um::makeSyntheticBuilding();
  for (Vec3& p : m.mesh.points)
  {
    p += shift;
  }
  return m;
}

double maxNearest(const std::vector<Vec3>& from, const std::vector<Vec3>& to)
{
  um::KdTree tree(to);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  double worst = 0;
  for (const Vec3& p : from)
  {
    tree.knn(p, 1, idx, d2);
    worst = std::max(worst, std::sqrt(d2[0]));
  }
  return worst;
}

TEST(Glb, FloatRoundTripKeepsMillimetresAtUtmCoordinates)
{
  const um::GlbMesh m = utmBuilding();
  um::GlbResult r;
  const auto bytes = um::encodeGlb(m, um::GlbOptions(), &r);
  const um::glbread::ReadGlb g = um::glbread::readGlb(bytes);
  ASSERT_EQ(g.points.size(), m.mesh.points.size());
  double worst = 0;
  for (std::size_t i = 0; i < g.points.size(); ++i)
  {
    worst = std::max(worst, (g.points[i] - m.mesh.points[i]).norm());
  }
  EXPECT_LT(worst, 1e-3);
  // Without the offset float32 would be off by centimetres: the test can tell.
  EXPECT_GT(std::abs(static_cast<float>(m.mesh.points[7].y()) - m.mesh.points[7].y()), 0.0);
  ASSERT_EQ(g.indices.size(), 3 * m.mesh.triangles.size());
  for (std::size_t f = 0; f < m.mesh.triangles.size(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(g.indices[3 * f + k], static_cast<std::uint32_t>(m.mesh.triangles[f][k]));
    }
  }
  EXPECT_EQ(g.doc["asset"]["version"], "2.0");
  EXPECT_EQ(
    g.doc["accessors"][g.doc["meshes"][0]["primitives"][0]["indices"].get<int>()]["componentType"],
    5123);
  Vec3 lo = m.mesh.points[0], hi = lo;
  for (const Vec3& p : m.mesh.points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_LT((r.origin - 0.5 * (lo + hi)).norm(), 1e-9); // the bbox centre
  const auto t = g.doc["nodes"][0]["translation"];
  EXPECT_DOUBLE_EQ(t[0].get<double>(), r.origin.x());
  EXPECT_DOUBLE_EQ(t[2].get<double>(), -r.origin.y());
  EXPECT_EQ(r.bytes, bytes.size());
}

TEST(Glb, DroppedOriginIsRelative)
{
  const um::GlbMesh m = utmBuilding();
  um::GlbOptions o;
  o.originMode = um::GlbOrigin::Dropped;
  o.origin = Vec3(85000, 446000, 0);
  const um::glbread::ReadGlb g = um::glbread::readGlb(um::encodeGlb(m, o));
  ASSERT_EQ(g.points.size(), m.mesh.points.size());
  EXPECT_FALSE(g.doc["nodes"][0].contains("translation"));
  for (std::size_t i = 0; i < g.points.size(); ++i)
  {
    EXPECT_LT((g.points[i] + o.origin - m.mesh.points[i]).norm(), 1e-4);
  }
}

TEST(Glb, NormalsColoursAndYUp)
{
  um::GlbMesh m = utmBuilding();
  for (std::size_t i = 0; i < m.mesh.points.size(); ++i)
  {
    m.normals.push_back({ 0.f, 0.f, 2.f }); // not unit: the writer normalises
    m.colors.push_back({ static_cast<std::uint8_t>(i % 256), 7, 200 });
  }
  const um::glbread::ReadGlb g = um::glbread::readGlb(um::encodeGlb(m, um::GlbOptions()));
  ASSERT_EQ(g.normals.size(), m.mesh.points.size());
  ASSERT_EQ(g.colors.size(), m.mesh.points.size());
  const auto& prim = g.doc["meshes"][0]["primitives"][0];
  // glTF y up: the z-up normal is stored as +y.
  EXPECT_EQ(g.doc["accessors"][prim["attributes"]["NORMAL"].get<int>()]["componentType"], 5126);
  for (std::size_t i = 0; i < g.normals.size(); ++i)
  {
    EXPECT_NEAR(g.normals[i].z(), 1.0, 1e-6);
    EXPECT_EQ(g.colors[i], m.colors[i]);
  }
  // The stored (y-up) POSITION bounds hold the z-up heights in y.
  const auto& pos = g.doc["accessors"][prim["attributes"]["POSITION"].get<int>()];
  Vec3 lo = m.mesh.points[0], hi = lo;
  for (const Vec3& p : m.mesh.points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(pos["max"][1].get<double>() - pos["min"][1].get<double>(), hi.z() - lo.z(), 1e-3);
}

TEST(Glb, LargeMeshUsesUint32Indices)
{
  // A grid of 300 x 300 points: more than 65535 vertices.
  um::GlbMesh m;
  const int n = 300;
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      m.mesh.points.emplace_back(500000.0 + i * 0.25, 5700000.0 + j * 0.25, std::sin(i * 0.1));
    }
  }
  for (int j = 0; j + 1 < n; ++j)
  {
    for (int i = 0; i + 1 < n; ++i)
    {
      const int a = j * n + i;
      m.mesh.triangles.push_back({ a, a + 1, a + n });
      m.mesh.triangles.push_back({ a + 1, a + n + 1, a + n });
    }
  }
  const um::glbread::ReadGlb g = um::glbread::readGlb(um::encodeGlb(m, um::GlbOptions()));
  const auto& prim = g.doc["meshes"][0]["primitives"][0];
  EXPECT_EQ(g.doc["accessors"][prim["indices"].get<int>()]["componentType"], 5125);
  ASSERT_EQ(g.indices.size(), 3 * m.mesh.triangles.size());
  EXPECT_EQ(g.indices.back(), static_cast<std::uint32_t>(m.mesh.triangles.back()[2]));
  double worst = 0;
  for (std::size_t i = 0; i < g.points.size(); ++i)
  {
    worst = std::max(worst, (g.points[i] - m.mesh.points[i]).norm());
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(Glb, QuantisedPositionsWithinHalfAStep)
{
  um::GlbMesh m = utmBuilding();
  um::GlbOptions o;
  o.quantize = true;
  um::GlbResult r;
  const um::glbread::ReadGlb g = um::glbread::readGlb(um::encodeGlb(m, o, &r));
  ASSERT_GT(r.positionStep, 0);
  EXPECT_EQ(g.doc["extensionsRequired"][0], "KHR_mesh_quantization");
  ASSERT_EQ(g.points.size(), m.mesh.points.size());
  for (std::size_t i = 0; i < g.points.size(); ++i)
  {
    EXPECT_LE((g.points[i] - m.mesh.points[i]).cwiseAbs().maxCoeff(), 0.5 * r.positionStep + 1e-4);
  }
}

TEST(Glb, DracoDecodesWithinTheTolerance)
{
  if (!um::glbHasDraco())
  {
    GTEST_SKIP() << "built without Draco";
  }
  um::GlbMesh m = utmBuilding();
  for (std::size_t i = 0; i < m.mesh.points.size(); ++i)
  {
    m.colors.push_back({ 10, static_cast<std::uint8_t>(i % 256), 30 });
  }
  um::GlbOptions o;
  o.draco = true;
  o.positionTolerance = 0.001;
  um::GlbResult r;
  const auto bytes = um::encodeGlb(m, o, &r);
  EXPECT_GE(r.dracoPositionBits, 8);
  const um::glbread::ReadGlb g = um::glbread::readGlb(bytes);
  EXPECT_EQ(g.doc["extensionsRequired"][0], "KHR_draco_mesh_compression");
  EXPECT_EQ(g.points.size(), r.points);
  EXPECT_EQ(g.indices.size(), 3 * m.mesh.triangles.size());
  // Draco reorders vertices: compare nearest neighbours both ways.
  EXPECT_LE(maxNearest(g.points, m.mesh.points), 0.001);
  EXPECT_LE(maxNearest(m.mesh.points, g.points), 0.001);
  // Every decoded triangle's area matches an input one (the connectivity survived).
  double areaIn = 0, areaOut = 0;
  for (const um::Tri& t : m.mesh.triangles)
  {
    areaIn += 0.5 *
      (m.mesh.points[t[1]] - m.mesh.points[t[0]])
        .cross(m.mesh.points[t[2]] - m.mesh.points[t[0]])
        .norm();
  }
  for (std::size_t f = 0; f < g.indices.size(); f += 3)
  {
    const Vec3 &a = g.points[g.indices[f]], &b = g.points[g.indices[f + 1]],
               &c = g.points[g.indices[f + 2]];
    areaOut += 0.5 * (b - a).cross(c - a).norm();
  }
  EXPECT_NEAR(areaOut, areaIn, 1e-3 * areaIn);
  ASSERT_EQ(g.colors.size(), g.points.size());
  EXPECT_EQ(g.colors[0][0], 10);
  EXPECT_EQ(g.colors[0][2], 30);
}

TEST(Glb, BadInputThrows)
{
  um::GlbMesh empty;
  EXPECT_THROW(um::encodeGlb(empty, um::GlbOptions()), um::Error);
  um::GlbMesh m = utmBuilding();
  m.mesh.triangles[3][1] = static_cast<std::int32_t>(m.mesh.points.size());
  EXPECT_THROW(um::encodeGlb(m, um::GlbOptions()), um::Error);
  m = utmBuilding();
  m.mesh.points[2].x() = NAN;
  EXPECT_THROW(um::encodeGlb(m, um::GlbOptions()), um::Error);
  m = utmBuilding();
  m.normals.resize(3);
  EXPECT_THROW(um::encodeGlb(m, um::GlbOptions()), um::Error);
  m = utmBuilding();
  EXPECT_THROW(um::writeGlb(m, um::GlbOptions(), "/nonexistent-dir/x.glb"), um::Error);
  if (!um::glbHasDraco())
  {
    um::GlbOptions o;
    o.draco = true;
    EXPECT_THROW(um::encodeGlb(utmBuilding(), o), um::Error);
  }
}

TEST(Glb, UnusedPointsAndRepeatedIndicesAreLeftOut)
{
  um::GlbMesh m = utmBuilding();
  const std::size_t n = m.mesh.points.size();
  m.mesh.points.insert(m.mesh.points.begin(), m.mesh.points[0] + Vec3(100, 0, 0)); // unused, first
  for (um::Tri& t : m.mesh.triangles)
  {
    for (std::int32_t& i : t)
    {
      ++i;
    }
  }
  m.mesh.triangles.push_back({ 1, 1, 2 });
  const um::glbread::ReadGlb g = um::glbread::readGlb(um::encodeGlb(m, um::GlbOptions()));
  ASSERT_EQ(g.points.size(), n);
  ASSERT_EQ(g.indices.size(), 3 * (m.mesh.triangles.size() - 1));
  for (std::size_t f = 0; f + 1 < m.mesh.triangles.size(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(g.indices[3 * f + k] + 1, static_cast<std::uint32_t>(m.mesh.triangles[f][k]));
    }
  }
  EXPECT_LT((g.points[0] - m.mesh.points[1]).norm(), 1e-3);
}

TEST(Glb, ScalarColoursSpanTheMap)
{
  const auto c = um::scalarColors({ 0.0, 0.5, 1.0, NAN });
  ASSERT_EQ(c.size(), 4u);
  EXPECT_GT(c[0][2], c[0][0]); // low: blue
  EXPECT_GT(c[2][0], c[2][2]); // high: red
  EXPECT_EQ(c[1][0], c[1][1]); // middle: grey-white
  EXPECT_EQ(c[3][0], 128);
}
} // namespace

// The Draco step is what the tolerance allows (not the finer step of the next whole bit), and
// the decoded positions still keep the tolerance.
TEST(Glb, DracoStepIsTheTolerance)
{
  if (!um::glbHasDraco())
  {
    GTEST_SKIP() << "built without Draco";
  }
  const um::GlbMesh m = utmBuilding();
  um::GlbOptions o;
  o.draco = true;
  o.positionTolerance = 0.001;
  um::GlbResult r;
  const auto bytes = um::encodeGlb(m, o, &r);
  const double allowed = 2 * o.positionTolerance / std::sqrt(3.0);
  EXPECT_LE(r.positionStep, allowed);
  EXPECT_GE(r.positionStep, 0.99 * allowed);
  const um::glbread::ReadGlb g = um::glbread::readGlb(bytes);
  EXPECT_LE(maxNearest(g.points, m.mesh.points), o.positionTolerance);
  EXPECT_LE(maxNearest(m.mesh.points, g.points), o.positionTolerance);
}

// Vertex normals of a closed box point outwards along the diagonal at its corners.
TEST(Glb, VertexNormalsOfABox)
{
  um::TriangleMesh box;
  for (int i = 0; i < 8; ++i)
  {
    box.points.push_back(Vec3(i & 1 ? 2 : 0, i & 2 ? 2 : 0, i & 4 ? 2 : 0));
  }
  // Counter-clockwise seen from outside.
  const int quads[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
  for (const auto& q : quads)
  {
    box.triangles.push_back({ q[0], q[1], q[2] });
    box.triangles.push_back({ q[0], q[2], q[3] });
  }
  const auto n = um::vertexNormals(box);
  ASSERT_EQ(n.size(), 8u);
  const Vec3 centre(1, 1, 1);
  for (int i = 0; i < 8; ++i)
  {
    const Vec3 v(n[i][0], n[i][1], n[i][2]);
    EXPECT_NEAR(v.norm(), 1.0, 1e-6);
    // The corner's faces split differently per corner: outward within 40 degrees of the diagonal.
    EXPECT_GT(v.dot((box.points[i] - centre).normalized()), std::cos(40 * M_PI / 180)) << i;
  }
}

// Normals survive Draco next to the positions (octahedral, 10 bits: within a few degrees).
TEST(Glb, DracoKeepsComputedNormals)
{
  if (!um::glbHasDraco())
  {
    GTEST_SKIP() << "built without Draco";
  }
  um::GlbMesh m = utmBuilding();
  m.normals = um::vertexNormals(m.mesh);
  um::GlbOptions o;
  o.draco = true;
  const auto bytes = um::encodeGlb(m, o);
  const um::glbread::ReadGlb g = um::glbread::readGlb(bytes);
  ASSERT_EQ(g.normals.size(), g.points.size());
  um::KdTree tree(m.mesh.points);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  double worst = 1;
  for (std::size_t i = 0; i < g.points.size(); ++i)
  {
    // The building has coincident points (a seam at each crease): the best of those within the
    // tolerance.
    tree.knn(g.points[i], 8, idx, d2);
    double best = -1;
    for (std::size_t j = 0; j < idx.size(); ++j)
    {
      if (d2[j] <= 2e-3 * 2e-3)
      {
        const Vec3 want(m.normals[idx[j]][0], m.normals[idx[j]][1], m.normals[idx[j]][2]);
        best = std::max(best, want.dot(g.normals[i].normalized()));
      }
    }
    worst = std::min(worst, best);
  }
  EXPECT_GT(worst, std::cos(3 * M_PI / 180));
}
