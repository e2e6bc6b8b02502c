// Vertex normals of a level for the glb writer: computed from the level itself, because a
// decimated vertex has moved and its input normal no longer describes the faces around it.
#include "umGlb.h"
#include "umMeshNormals.h"

namespace um
{
std::vector<std::array<float, 3>> vertexNormals(const TriangleMesh& mesh)
{
  // Area weights: a sliver next to a big face barely tilts it. A vertex with no usable normal
  // gets +z (glTF wants unit normals).
  const std::vector<Vec3> unit = areaWeightedVertexNormals(mesh);
  std::vector<std::array<float, 3>> out(unit.size());
  for (std::size_t i = 0; i < unit.size(); ++i)
  {
    const Vec3 n = unit[i] == Vec3::Zero() ? Vec3(0, 0, 1) : unit[i];
    out[i] = { static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()) };
  }
  return out;
}
} // namespace um
