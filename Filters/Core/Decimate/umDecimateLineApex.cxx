// Decimator, FeaturePenalty::Lines with lineApexRadius > 0: the line vertices moved onto the
// intersection of their crease's two side planes before the decimation (see umDecimate.h,
// DecimateOptions::lineApexRadius).
#include "umDecimator.h"
#include "umParallel.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace um
{
namespace detail
{
namespace
{
Vec3 faceCross(const ScratchVec<Vertex>& V, const Face& fc)
{
  const Vec3& p0 = V[fc.v[0]].p;
  return (V[fc.v[1]].p - p0).cross(V[fc.v[2]].p - p0);
}
} // namespace

// The apex point of line vertex v: the closest point to it of the line where the two side
// planes of its crease meet. The sides are told apart by the normals of the two faces of one
// of its feature edges; only faces away from the rounded band (centroid farther than inner
// across the crease, whose direction is that of the two normals' cross product) are fit.
// False when there is no such point (a side with fewer than two faces, planes less than 20
// degrees apart, a move longer than outer).
bool Decimator::apexOf(std::int32_t v, double inner, double outer, Vec3& apex) const
{
  const Vec3 p = V[v].p;
  // the two faces of a feature edge at v
  std::int32_t f1 = -1, other = -1;
  walkConst(v,
    [&](std::int32_t, std::int32_t f, std::int32_t k)
    {
      if (f1 < 0 && (FE[f] >> k & 1))
      {
        f1 = f;
        other = F[f].v[(k + 1) % 3];
      }
    });
  if (f1 < 0)
  {
    return false;
  }
  std::int32_t f2 = -1;
  walkConst(v,
    [&](std::int32_t, std::int32_t f, std::int32_t k)
    {
      if (f != f1 && F[f].v[(k + 2) % 3] == other)
      {
        f2 = f;
      }
    });
  if (f2 < 0)
  {
    return false;
  }
  const Vec3 n1 = faceCross(V, F[f1]).normalized(), n2 = faceCross(V, F[f2]).normalized();
  const Vec3 split = n1 - n2;
  const Vec3 along = n1.cross(n2).normalized();
  if (!along.allFinite())
  {
    return false;
  }
  // the faces of the vertices within `outer`, grown from v along edges
  std::vector<std::int32_t> verts{ v }, faces;
  for (std::size_t i = 0; i < verts.size() && verts.size() < 4096; ++i)
  {
    walkConst(verts[i],
      [&](std::int32_t, std::int32_t f, std::int32_t k)
      {
        faces.push_back(f);
        for (int j = 1; j <= 2; ++j)
        {
          const std::int32_t x = F[f].v[(k + j) % 3];
          if ((V[x].p - p).squaredNorm() <= outer * outer &&
            std::find(verts.begin(), verts.end(), x) == verts.end())
          {
            verts.push_back(x);
          }
        }
      });
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  Vec3 nSum[2] = { Vec3::Zero(), Vec3::Zero() };
  double dSum[2] = { 0, 0 }, aSum[2] = { 0, 0 };
  int count[2] = { 0, 0 };
  for (const std::int32_t f : faces)
  {
    const Face& fc = F[f];
    const Vec3 c = (V[fc.v[0]].p + V[fc.v[1]].p + V[fc.v[2]].p) / 3.0;
    // distance across the crease: the band continues along it
    const Vec3 d = c - p;
    const double r = (d - d.dot(along) * along).norm();
    const Vec3 n2a = faceCross(V, fc);
    const double a = n2a.norm();
    if (r < inner || r > outer || !(a > 0))
    {
      continue;
    }
    const Vec3 n = n2a / a;
    const int side = n.dot(split) > 0 ? 0 : 1;
    nSum[side] += a * n;
    dSum[side] += a * n.dot(c);
    aSum[side] += a;
    ++count[side];
  }
  if (count[0] < 2 || count[1] < 2)
  {
    return false;
  }
  Vec3 n[2];
  double off[2];
  for (int s = 0; s < 2; ++s)
  {
    const double len = nSum[s].norm();
    if (!(len > 0))
    {
      return false;
    }
    n[s] = nSum[s] / len;
    off[s] = dSum[s] / aSum[s];
  }
  const double cosAngle = n[0].dot(n[1]);
  if (cosAngle > std::cos(20.0 * M_PI / 180.0))
  {
    return false;
  }
  // x = p - l0 n0 - l1 n1 on both planes: the 2x2 Gram system
  const double r0 = n[0].dot(p) - off[0], r1 = n[1].dot(p) - off[1];
  const double det = 1.0 - cosAngle * cosAngle;
  const double l0 = (r0 - cosAngle * r1) / det, l1 = (r1 - cosAngle * r0) / det;
  apex = p - l0 * n[0] - l1 * n[1];
  return apex.allFinite() && (apex - p).squaredNorm() <= outer * outer;
}

// Every line vertex (kLine, not a corner) that has an apex moves there, unless that flips one
// of its faces (then it stays: tested after all moves, so a neighbour's move counts). The
// apexes are found in parallel from the input positions, applied serially: the result does not
// depend on the threads.
void Decimator::moveLinesToApex()
{
  double len = 0;
  std::size_t edges = 0;
  for (std::size_t f = 0; f < NF; ++f)
  {
    const Face& fc = F[f];
    if (fc.v[0] < 0)
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      len += (V[fc.v[(k + 1) % 3]].p - V[fc.v[k]].p).norm();
      ++edges;
    }
  }
  if (!edges)
  {
    return;
  }
  const double outer = Opt.lineApexRadius * len / static_cast<double>(edges);
  std::vector<std::int32_t> line;
  for (std::size_t v = 0; v < NV; ++v)
  {
    if ((V[v].flags & kLine) && !(V[v].flags & kCorner))
    {
      line.push_back(static_cast<std::int32_t>(v));
    }
  }
  std::vector<Vec3> apex(line.size());
  std::vector<std::uint8_t> found(line.size(), 0);
  parallelFor(
    line.size(), [&](std::size_t i) { found[i] = apexOf(line[i], 0.4 * outer, outer, apex[i]); },
    Opt.threads, 64);
  std::vector<Vec3> old(line.size());
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    old[i] = V[line[i]].p;
    if (found[i])
    {
      V[line[i]].p = apex[i];
    }
  }
  // A face whose normal turned by 90 degrees or more against the input positions of its
  // corners refuses the move of its moved corners. Passes until none is refused: moving one
  // back can turn a face of a neighbour that passed, and each vertex moves back at most once.
  auto inputPosition = [&](std::int32_t x)
  {
    const auto it = std::lower_bound(line.begin(), line.end(), x);
    return (it != line.end() && *it == x) ? old[it - line.begin()] : V[x].p;
  };
  for (bool refused = true; refused;)
  {
    refused = false;
    for (std::size_t i = 0; i < line.size(); ++i)
    {
      if (!found[i])
      {
        continue;
      }
      bool flips = false;
      walkConst(line[i],
        [&](std::int32_t, std::int32_t f, std::int32_t)
        {
          const Face& fc = F[f];
          const Vec3 q0 = inputPosition(fc.v[0]);
          const Vec3 before = (inputPosition(fc.v[1]) - q0).cross(inputPosition(fc.v[2]) - q0);
          flips = flips || !(faceCross(V, fc).dot(before) > 0);
        });
      if (flips)
      {
        V[line[i]].p = old[i];
        found[i] = 0;
        refused = true;
      }
    }
  }
  Res.lineVerticesMoved = static_cast<std::size_t>(std::count(found.begin(), found.end(), 1));
}
} // namespace detail
} // namespace um
