// The regular grid of the tests: a height field, a tilted plane or a terrain is a grid of quads
// with its points placed by the caller.
#pragma once

#include "umTypes.h"

#include <cstdint>

namespace um
{
/// nx x ny quads, each cut along its (i,j)-(i+1,j+1) diagonal into the triangles
/// (i,j) (i+1,j) (i+1,j+1) and (i,j) (i+1,j+1) (i,j+1): 2 nx ny triangles, counter-clockwise
/// seen from +z when point(i, j) runs along +x with i and along +y with j. Vertex (i,j) is
/// number j (nx+1) + i; point() is called in that order (rows of j, i inner), so a random
/// generator inside it gives the same mesh every time.
/// @param nx, ny quads along i and j (>= 1)
/// @param point  Vec3(int i, int j) for i in [0,nx], j in [0,ny]
template <class Point>
TriangleMesh makeGrid(int nx, int ny, Point&& point)
{
  TriangleMesh m;
  m.points.reserve(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1));
  for (int j = 0; j <= ny; ++j)
  {
    for (int i = 0; i <= nx; ++i)
    {
      m.points.push_back(point(i, j));
    }
  }
  auto id = [nx](int i, int j) { return static_cast<std::int32_t>(j * (nx + 1) + i); };
  m.triangles.reserve(2 * static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      m.triangles.push_back(Tri{ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      m.triangles.push_back(Tri{ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  return m;
}
} // namespace um
