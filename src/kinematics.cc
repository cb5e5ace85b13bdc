#include "src/kinematics.h"

namespace urplan {

Eigen::Vector4d Pose::quat() const {
  mjtNum mat[9], q[4];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) mat[3 * r + c] = rot(r, c);
  }
  mju_mat2Quat(q, mat);
  Eigen::Vector4d out(q[0], q[1], q[2], q[3]);
  out.normalize();
  return out[0] < 0 ? Eigen::Vector4d(-out) : out;
}

Kinematics::Kinematics(std::shared_ptr<const Scene> scene) : scene_(std::move(scene)) {
  data_ = mj_makeData(scene_->query_model());
}

Kinematics::~Kinematics() { mj_deleteData(data_); }

Pose Kinematics::SitePose(const JointVector& q, int site) {
  scene_->SetArmQpos(q, data_->qpos);
  mj_kinematics(scene_->query_model(), data_);
  Pose pose;
  for (int r = 0; r < 3; ++r) {
    pose.pos[r] = data_->site_xpos[3 * site + r];
    for (int c = 0; c < 3; ++c) pose.rot(r, c) = data_->site_xmat[9 * site + 3 * r + c];
  }
  return pose;
}

}  // namespace urplan
