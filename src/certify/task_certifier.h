// Certifies a task's whole motion (src/core/task_motion.h) with the parts where they are: a move's
// movej segments with Certifier, a line with CertifyLine (continuously, along the inverse
// kinematics the controller follows), each on the scene as the task has changed it so far
// (TaskWorld): objects attached at the TCP move with it and collide with the environment and the
// arm except the gripper's links; released objects stay where they were let go.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "src/certify/line_certifier.h"
#include "src/core/task_motion.h"
#include "src/model/scene.h"

namespace urplan {

// The scene as a task changes it. Attach and detach are applied in order; SceneFor gives the
// scene a motion step runs in. On the motion step just before an attach (the approach) and just
// after a detach (the retreat), the object is not checked against its gripper's links either:
// they touch it at the grasp.
class TaskWorld {
 public:
  // Throws InputError, naming the step, for an object that is not in the scene or is part of the
  // robot, a gripper link that is not an arm body, an attach of an object already attached, a
  // detach of one not attached.
  TaskWorld(std::shared_ptr<const Scene> base, const TaskMotion& motion);

  // Applies step i when it is an attach or detach, with the arm at q (nothing otherwise).
  void Apply(std::size_t i, const JointVector& q);
  // The scene motion step i runs in (after Apply of every earlier step).
  std::shared_ptr<const Scene> SceneFor(std::size_t i);
  // The objects carried now, by name.
  std::vector<std::string> Carried() const;
  const Scene& base() const { return *base_; }
  // The geoms of `object` (a body's geoms, or one geom), as the task's checks resolve it.
  const std::vector<int>& Geoms(const std::string& object) const {
    return objects_.at(object).geoms;
  }
  // Every placement now (for playback of the state after step i).
  std::vector<GeomPlacement> Placements(std::size_t step) const;

 private:
  struct Object {
    std::vector<int> geoms;
    std::vector<int> gripper;  // bodies
    enum class State { kHome, kCarried, kReleased } state = State::kHome;
    std::vector<Pose> local;  // per geom: in the TCP body's frame (carried) or world (released)
  };
  std::shared_ptr<const Scene> base_;
  const TaskMotion& motion_;
  std::map<std::string, Object> objects_;
  std::vector<std::vector<std::string>>
      grasp_;  // per step: objects in the grasp (approach/retreat)
};

struct TaskCertifyOptions {
  double padding = 0.001;
  double max_joint_speed = kPi;  // rad/s, for lines at their tool speed
  double min_singular_value = 0.01;
};

struct TaskStepCertificate {
  bool certified = false;
  std::string refusal;
  std::vector<std::string> carried;  // objects carried during the step
  double min_clearance = 0.0;        // smallest pair distance the certificates saw (metres)
  std::int64_t checks = 0;           // configurations queried
  double certify_ms = 0.0;           // wall time (figures only)
  JointVector end = JointVector::Zero();
  // Lines: the certificate (pieces, deviation bounds) and the line's length.
  LineCertificate line;
  double length = 0.0;
  int branch = -1;
};

struct TaskCertificate {
  bool certified = false;
  std::string refusal;  // "step 3 (line): at s = ..."
  int failed_step = -1;
  std::vector<TaskStepCertificate> steps;  // one per motion step, those certified and the failed
  JointVector end = JointVector::Zero();
  double certify_ms = 0.0;
};

// Throws InputError for a task the world refuses (TaskWorld) or an arm without the closed form
// when the task has lines. A motion that is not collision-free, a line the controller could not
// run, or a move that does not start where the previous step ended: not certified, with where.
TaskCertificate CertifyTask(const std::shared_ptr<const Scene>& base, const TaskMotion& motion,
                            const TaskCertifyOptions& options = {});

// One motion step on its scene, from `q` (the step's start): for the planner of `urplan task plan`,
// which certifies each step as it goes.
TaskStepCertificate CertifyTaskStep(const std::shared_ptr<const Scene>& scene,
                                    const TaskMotionStep& step, const JointVector& q,
                                    const TaskCertifyOptions& options);

}  // namespace urplan
