// MuJoCo's own judgement of a configuration, for tests that hold urplan's certificates to it:
// mj_kinematics + mj_collision on a copy of the scene's model with every geom and pair margin 0,
// keeping the contacts of pairs with a geom on the arm, less the body pairs the scene's user
// excluded (Scene::user_excluded).
#pragma once

#include <cstdint>
#include <set>
#include <utility>

#include "src/core/types.h"
#include "src/model/mujoco_ptr.h"
#include "src/model/scene.h"

namespace urplan::testing {

class MujocoJudge {
 public:
  explicit MujocoJudge(const Scene& scene);
  // The geom pairs (smaller id first) in contact at q.
  std::set<std::pair<int, int>> Contacts(const JointVector& q);
  // The deepest contact's distance at q (negative: penetration), or +inf when there is none.
  double Depth(const JointVector& q);
  // The deepest contact on the segment a-b, sampled at most kStep radians apart on every joint.
  double SegmentDepth(const JointVector& a, const JointVector& b);
  static constexpr double kStep = 0.02 * kPi / 180;  // 0.02°
  // Configurations judged so far.
  std::int64_t samples() const { return samples_; }

 private:
  // Places q and collides; the contacts kept are d_->contact[i] for i in kept_.
  void Collide(const JointVector& q);

  const Scene& scene_;
  ModelPtr m_;
  DataPtr d_;
  std::set<std::pair<int, int>> excluded_;
  std::vector<int> kept_;
  std::int64_t samples_ = 0;
};

}  // namespace urplan::testing
