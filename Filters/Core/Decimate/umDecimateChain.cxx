// decimateChain(): the levels sorted into one run of the decimator (umDecimate.cxx, runStops()).
#include "umDecimateChain.h"

#include "umDecimator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace um
{
std::vector<DecimateResult> decimateChain(
  const TriangleMesh& input, const std::vector<LodLevel>& levels, const DecimateOptions& options)
{
  if (levels.empty())
  {
    throw Error("decimateChain: no level given");
  }
  for (const LodLevel& l : levels)
  {
    if (!(std::isfinite(l.keepFraction) && l.keepFraction > 0 && l.keepFraction <= 1))
    {
      throw Error(
        "decimateChain: keep fraction " + std::to_string(l.keepFraction) + " is not in (0,1]");
    }
  }
  // Visit order: decreasing keep fraction (stable, so equal fractions stay in given order).
  std::vector<std::size_t> order(levels.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
    [&](std::size_t a, std::size_t b) { return levels[a].keepFraction > levels[b].keepFraction; });
  std::vector<detail::Decimator::Stop> stops;
  for (const std::size_t i : order)
  {
    double err = levels[i].maxError;
    if (options.maxError >= 0)
    {
      err = err >= 0 ? std::min(err, options.maxError) : options.maxError;
    }
    stops.push_back({ -1, 1.0 - levels[i].keepFraction, err });
  }
  // The first level visited is a plain decimate() with these options (what its validation and
  // setup read).
  DecimateOptions opt = options;
  opt.targetFaces = -1;
  opt.targetReduction = stops.front().targetReduction;
  opt.maxError = stops.front().maxError;
  detail::SharedData shared;
  detail::Decimator d(input, opt, shared);
  std::vector<DecimateResult> visited = d.runStops(stops);
  std::vector<DecimateResult> results(levels.size());
  for (std::size_t k = 0; k < order.size(); ++k)
  {
    results[order[k]] = std::move(visited[k]);
  }
  return results;
}

std::vector<DecimateResult> decimateChain(const TriangleMesh& input,
  const std::vector<double>& keepFractions, const DecimateOptions& options)
{
  std::vector<LodLevel> levels;
  for (const double f : keepFractions)
  {
    levels.push_back({ f, -1 });
  }
  return decimateChain(input, levels, options);
}
} // namespace um
