// Synthetic scans with known outward normals for the orientation tests: a building with an eave
// and a balcony (surfaces that face down) and a terrestrial facade with recessed windows. Plain
// std types so that both the core GoogleTests and the VTK tests can use them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace umscene
{
using P3 = std::array<double, 3>;

struct Scene
{
  std::vector<P3> points, normals;
};

struct Box
{
  P3 lo, hi;
  bool contains(const P3& p) const
  {
    for (int a = 0; a < 3; ++a)
    {
      if (!(p[a] > lo[a] && p[a] < hi[a]))
      {
        return false;
      }
    }
    return true;
  }
};

// Samples a rectangle {x[a] = c, lo[u] <= x[u] <= hi[u], lo[v] <= x[v] <= hi[v]} at the centres
// of a grid of about `step` (never on its edges, so faces do not share points).
template <class Keep>
void sampleRect(
  Scene& s, int a, double c, const P3& lo, const P3& hi, const P3& n, double step, Keep keep)
{
  const int u = (a + 1) % 3, v = (a + 2) % 3;
  const int nu = std::max(1, static_cast<int>(std::round((hi[u] - lo[u]) / step)));
  const int nv = std::max(1, static_cast<int>(std::round((hi[v] - lo[v]) / step)));
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      P3 p;
      p[a] = c;
      p[u] = lo[u] + (hi[u] - lo[u]) * (i + 0.5) / nu;
      p[v] = lo[v] + (hi[v] - lo[v]) * (j + 0.5) / nv;
      if (keep(p))
      {
        s.points.push_back(p);
        s.normals.push_back(n);
      }
    }
  }
}

/// The surface of a union of boxes: every box face, minus the parts inside or against another box.
inline Scene boxUnion(const std::vector<Box>& boxes, double step)
{
  Scene s;
  for (std::size_t b = 0; b < boxes.size(); ++b)
  {
    for (int a = 0; a < 3; ++a)
    {
      for (int side = 0; side < 2; ++side)
      {
        P3 n{ 0, 0, 0 };
        n[a] = side ? 1 : -1;
        const double c = side ? boxes[b].hi[a] : boxes[b].lo[a];
        sampleRect(s, a, c, boxes[b].lo, boxes[b].hi, n, step,
          [&](const P3& p)
          {
            P3 out = p;
            out[a] += 1e-6 * n[a];
            for (std::size_t o = 0; o < boxes.size(); ++o)
            {
              if (o != b && boxes[o].contains(out))
              {
                return false;
              }
            }
            return true;
          });
      }
    }
  }
  return s;
}

/// A closed 10 x 8 x 6 m building whose roof slab (0.6 m thick) overhangs the walls by 1 m on
/// every side (eaves) and with a 4 x 1.5 m balcony slab (0.5 m thick) 2.5 m above the ground:
/// the undersides of the eaves and of the balcony, and the floor, face down.
inline std::vector<Box> eaveBalconyBoxes()
{
  return { { { 0, 0, 0 }, { 10, 8, 6 } }, { { -1, -1, 6 }, { 11, 9, 6.6 } },
    { { 3, -1.5, 2.5 }, { 7, 0, 3.0 } } };
}

inline Scene eaveBalconyBuilding(double step)
{
  return boxUnion(eaveBalconyBoxes(), step);
}

struct Window
{
  double x0, z0, w, h;
};

inline std::vector<Window> facadeWindows()
{
  std::vector<Window> win;
  for (double z0 : { 1.0, 4.0 })
  {
    for (double x0 : { 1.5, 5.4, 9.3 })
    {
      win.push_back({ x0, z0, 1.2, 1.5 });
    }
  }
  return win;
}

