// makeLevels(): the levels of detail of `urbanmesh export`. The one place to swap in the LOD
// chain (um::decimateChain: every level from one collapse sequence) at merge.
#include "umCliExport.h"

namespace umCli
{
std::vector<um::TriangleMesh> makeLevels(
  const um::TriangleMesh& input, const std::vector<double>& keep, const um::DecimateOptions& options)
{
  std::vector<um::TriangleMesh> levels;
  for (double k : keep)
  {
    if (k >= 1.0)
    {
      levels.push_back(input);
      continue;
    }
    um::DecimateOptions o = options;
    o.targetReduction = 1.0 - k;
    levels.push_back(um::decimate(input, o).mesh);
  }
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
