// Shared value types of the UrbanMesh core: plain C++17 + Eigen, no VTK.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry> // cross products on Vec3 everywhere

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace um
{
using Vec3 = Eigen::Vector3d;
using Tri = std::array<std::int32_t, 3>;

/// An indexed triangle soup/mesh. Indices refer to `points`.
struct TriangleMesh
{
  std::vector<Vec3> points;
  std::vector<Tri> triangles;
};

/// Thrown by core algorithms on bad input; the VTK adapters turn it into vtkErrorMacro.
class Error : public std::runtime_error
{
public:
  explicit Error(const std::string& what)
    : std::runtime_error(what)
  {
  }
};

/// Progress report in [0,1]; return false to ask the algorithm to stop (abort).
/// An aborted algorithm throws um::Aborted, never returns a half-built result.
using ProgressCallback = std::function<bool(double)>;

class Aborted : public Error
{
public:
  Aborted()
    : Error("aborted by the caller")
  {
  }
};

/// Calls `cb(fraction)` if set, throws Aborted if it asks to stop.
inline void reportProgress(const ProgressCallback& cb, double fraction)
{
  if (cb && !cb(fraction))
  {
    throw Aborted();
  }
}

/// True when every coordinate is finite.
inline bool allFinite(const std::vector<Vec3>& pts)
{
  for (const Vec3& p : pts)
  {
    if (!p.allFinite())
    {
      return false;
    }
  }
  return true;
}
} // namespace um
