// The tool centre point (TCP): a frame fixed to one body, named by a site ("tcp",
// "attachment_site") or, since URDF has no sites, by a body and an offset in the body's frame
// ("wrist_3_link:0,0,0.15", metres; "wrist_3_link" alone is the body's origin).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <optional>
#include <string>

#include "src/core/pose.h"

namespace urplan {

struct Tcp {
  std::string name;                               // as the user gave it, for messages and JSON
  int body = -1;                                  // the body it is fixed to
  int site = -1;                                  // the site it is, or -1 for a body and an offset
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  // in the body's frame
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();  // in the body's frame

  // From d's xpos and xmat of `body` (after mj_kinematics, or the collision checker's data, which
  // places the arm's bodies): no site_xpos needed.
  Eigen::Vector3d WorldPoint(const mjData* d) const;
  Pose WorldPose(const mjData* d) const;
};

// The TCP that `spec` names in m: a site of exactly that name wins; else "BODY" or "BODY:X,Y,Z"
// names a body (the offset in metres, in its frame). Returns nothing when a plain name matches
// neither (the caller decides whether a TCP is needed). Throws InputError naming `spec` when the
// part after ':' is not three finite numbers, or when a body with an offset does not exist.
std::optional<Tcp> ResolveTcp(const mjModel* m, const std::string& spec);

// "sites are: a, b; bodies are: c, d" (the world body left out), for messages.
std::string TcpCandidates(const mjModel* m);

}  // namespace urplan
