// Synthetic test geometry for the feature tests: the shared synthetic building (a gable-roofed box
// with recessed window openings, Common/umSyntheticBuilding.h) sampled on per-face regular grids
// (optionally jittered and noisy), with its known sharp edges as segments. Generated in code, no
// data file.
#pragma once

#include "umSyntheticBuilding.h"
#include "umTypes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace umtest
{
using um::Vec3;

struct Segment
{
  Vec3 a, b;
};

struct Sampled
{
  std::vector<Vec3> points;
  std::vector<Segment> edges; ///< known sharp edges (creases)
  double spacing = 0;         ///< grid spacing h of the sampling
};

/// Small deterministic generator (splitmix64), independent of the standard library's
/// distributions so the data are the same on every platform.
class Rng
{
public:
  explicit Rng(std::uint64_t seed)
    : State(seed)
  {
  }
  std::uint64_t next()
  {
    std::uint64_t z = (State += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); } // [0,1)
  double normal()
  {
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

private:
  std::uint64_t State;
};

struct SampleNoise
{
  double jitter = 0; ///< uniform in-plane jitter, +- jitter*h on each grid axis
  double normal = 0; ///< Gaussian noise along the face normal, sigma = normal*h
};

/// Samples the planar face {o + a u + b v : (a,b) in [0,U]x[0,V], inside(a,b)} on the grid
/// ((i+1/2)h, (j+1/2)h) (no sample lies on the face border).
inline void sampleFace(Sampled& out, const Vec3& o, const Vec3& u, const Vec3& v, double U,
  double V, const std::function<bool(double, double)>& inside, const SampleNoise& noise, Rng& rng)
{
  const double h = out.spacing;
  const Vec3 nrm = u.cross(v).normalized();
  const int nu = static_cast<int>(std::floor(U / h + 1e-9));
  const int nv = static_cast<int>(std::floor(V / h + 1e-9));
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      double a = (i + 0.5) * h, b = (j + 0.5) * h;
      if (noise.jitter > 0)
      {
        a += (2 * rng.uniform() - 1) * noise.jitter * h;
        b += (2 * rng.uniform() - 1) * noise.jitter * h;
      }
      if (a < 0 || a > U || b < 0 || b > V || !inside(a, b))
      {
        continue;
      }
      Vec3 p = o + a * u + b * v;
      if (noise.normal > 0)
      {
        p += rng.normal() * noise.normal * h * nrm;
      }
      out.points.push_back(p);
    }
  }
}

/// The shared synthetic building (Common/umSyntheticBuilding.h) in the proportions of the feature
/// tests: 7.2 x 5 x 4 m, gable roof of 35 degrees (ridge along x), one row of 3 windows of
/// 1.2 x 1.4 m recessed 0.3 m in each long wall, closed by a floor. The width puts the evenly
/// spread windows' edges on multiples of 0.6 m, so the tests' 0.05 m sampling grids meet them.
inline um::BuildingShape featureTestBuilding()
{
  um::BuildingShape b;
  b.width = 7.2;
  b.depth = 5;
  b.wallHeight = 4;
  b.roofHeight = 0.5 * b.depth * std::tan(35.0 * 3.14159265358979 / 180.0);
  b.windowColumns = 3;
  b.windowRows = 1;
  b.windowWidth = 1.2;
  b.windowHeight = 1.4;
  b.recess = 0.3;
  b.floor = true;
  return b;
}

/// The planar faces of the building `shape` (floor, long walls with their window recesses, gable
/// pentagons, roof slopes) sampled on per-face grids of spacing h, with the building's known sharp
/// edges (um::syntheticBuildingEdges).
inline Sampled makeBuilding(double h, const SampleNoise& noise = SampleNoise(),
  std::uint64_t seed = 1, const um::BuildingShape& shape = featureTestBuilding())
{
  const double L = shape.width, W = shape.depth, H = shape.wallHeight, D = shape.recess;
  const double rise = shape.roofHeight, slope = std::hypot(0.5 * W, rise);
  const auto cols = um::windowColumnSpans(shape), rows = um::windowRowSpans(shape);
  Sampled s;
  s.spacing = h;
  Rng rng(seed);
  const Vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  auto all = [](double, double) { return true; };

  if (shape.floor)
    sampleFace(s, Vec3(0, 0, 0), X, Y, L, W, all, noise, rng);

  // Long walls y=0 (recess towards +y) and y=W (recess towards -y), with window holes.
  auto inHole = [&](double a, double b)
  {
    for (const auto& c : cols)
      for (const auto& r : rows)
        if (a > c[0] && a < c[1] && b > r[0] && b < r[1])
          return true;
    return false;
  };
  for (int side = 0; side < 2; ++side)
  {
    const double y = side == 0 ? 0.0 : W;
    const double in = side == 0 ? 1.0 : -1.0; // inward direction
    sampleFace(
      s, Vec3(0, y, 0), X, Z, L, H, [&](double a, double b) { return !inHole(a, b); }, noise, rng);
    for (const auto& c : cols)
    {
      for (const auto& r : rows)
      {
        const double x0 = c[0], x1 = c[1], z0 = r[0], z1 = r[1], yb = y + in * D;
        // back face, sides x=x0, x=x1 (depth along Y), sill z=z0 and lintel z=z1.
        sampleFace(s, Vec3(x0, yb, z0), X, Z, x1 - x0, z1 - z0, all, noise, rng);
        for (double x : { x0, x1 })
          sampleFace(s, Vec3(x, y, z0), in * Y, Z, D, z1 - z0, all, noise, rng);
        for (double z : { z0, z1 })
          sampleFace(s, Vec3(x0, y, z), X, in * Y, x1 - x0, D, all, noise, rng);
      }
    }
  }

  // Gable walls x=0, x=L: pentagon (0,0),(W,0),(W,H),(W/2,H+rise),(0,H) in (y,z).
  auto pentagon = [&](double a, double b)
  {
    if (b <= H)
      return true;
    const double top = H + rise * (1.0 - std::abs(a - 0.5 * W) / (0.5 * W));
    return b < top;
  };
  for (double x : { 0.0, L })
    sampleFace(s, Vec3(x, 0, 0), Y, Z, W, H + rise, pentagon, noise, rng);

  // Roof slopes, from each eave up to the ridge.
  const Vec3 up0 = Vec3(0, 0.5 * W, rise).normalized(), up1 = Vec3(0, -0.5 * W, rise).normalized();
  sampleFace(s, Vec3(0, 0, H), X, up0, L, slope, all, noise, rng);
  sampleFace(s, Vec3(0, W, H), X, up1, L, slope, all, noise, rng);

  for (const auto& e : um::syntheticBuildingEdges(shape))
    s.edges.push_back({ e[0], e[1] });
  return s;
}

inline double distanceToSegment(const Vec3& p, const Segment& s)
{
  const Vec3 d = s.b - s.a;
  const double t = std::clamp((p - s.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (s.a + t * d)).norm();
}

inline double distanceToEdges(const Vec3& p, const std::vector<Segment>& edges)
{
  double best = 1e300;
  for (const Segment& s : edges)
    best = std::min(best, distanceToSegment(p, s));
  return best;
}

/// A flat square [0,S]^2 in z=0 on the grid of spacing h.
inline Sampled makePlane(
  double h, double S, const SampleNoise& noise = SampleNoise(), std::uint64_t seed = 2)
{
  Sampled s;
  s.spacing = h;
  Rng rng(seed);
  sampleFace(
    s, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), S, S, [](double, double) { return true; },
    noise, rng);
  return s;
}
} // namespace umtest
