// Step 3 of orientNormals(): the orientation rules (umNormalEstimation.h, NormalOrientation)
// as seeds, where each is reliable, and Auto's choice between them; the outward test of step 6.
#include "umNormalEstimationInternal.h"

#include "umParallel.h"

#include <limits>
#include <unordered_map>

namespace um
{
namespace detail
{
namespace normals
{
// Up seeds: near-horizontal points with no sample above them in their vertical column. The
// column is the 3x3 block of grid cells of width 2 spacings around the point; a sample counts
// as "above" when it is higher than the point's own tangent plane can explain.
void upSeeds(const std::vector<Vec3>& local, const std::vector<Vec3>& normals, double spacing,
  std::vector<char>& seed, int threads)
{
  const std::size_t n = local.size();
  const double s = spacing;
  if (!(s > 0))
  {
    return;
  }
  const double cell = 2.0 * s;
  auto keyOf = [&](long long cx, long long cy) {
    return (static_cast<std::uint64_t>(cx) << 32) ^ (static_cast<std::uint64_t>(cy) & 0xffffffffu);
  };
  // Clamped: a point near 1e30 with a small spacing gives a cell index beyond long long (found
  // by fuzz.cli, Testing/Data/Fuzz/poisson_far_point_1e30.xyz); +-1 neighbours must not overflow.
  auto cellOf = [&](double v)
  {
    const double c = std::floor(v / cell);
    constexpr double kMax = 1e15;
    return static_cast<long long>(c > -kMax ? (c < kMax ? c : kMax) : -kMax);
  };
  std::unordered_map<std::uint64_t, double> top;
  top.reserve(n / 4 + 16);
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::uint64_t key = keyOf(cellOf(local[i].x()), cellOf(local[i].y()));
    auto it = top.find(key);
    if (it == top.end())
    {
      top.emplace(key, local[i].z());
    }
    else
    {
      it->second = std::max(it->second, local[i].z());
    }
  }
  parallelFor(
    n,
    [&](std::size_t i)
    {
      const Vec3& nm = normals[i];
      const double nz = std::abs(nm.z());
      if (nz < 0.5)
      {
        return;
      }
      const double slope = std::sqrt(std::max(0.0, 1.0 - nz * nz)) / nz;
      const double tol = 2.0 * s + 1.5 * cell * slope;
      const long long cx = cellOf(local[i].x()), cy = cellOf(local[i].y());
      double highest = -std::numeric_limits<double>::infinity();
      for (long long dx = -1; dx <= 1; ++dx)
      {
        for (long long dy = -1; dy <= 1; ++dy)
        {
          auto it = top.find(keyOf(cx + dx, cy + dy));
          if (it != top.end())
          {
            highest = std::max(highest, it->second);
          }
        }
      }
      seed[i] = highest <= local[i].z() + tol;
    },
    threads);
}

// Viewpoint seeds: points seen face-on from the viewpoint (their sign: toward it).
void viewpointSeeds(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  const Vec3& viewLocal, std::vector<char>& seed, int threads)
{
  parallelFor(
    local.size(),
    [&](std::size_t i)
    {
      const Vec3 v = viewLocal - local[i];
      const double len = v.norm();
      seed[i] = len > 0 && std::abs(normals[i].dot(v)) >= 0.3 * len;
    },
    threads);
}

bool outward(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  const std::vector<std::uint32_t>& part)
{
  Vec3 c = Vec3::Zero();
  for (std::uint32_t p : part)
  {
    c += local[p];
  }
  c /= static_cast<double>(part.size());
  double sum = 0;
  for (std::uint32_t p : part)
  {
    sum += normals[p].dot(local[p] - c);
  }
  return sum >= 0;
}

NormalOrientation ruleSeeds(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  double spacing, const NormalOptions& options, const Vec3& viewLocal, std::vector<char>& seed,
  int threads)
{
  const std::size_t n = local.size();
  // 3. the rule's seeds: where it is reliable, and which sign it wants there
  // Auto: the viewpoint when there is one; Up when the cloud looks airborne or closed (many
  // near-horizontal points with nothing above them); otherwise (a facade, a scan from the
  // side) nothing is known above a surface, and consistent propagation with the outward test
  // decides
  NormalOrientation rule = options.orientation;
  if (rule == NormalOrientation::Auto && options.viewpointKnown)
  {
    rule = NormalOrientation::Viewpoint;
  }
  if (rule == NormalOrientation::Auto || rule == NormalOrientation::Up)
  {
    upSeeds(local, normals, spacing, seed, threads);
  }
  if (rule == NormalOrientation::Auto)
  {
    const std::size_t seeds = static_cast<std::size_t>(std::count(seed.begin(), seed.end(), 1));
    rule = static_cast<double>(seeds) >= options.minUpSeedFraction * static_cast<double>(n)
      ? NormalOrientation::Up
      : NormalOrientation::Propagate;
    if (rule == NormalOrientation::Propagate)
    {
      std::fill(seed.begin(), seed.end(), 0);
    }
  }
  if (rule == NormalOrientation::Viewpoint)
  {
    viewpointSeeds(local, normals, viewLocal, seed, threads);
  }
  return rule;
}
} // namespace normals
} // namespace detail
} // namespace um
