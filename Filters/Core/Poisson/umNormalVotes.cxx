// Step 2 of orientNormals(): the neighbour votes that decide which given normals are trusted
// (and then kept exactly as given).
#include "umNormalEstimationInternal.h"

#include "umParallel.h"

namespace um
{
namespace detail
{
namespace normals
{
std::vector<char> trustedGiven(const std::vector<Vec3>& local, const std::vector<Vec3>& normals,
  const Adjacency& adj, const std::vector<char>& valid, double spacing,
  double maxInconsistentFraction, int threads, NormalReport& rep)
{
  const std::size_t n = local.size();
  // does each valid normal agree with its valid neighbours on the same sheet? Nearer
  // neighbours count more. Pass 1 with all of them, pass 2 with those that agreed in pass 1.
  const double invS2 = spacing > 0 ? 1.0 / (spacing * spacing) : 0.0;
  auto vote = [&](std::size_t i, const std::vector<char>& voters) -> double
  {
    double num = 0, den = 0;
    for (std::uint32_t a = adj.begin(i); a < adj.end(i); ++a)
    {
      const std::uint32_t j = adj.list[a];
      if (!voters[j])
      {
        continue;
      }
      const double dd = normals[i].dot(normals[j]);
      const double w = std::abs(dd) *
        std::max(0.0, 1.0 - 2.0 * offSheet(local[i], normals[i], local[j], normals[j])) /
        (1.0 + (local[j] - local[i]).squaredNorm() * invS2);
      num += dd < 0 ? -w : w;
      den += w;
    }
    return den > 1e-9 ? num / den : 1.0; // no evidence against it: keep it
  };
  std::vector<char> agree1(n, 0), trusted(n, 0);
  parallelFor(
    n, [&](std::size_t i) { agree1[i] = valid[i] && vote(i, valid) >= 0.0; }, threads);
  std::size_t nValid = 0, nInconsistent = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    nValid += valid[i];
    nInconsistent += valid[i] && !agree1[i];
  }
  rep.replaced = n - nValid;
  rep.inconsistent = nInconsistent;
  const bool useGiven = nValid > 0 &&
    static_cast<double>(nInconsistent) <= maxInconsistentFraction * static_cast<double>(nValid);
  if (useGiven)
  {
    parallelFor(
      n, [&](std::size_t i) { trusted[i] = agree1[i] && vote(i, agree1) > 0.0; }, threads);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    rep.kept += trusted[i];
  }
  rep.givenTrusted = rep.kept > 0;

  return trusted;
}
} // namespace normals
} // namespace detail
} // namespace um
