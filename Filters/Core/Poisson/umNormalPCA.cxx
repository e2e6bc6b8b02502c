// The unsigned PCA normal of one neighbourhood (umNormalEstimation.h: eigenvector of the
// smallest eigenvalue of the covariance).
#include "umNormalEstimationInternal.h"

#include <Eigen/Eigenvalues>

namespace um
{
namespace detail
{
namespace normals
{
Vec3 pcaNormal(const std::vector<Vec3>& pts, const std::uint32_t* idx, std::size_t k)
{
  Vec3 mean = Vec3::Zero();
  for (std::size_t j = 0; j < k; ++j)
  {
    mean += pts[idx[j]];
  }
  mean /= static_cast<double>(k);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < k; ++j)
  {
    const Vec3 d = pts[idx[j]] - mean;
    cov += d * d.transpose();
  }
  if (!(cov.norm() > 0))
  {
    return Vec3(0, 0, 1);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.compute(cov / cov.norm()); // iterative solver: robust for nearly degenerate cases
  Vec3 n = es.eigenvectors().col(0);
  if (!n.allFinite() || n.norm() == 0)
  {
    return Vec3(0, 0, 1);
  }
  n.normalize();
  // deterministic sign before orientation: largest component positive
  int m = 0;
  n.cwiseAbs().maxCoeff(&m);
  if (n[m] < 0)
  {
    n = -n;
  }
  return n;
}
} // namespace normals
} // namespace detail
} // namespace um
