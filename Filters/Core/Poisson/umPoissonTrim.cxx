// Trimming of a screened Poisson mesh by the distance of its vertices to the samples.
#include "umScreenedPoisson.h"

#include <cstdint>
#include <string>
#include <vector>

namespace um
{
void trimBySampleDistance(PoissonResult& result, double maxDistance, TrimRule rule)
{
  TriangleMesh& m = result.mesh;
  const std::size_t nv = m.points.size();
  if (result.sampleDistance.size() != nv)
  {
    throw Error("trimBySampleDistance: sampleDistance has " +
      std::to_string(result.sampleDistance.size()) + " values for " + std::to_string(nv) +
      " vertices");
  }
  std::vector<char> far(nv);
  for (std::size_t i = 0; i < nv; ++i)
  {
    far[i] = !(result.sampleDistance[i] <= maxDistance);
  }
  std::vector<Tri> kept;
  kept.reserve(m.triangles.size());
  for (const Tri& t : m.triangles)
  {
    const int nfar = far[t[0]] + far[t[1]] + far[t[2]];
    const bool remove = rule == TrimRule::AnyVertexFar ? nfar > 0 : nfar == 3;
    if (!remove)
    {
      kept.push_back(t);
    }
  }
  std::vector<std::int32_t> remap(nv, -1);
  std::int32_t next = 0;
  for (Tri& t : kept)
  {
    for (std::int32_t& v : t)
    {
      if (remap[v] < 0)
      {
        remap[v] = next++;
      }
    }
  }
  // keep the original vertex order among the survivors
  std::vector<std::int32_t> order(nv, -1);
  next = 0;
  for (std::size_t i = 0; i < nv; ++i)
  {
    if (remap[i] >= 0)
    {
      order[i] = next++;
    }
  }
  for (Tri& t : kept)
  {
    for (std::int32_t& v : t)
    {
      v = order[v];
    }
  }
  auto compact = [&](auto& arr)
  {
    if (arr.size() != nv)
    {
      return;
    }
    std::size_t w = 0;
    for (std::size_t i = 0; i < nv; ++i)
    {
      if (order[i] >= 0)
      {
        arr[w++] = arr[i];
      }
    }
    arr.resize(w);
  };
  compact(m.points);
  compact(result.normals);
  compact(result.sampleDistance);
  compact(result.sampleDensity);
  m.triangles.swap(kept);
}
} // namespace um
