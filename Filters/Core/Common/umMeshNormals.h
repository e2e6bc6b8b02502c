// Face and vertex normals of a triangle mesh, shared by the decimator's fit and the glb writer.
#pragma once

#include "umTypes.h"

#include <cmath>
#include <vector>

namespace um
{
/// Twice the area times the unit normal of triangle t (the unnormalised cross product, so a
/// sum of them weights each face by its area).
inline Vec3 areaNormal(const std::vector<Vec3>& points, const Tri& t)
{
  return (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
}

/// Area-weighted unit vertex normals of a mesh; zero at a vertex with no face, or whose faces'
/// normals cancel (or overflow), so the caller chooses what such a vertex gets.
/// @param mesh points and triangles (indices in range)
inline std::vector<Vec3> areaWeightedVertexNormals(const TriangleMesh& mesh)
{
  std::vector<Vec3> n(mesh.points.size(), Vec3::Zero());
  for (const Tri& t : mesh.triangles)
  {
    const Vec3 a = areaNormal(mesh.points, t);
    for (int k = 0; k < 3; ++k)
    {
      n[t[k]] += a;
    }
  }
  for (Vec3& v : n)
  {
    const double len = v.norm();
    v = len > 0 && std::isfinite(len) ? Vec3(v / len) : Vec3::Zero();
  }
  return n;
}
} // namespace um
