// Projected CRS -> ECEF through PROJ, compiled with or without it.
#include "umTileset.h"

#ifdef UM_WEB_HAVE_PROJ
#include <proj.h>
#endif

#include <cmath>
#include <memory>

namespace um
{
bool tilesetHasProj()
{
#ifdef UM_WEB_HAVE_PROJ
  return true;
#else
  return false;
#endif
}

#ifdef UM_WEB_HAVE_PROJ
namespace
{
/// One context and transformation, freed on every path.
class ToEcef
{
public:
  explicit ToEcef(int epsg)
    : Context(proj_context_create())
  {
    // Errors come back as um::Error; PROJ's own log would add lines to stderr.
    proj_log_level(Context, PJ_LOG_NONE);
    const std::string from = "EPSG:" + std::to_string(epsg);
    PJ* raw = proj_create_crs_to_crs(Context, from.c_str(), "EPSG:4978", nullptr);
    if (raw)
    {
      // Easting/northing order whatever the CRS's declared axis order is.
      Transformation = proj_normalize_for_visualization(Context, raw);
      proj_destroy(raw);
    }
    if (!Transformation)
    {
      proj_context_destroy(Context);
      throw Error("EPSG:" + std::to_string(epsg) +
        " is not a CRS PROJ knows or can transform to ECEF (EPSG:4978)");
    }
  }
  ~ToEcef()
  {
    proj_destroy(Transformation);
    proj_context_destroy(Context);
  }
  ToEcef(const ToEcef&) = delete;
  ToEcef& operator=(const ToEcef&) = delete;

  Vec3 operator()(const Vec3& p) const
  {
    PJ_COORD c = proj_coord(p.x(), p.y(), p.z(), 0);
    PJ_COORD out = proj_trans(Transformation, PJ_FWD, c);
    const Vec3 r(out.xyz.x, out.xyz.y, out.xyz.z);
    if (!r.allFinite() || std::abs(r.x()) == HUGE_VAL)
    {
      throw Error("PROJ cannot transform the point (" + std::to_string(p.x()) + ", " +
        std::to_string(p.y()) + ", " + std::to_string(p.z()) + ") to ECEF");
    }
    return r;
  }

private:
  PJ_CONTEXT* Context = nullptr;
  PJ* Transformation = nullptr;
};
} // namespace

Vec3 projectedToEcef(int epsg, const Vec3& p)
{
  return ToEcef(epsg)(p);
}

void checkEpsg(int epsg)
{
  const ToEcef f(epsg);
}

Transform4 localFrameToEcef(int epsg, const Vec3& origin)
{
  const ToEcef f(epsg);
  const Vec3 o = f(origin);
  Transform4 m{};
  for (int k = 0; k < 3; ++k)
  {
    // Central differences over +-1 m: the grid's unit steps at the origin, in ECEF.
    Vec3 step = Vec3::Zero();
    step[k] = 1.0;
    const Vec3 axis = 0.5 * (f(origin + step) - f(origin - step));
    m[4 * k + 0] = axis.x();
    m[4 * k + 1] = axis.y();
    m[4 * k + 2] = axis.z();
    m[4 * k + 3] = 0;
  }
  m[12] = o.x();
  m[13] = o.y();
  m[14] = o.z();
  m[15] = 1;
  return m;
}
#else
void checkEpsg(int)
{
  throw Error("this UrbanMesh was built without PROJ (install libproj-dev and reconfigure)");
}

Vec3 projectedToEcef(int, const Vec3&)
{
  throw Error("this UrbanMesh was built without PROJ (install libproj-dev and reconfigure)");
}

Transform4 localFrameToEcef(int, const Vec3&)
{
  throw Error("this UrbanMesh was built without PROJ (install libproj-dev and reconfigure)");
}
#endif
} // namespace um
