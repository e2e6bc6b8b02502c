// Vertex normals of a level for the glb writer: computed from the level itself, because a
// decimated vertex has moved and its input normal no longer describes the faces around it.
#include "umGlb.h"

#include <cmath>

namespace um
{
std::vector<std::array<float, 3>> vertexNormals(const TriangleMesh& mesh)
{
  // Area weights (the unnormalised cross product): a sliver next to a big face barely tilts it.
  std::vector<Vec3> sum(mesh.points.size(), Vec3::Zero());
  for (const Tri& t : mesh.triangles)
  {
    const Vec3 n =
      (mesh.points[t[1]] - mesh.points[t[0]]).cross(mesh.points[t[2]] - mesh.points[t[0]]);
    for (int k = 0; k < 3; ++k)
    {
      sum[t[k]] += n;
    }
  }
  std::vector<std::array<float, 3>> out(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i)
  {
    const double len = sum[i].norm();
    const Vec3 n = len > 0 && std::isfinite(len) ? Vec3(sum[i] / len) : Vec3(0, 0, 1);
    out[i] = { static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()) };
  }
  return out;
}
} // namespace um
