#include "umMeshTopology.h"

#include "umParallel.h"
#include "umRadixSort.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace um
{
MeshTopology buildTopology(const TriangleMesh& mesh, int threads)
{
  MeshTopology t;
  const std::size_t nf = mesh.triangles.size();
  const std::size_t nv = mesh.points.size();
  t.faceNormal.resize(nf);
  t.faceArea.resize(nf);
  t.faceCentroid.resize(nf);
  parallelFor(
    nf,
    [&](std::size_t f)
    {
      const Tri& tri = mesh.triangles[f];
      const Vec3& a = mesh.points[static_cast<std::size_t>(tri[0])];
      const Vec3& b = mesh.points[static_cast<std::size_t>(tri[1])];
      const Vec3& c = mesh.points[static_cast<std::size_t>(tri[2])];
      const Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      t.faceArea[f] = 0.5 * len;
      t.faceNormal[f] = len > 0 ? Vec3(n / len) : Vec3::Zero();
      t.faceCentroid[f] = (a + b + c) / 3.0;
    },
    threads, 4096);

  t.vertexFaceOffset.assign(nv + 1, 0);
  for (const Tri& tri : mesh.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ++t.vertexFaceOffset[static_cast<std::size_t>(tri[k]) + 1];
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    t.vertexFaceOffset[v + 1] += t.vertexFaceOffset[v];
  }
  t.vertexFaces.resize(t.vertexFaceOffset[nv]);
  {
    std::vector<std::uint32_t> fill(t.vertexFaceOffset.begin(), t.vertexFaceOffset.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
    {
      for (int k = 0; k < 3; ++k)
      {
        t.vertexFaces[fill[static_cast<std::size_t>(mesh.triangles[f][k])]++] =
          static_cast<std::int32_t>(f);
      }
    }
  }

  // Half-edges keyed by (min, max) corner, radix-sorted: equal keys become one edge.
  std::vector<std::uint64_t> key;
  std::vector<std::uint32_t> face;
  key.reserve(3 * nf);
  face.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
  {
    const Tri& tri = mesh.triangles[f];
    for (int k = 0; k < 3; ++k)
    {
      const std::uint32_t a = static_cast<std::uint32_t>(tri[k]);
      const std::uint32_t b = static_cast<std::uint32_t>(tri[(k + 1) % 3]);
      if (a == b)
      {
        continue;
      }
      key.push_back((static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b));
      face.push_back(static_cast<std::uint32_t>(f));
    }
  }
  radixSortByKey(key, face, threads);
  double lengthSum = 0;
  for (std::size_t i = 0; i < key.size();)
  {
    std::size_t j = i + 1;
    while (j < key.size() && key[j] == key[i])
    {
      ++j;
    }
    const std::int32_t a = static_cast<std::int32_t>(key[i] >> 32);
    const std::int32_t b = static_cast<std::int32_t>(key[i] & 0xffffffffu);
    t.edges.push_back({ a, b });
    t.edgeFaces.push_back({ static_cast<std::int32_t>(face[i]),
      j - i > 1 ? static_cast<std::int32_t>(face[i + 1]) : -1 });
    t.edgeFaceCount.push_back(static_cast<std::uint8_t>(std::min<std::size_t>(3, j - i)));
    lengthSum +=
      (mesh.points[static_cast<std::size_t>(a)] - mesh.points[static_cast<std::size_t>(b)]).norm();
    i = j;
  }
  t.meanEdgeLength = t.edges.empty() ? 0.0 : lengthSum / static_cast<double>(t.edges.size());
  return t;
}
} // namespace um
