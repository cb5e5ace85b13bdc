#include "src/kinematics/kinematics.h"

namespace urplan {

Kinematics::Kinematics(std::shared_ptr<const Scene> scene) : scene_(std::move(scene)) {
  data_ = MakeData(scene_->query_model());
}

Pose Kinematics::SitePose(const JointVector& q, int site) {
  scene_->SetArmQpos(q, data_->qpos);
  mj_kinematics(scene_->query_model(), data_.get());
  Pose pose;
  for (int r = 0; r < 3; ++r) {
    pose.pos[r] = data_->site_xpos[3 * site + r];
    for (int c = 0; c < 3; ++c) pose.rot(r, c) = data_->site_xmat[9 * site + 3 * r + c];
  }
  return pose;
}

Pose Kinematics::TcpPose(const JointVector& q) { return FramePose(q, scene_->tcp()); }

Pose Kinematics::FramePose(const JointVector& q, const Tcp& frame) {
  scene_->SetArmQpos(q, data_->qpos);
  mj_kinematics(scene_->query_model(), data_.get());
  return frame.WorldPose(data_.get());
}

}  // namespace urplan
