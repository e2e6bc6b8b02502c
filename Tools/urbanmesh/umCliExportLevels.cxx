// makeLevels(): the levels of detail of `urbanmesh export`, snapshots of one collapse sequence.
#include "umCliExport.h"
#include "umDecimateChain.h"

namespace umCli
{
std::vector<um::TriangleMesh> makeLevels(const um::TriangleMesh& input,
  const std::vector<double>& keep, const um::DecimateOptions& options)
{
  // Every level below 1 from ONE run (um::decimateChain), so a coarser level only removes what
  // the finer one had and the chain costs about one decimation; keep >= 1 is the input itself.
  std::vector<double> fractions;
  for (double k : keep)
    if (k < 1.0)
      fractions.push_back(k);
  std::vector<um::DecimateResult> chain;
  if (!fractions.empty())
    chain = um::decimateChain(input, fractions, options);
  std::vector<um::TriangleMesh> levels;
  std::size_t next = 0;
  for (double k : keep)
    levels.push_back(k >= 1.0 ? input : std::move(chain[next++].mesh));
  return levels;
}

um::DecimateOptions defaultExportDecimateOptions(int threads)
{
  um::DecimateOptions o; // the core's defaults are vtkFeaturePreservingDecimate's
  // No featureMask: plain QEM, as the filter with FeaturePenalty NONE (a plain mesh has no marks).
  o.threads = threads;
  return o;
}
} // namespace umCli
