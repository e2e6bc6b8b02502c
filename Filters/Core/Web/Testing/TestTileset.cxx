// tileset.json structure, error monotonicity, and the EPSG -> ECEF frame against PROJ.
#include "umTileset.h"

#include <nlohmann/json.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace
{
using um::Vec3;

um::Tile chain(const std::vector<double>& errors)
{
  // errors[0] is the root (coarsest); each next level is the only child of the previous.
  um::Tile root;
  um::Tile* t = &root;
  for (std::size_t i = 0; i < errors.size(); ++i)
  {
    t->box = um::boxAround({ Vec3(-10, -5, 0), Vec3(10, 5, 8) });
    t->geometricError = errors[i];
    t->contentUri = "lod" + std::to_string(i) + ".glb";
    if (i + 1 < errors.size())
    {
      t->children.emplace_back();
      t = &t->children.back();
    }
  }
  return root;
}

TEST(Tileset, StructureOfAChain)
{
  um::TilesetOptions o;
  o.rootTransform = um::translationTransform(Vec3(85000, 446000, 2));
  const nlohmann::json doc = nlohmann::json::parse(um::tilesetJson(chain({ 0.5, 0.2, 0.05 }), o));
  EXPECT_EQ(doc["asset"]["version"], "1.1");
  EXPECT_GE(doc["geometricError"].get<double>(), 0.5);
  const auto& root = doc["root"];
  EXPECT_EQ(root["refine"], "REPLACE");
  EXPECT_EQ(root["content"]["uri"], "lod0.glb");
  ASSERT_EQ(root["transform"].size(), 16u);
  EXPECT_EQ(root["transform"][12], 85000);
  ASSERT_EQ(root["boundingVolume"]["box"].size(), 12u);
  EXPECT_EQ(root["boundingVolume"]["box"][3], 10); // x half axis
  EXPECT_EQ(root["boundingVolume"]["box"][11], 4); // z half axis
  const auto& c1 = root["children"][0];
  EXPECT_EQ(c1["content"]["uri"], "lod1.glb");
  EXPECT_FALSE(c1.contains("refine")); // inherited
  EXPECT_EQ(c1["children"][0]["geometricError"], 0.05);
  EXPECT_FALSE(c1["children"][0].contains("children"));
}

TEST(Tileset, IdentityTransformIsNotWritten)
{
  const nlohmann::json doc =
    nlohmann::json::parse(um::tilesetJson(chain({ 1 }), um::TilesetOptions()));
  EXPECT_FALSE(doc["root"].contains("transform"));
}

TEST(Tileset, ErrorsMustNotGrowTowardsTheLeaves)
{
  EXPECT_THROW(um::tilesetJson(chain({ 0.2, 0.5 }), um::TilesetOptions()), um::Error);
  EXPECT_THROW(um::tilesetJson(chain({ -1 }), um::TilesetOptions()), um::Error);
  EXPECT_THROW(um::tilesetJson(chain({ NAN }), um::TilesetOptions()), um::Error);
  EXPECT_NO_THROW(um::tilesetJson(chain({ 0.5, 0.5, 0 }), um::TilesetOptions()));
}

TEST(Tileset, FlatBoxIsNotDegenerate)
{
  const um::TileBox b = um::boxAround({ Vec3(0, 0, 3), Vec3(4, 2, 3) }, Vec3(1, 1, 1));
  EXPECT_DOUBLE_EQ(b.center.x(), 1);
  EXPECT_DOUBLE_EQ(b.center.z(), 2);
  EXPECT_GT(b.halfAxes(2, 2), 0);
}

TEST(Tileset, FrameOnTheGlobeMatchesProj)
{
  if (!um::tilesetHasProj())
  {
    GTEST_SKIP() << "built without PROJ";
  }
  // The AHN tile 02533 lies near Delft in RD New (EPSG:28992).
  const Vec3 origin(84500, 446500, 2);
  const um::Transform4 m = um::localFrameToEcef(28992, origin);
  const Vec3 t(m[12], m[13], m[14]);
  EXPECT_NEAR(t.norm(), 6.364e6, 0.01e6); // on the ellipsoid near 52 degrees north
  // 52 N, 4.4 E.
  const double lat = std::asin(t.z() / t.norm()) * 180 / M_PI,
               lon = std::atan2(t.y(), t.x()) * 180 / M_PI;
  EXPECT_NEAR(lat, 51.8, 0.3);
  EXPECT_NEAR(lon, 4.35, 0.3);
  // A point 150 m away in the grid, through the frame and through PROJ itself.
  const Vec3 local(120, -90, 25);
  const Vec3 viaFrame = t + Vec3(m[0], m[1], m[2]) * local.x() +
    Vec3(m[4], m[5], m[6]) * local.y() + Vec3(m[8], m[9], m[10]) * local.z();
  const Vec3 viaProj = um::projectedToEcef(28992, origin + local);
  EXPECT_LT((viaFrame - viaProj).norm(), 0.01);
  // The up axis points away from the Earth's centre.
  EXPECT_GT(Vec3(m[8], m[9], m[10]).dot(t.normalized()), 0.99);
  // UTM 31N works too and an unknown code is an error.
  EXPECT_NO_THROW(um::localFrameToEcef(32631, Vec3(600000, 5760000, 0)));
  EXPECT_THROW(um::localFrameToEcef(999999, origin), um::Error);
}
} // namespace
