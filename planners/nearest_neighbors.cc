#include "planners/nearest_neighbors.h"

// nanoflann 1.4's dynamic index trips GCC's -Wmaybe-uninitialized in its own templates (clang has
// no such warning, and an unknown one is itself a warning there).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>

namespace urplan {

struct NearestNeighbors::Index {
  // The dataset interface nanoflann reads the points through.
  struct Points {
    const std::vector<JointVector>* points;
    std::size_t kdtree_get_point_count() const { return points->size(); }
    double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][dim]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Tree =
      nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, Points>,
                                                 Points, kArmJoints>;

  explicit Index(const std::vector<JointVector>* points)
      : dataset{points}, tree(kArmJoints, dataset, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
  Points dataset;
  Tree tree;
};

NearestNeighbors::NearestNeighbors() : index_(std::make_unique<Index>(&points_)) {}
NearestNeighbors::~NearestNeighbors() = default;

int NearestNeighbors::Add(const JointVector& q) {
  points_.push_back(q);
  const auto i = static_cast<std::uint32_t>(points_.size() - 1);
  index_->tree.addPoints(i, i);
  return static_cast<int>(i);
}

void NearestNeighbors::Remove(int index) {
  index_->tree.removePoint(static_cast<std::size_t>(index));
}

int NearestNeighbors::Nearest(const JointVector& q) const {
  std::size_t index = 0;
  double distance = 0;
  nanoflann::KNNResultSet<double> result(1);
  result.init(&index, &distance);
  index_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return static_cast<int>(index);
}

int NearestByScan(const std::vector<JointVector>& points, const JointVector& q) {
  int best = 0;
  double best_distance = (points[0] - q).squaredNorm();
  for (int i = 1; i < static_cast<int>(points.size()); ++i) {
    const double d = (points[i] - q).squaredNorm();
    if (d < best_distance) {
      best = i;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace urplan