/// A terrestrial scan of a 12 x 7 m facade in the plane y = 0 with six windows recessed 0.3 m
/// (jambs, sills, lintels that face down, glass), as seen from `viewpoint` (y < 0): only the
/// surfaces that face the scanner are sampled, with their true normals (toward the scanner side).
inline Scene facadeScan(double step, const P3& viewpoint)
{
  const double depth = 0.3;
  const std::vector<Window> win = facadeWindows();
  Scene all;
  sampleRect(all, 1, 0.0, { 0, 0, 0 }, { 12, 0, 7 }, { 0, -1, 0 }, step,
    [&](const P3& p)
    {
      for (const Window& w : win)
      {
        if (p[0] > w.x0 && p[0] < w.x0 + w.w && p[2] > w.z0 && p[2] < w.z0 + w.h)
        {
          return false;
        }
      }
      return true;
    });
  auto any = [](const P3&) { return true; };
  for (const Window& w : win)
  {
    const P3 lo{ w.x0, 0, w.z0 }, hi{ w.x0 + w.w, depth, w.z0 + w.h };
    sampleRect(all, 0, w.x0, lo, hi, { 1, 0, 0 }, step, any);        // left jamb
    sampleRect(all, 0, w.x0 + w.w, lo, hi, { -1, 0, 0 }, step, any); // right jamb
    sampleRect(all, 2, w.z0, lo, hi, { 0, 0, 1 }, step, any);        // sill
    sampleRect(all, 2, w.z0 + w.h, lo, hi, { 0, 0, -1 }, step, any); // lintel
    sampleRect(all, 1, depth, lo, hi, { 0, -1, 0 }, step, any);      // glass
  }
  Scene seen;
  for (std::size_t i = 0; i < all.points.size(); ++i)
  {
    const P3& p = all.points[i];
    const P3& n = all.normals[i];
    const double facing =
      n[0] * (viewpoint[0] - p[0]) + n[1] * (viewpoint[1] - p[1]) + n[2] * (viewpoint[2] - p[2]);
    if (facing > 0)
    {
      seen.points.push_back(p);
      seen.normals.push_back(n);
    }
  }
  return seen;
}

/// Distance from p to the true facade of facadeScan() (wall with openings, jambs, sills,
/// lintels, glass; seen or not): the planar error of a reconstruction.
inline double facadeDistance(const P3& p)
{
  std::vector<Box> rects; // degenerate boxes
  for (const auto& z : { P3{ 0, 1, 0 }, P3{ 2.5, 4, 0 }, P3{ 5.5, 7, 0 } })
  {
    rects.push_back({ { 0, 0, z[0] }, { 12, 0, z[1] } });
  }
  for (const auto& z : { P3{ 1, 2.5, 0 }, P3{ 4, 5.5, 0 } })
  {
    for (const auto& x :
      { P3{ 0, 1.5, 0 }, P3{ 2.7, 5.4, 0 }, P3{ 6.6, 9.3, 0 }, P3{ 10.5, 12, 0 } })
    {
      rects.push_back({ { x[0], 0, z[0] }, { x[1], 0, z[1] } });
    }
  }
  for (const Window& w : facadeWindows())
  {
    const double d = 0.3;
    rects.push_back({ { w.x0, 0, w.z0 }, { w.x0, d, w.z0 + w.h } });
    rects.push_back({ { w.x0 + w.w, 0, w.z0 }, { w.x0 + w.w, d, w.z0 + w.h } });
    rects.push_back({ { w.x0, 0, w.z0 }, { w.x0 + w.w, d, w.z0 } });
    rects.push_back({ { w.x0, 0, w.z0 + w.h }, { w.x0 + w.w, d, w.z0 + w.h } });
    rects.push_back({ { w.x0, d, w.z0 }, { w.x0 + w.w, d, w.z0 + w.h } });
  }
  double best = 1e300;
  for (const Box& r : rects)
  {
    double d2 = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double c = std::min(std::max(p[a], r.lo[a]), r.hi[a]);
      d2 += (p[a] - c) * (p[a] - c);
    }
    best = std::min(best, d2);
  }
  return std::sqrt(best);
}

inline P3 facadeViewpoint()
{
  return { 6.0, -12.0, 1.6 };
}
} // namespace umscene
