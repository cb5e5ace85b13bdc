#include "tests/mujoco_judge.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace urplan::testing {

MujocoJudge::MujocoJudge(const Scene& scene) : scene_(scene), m_(CopyModel(scene.model())) {
  m_->nconmax = 5000;
  for (int g = 0; g < m_->ngeom; ++g) m_->geom_margin[g] = 0;
  for (int p = 0; p < m_->npair; ++p) m_->pair_margin[p] = 0;
  d_ = MakeData(m_.get());
  for (const std::string& pair : scene.user_excluded()) {
    const auto [a, b] = ParseBodyPair(pair, "exclude");
    const int b1 = mj_name2id(m_.get(), mjOBJ_BODY, a.c_str());
    const int b2 = mj_name2id(m_.get(), mjOBJ_BODY, b.c_str());
    excluded_.insert({std::min(b1, b2), std::max(b1, b2)});
  }
}

void MujocoJudge::Collide(const JointVector& q) {
  ++samples_;
  mju_copy(d_->qpos, m_->qpos0, m_->nq);
  scene_.SetArmQpos(q, d_->qpos);
  mj_kinematics(m_.get(), d_.get());
  mj_collision(m_.get(), d_.get());
  kept_.clear();
  for (int i = 0; i < d_->ncon; ++i) {
    const int g1 = d_->contact[i].geom1, g2 = d_->contact[i].geom2;
    if (scene_.geom_role(g1) != GeomRole::kArm && scene_.geom_role(g2) != GeomRole::kArm) continue;
    const int b1 = m_->geom_bodyid[g1], b2 = m_->geom_bodyid[g2];
    if (excluded_.count({std::min(b1, b2), std::max(b1, b2)})) continue;
    kept_.push_back(i);
  }
}

std::set<std::pair<int, int>> MujocoJudge::Contacts(const JointVector& q) {
  Collide(q);
  std::set<std::pair<int, int>> out;
  for (const int i : kept_) {
    const int g1 = d_->contact[i].geom1, g2 = d_->contact[i].geom2;
    out.insert({std::min(g1, g2), std::max(g1, g2)});
  }
  return out;
}

double MujocoJudge::Depth(const JointVector& q) {
  Collide(q);
  double worst = std::numeric_limits<double>::infinity();
  for (const int i : kept_) worst = std::min(worst, d_->contact[i].dist);
  return worst;
}

double MujocoJudge::SegmentDepth(const JointVector& a, const JointVector& b) {
  const int n = 1 + static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / kStep));
  double worst = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) worst = std::min(worst, Depth(a + (b - a) * (double(i) / n)));
  return worst;
}

}  // namespace urplan::testing
