// A 3D kd-tree over a point array (nanoflann from Debian's libnanoflann-dev, header-only).
//
// Queries are const and thread-safe; the tree is built once, single-threaded, so query results
// (including the order of ties) do not depend on the thread count.
#pragma once

#include "umTypes.h"

#include <nanoflann.hpp>

#include <memory>
#include <utility>
#include <vector>

namespace um
{
class KdTree
{
public:
  /// @param points  the point array; must outlive the tree and stay unchanged.
  explicit KdTree(const std::vector<Vec3>& points, int leafSize = 16)
    : Adaptor{ &points }
    , Index(3, Adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leafSize))
  {
  }

  std::size_t size() const { return Adaptor.Points->size(); }

  /// k nearest neighbours of q (q itself included when it is in the set), nearest first.
  /// @param[out] idx   indices, resized to the number found (min(k, size())).
  /// @param[out] dist2 squared distances, same order.
  void knn(
    const Vec3& q, std::size_t k, std::vector<std::uint32_t>& idx, std::vector<double>& dist2) const
  {
    idx.resize(k);
    dist2.resize(k);
    const std::size_t found = Index.knnSearch(q.data(), k, idx.data(), dist2.data());
    idx.resize(found);
    dist2.resize(found);
  }

  /// All points strictly within `radius` of q, sorted by distance when `sorted`.
  /// @param[out] out pairs (index, squared distance).
  void radius(const Vec3& q, double radius, std::vector<std::pair<std::uint32_t, double>>& out,
    bool sorted = true) const
  {
    out.clear();
    nanoflann::SearchParams params;
    params.sorted = sorted;
    Index.radiusSearch(q.data(), radius * radius, out, params);
  }

private:
  struct PointsAdaptor
  {
    const std::vector<Vec3>* Points;
    std::size_t kdtree_get_point_count() const { return Points->size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*Points)[i][d]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const
    {
      return false;
    }
  };
  using IndexType =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
      PointsAdaptor, 3, std::uint32_t>;

  PointsAdaptor Adaptor;
  IndexType Index;
};
} // namespace um
