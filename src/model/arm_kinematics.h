// Forward kinematics of the arm's moving bodies only, for collision queries. mj_kinematics
// recomputes every body, geom and site of the model; the environment and the robot's base never
// move, so a checker computes them once and then updates only the bodies the arm carries (hinge
// and slide joints, composed with rotation matrices). Agrees with mj_kinematics to ~1e-15.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

namespace urplan {

class ArmKinematics {
 public:
  // `arm_root`: the body carrying the arm's first joint. Supported when every joint in its
  // subtree is a hinge or a slide and no body there is a mocap body.
  ArmKinematics(const mjModel* m, int arm_root);

  bool supported() const { return supported_; }
  // Updates xpos/xmat of the arm's bodies, xanchor/xaxis of their joints (as mj_kinematics
  // places them: each joint's frame after the body's earlier joints) and geom_xpos/geom_xmat of
  // their geoms from d->qpos.
  // The rest of d must hold mj_kinematics results (for any configuration).
  // With geom_frames false only the third column (the z axis) of each geom's geom_xmat is
  // computed, which is all a sphere's or capsule's segment needs; CompleteGeomFrames then fills
  // in the rest for the same configuration.
  void Update(const mjModel* m, mjData* d, bool geom_frames = true) const;
  void CompleteGeomFrames(mjData* d) const;

 private:
  // Row-major 3x3 matrices and 3-vectors as plain arrays: the update is a few hundred flops,
  // where Eigen's maps over mjData cost as much again.
  struct Joint {
    bool hinge = true;
    int id = 0;
    int qpos = 0;
    double qpos0 = 0;
    double axis[3] = {0, 0, 0}, pos[3] = {0, 0, 0};
    bool pos_zero = false;     // the joint sits at the body's origin
    int coordinate_axis = -1;  // 0, 1, 2 when the axis is +-x, +-y or +-z exactly
    double axis_sign = 1.0;
  };
  struct Geom {
    int id = 0;
    double pos[3] = {0, 0, 0};
    double rot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    bool identity = false;
  };
  struct Body {
    int id = 0, parent = 0;
    double pos[3] = {0, 0, 0};
    double rot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    bool rot_identity = false;
    std::vector<Joint> joints;
    std::vector<Geom> geoms;
  };
  bool supported_ = true;
  std::vector<Body> bodies_;  // in MuJoCo's order: parents before children
};

}  // namespace urplan
