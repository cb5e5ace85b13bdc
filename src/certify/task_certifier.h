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
// scene a motion step runs in. An object is a scene body with every body below it (all carried
// together, rigidly), or one geom. On the motion step just before an attach (the approach) and
// just after a detach (the retreat), the object's pairs with the gripper's links are exempt from
// the padding, but only as far as at the grasp: CertificationScene bounds each such pair by its
// distance at the grasp configuration (the approach's end, the retreat's start).
class TaskWorld {
 public:
  // Throws InputError, naming the step, for an object that is not in the scene, is part of the
  // robot, has a joint inside it (other than one free joint of its own body) or is held by an
  // equality; a gripper link that is not an arm body rigid with the TCP's body (no joint between
  // them); an attach of an object already attached, a detach of one not attached.
  TaskWorld(std::shared_ptr<const Scene> base, const TaskMotion& motion);

  // Applies step i when it is an attach or detach, with the arm at q (nothing otherwise).
  void Apply(std::size_t i, const JointVector& q);
  // The scene motion step i runs in (after Apply of every earlier step), for planning: the
  // grasp's exemption is a blank there.
  std::shared_ptr<const Scene> SceneFor(std::size_t i);
  // The same scene with the grasp bounded, as certificates take it: `start` and `end` are the
  // step's first and last configurations. Null, with *refusal saying which pair, when a part and
  // a gripper link are closer at the grasp than kGraspSlack.
  std::shared_ptr<const Scene> BoundedSceneFor(std::size_t i, const JointVector& start,
                                               const JointVector& end, std::string* refusal);
  // Whether motion step i is an approach or a retreat of some object.
  bool IsGrasp(std::size_t i) const { return i < grasp_.size() && !grasp_[i].empty(); }
  // The objects carried now, by name.
  std::vector<std::string> Carried() const;
  const Scene& base() const { return *base_; }
  const std::shared_ptr<const Scene>& base_scene() const { return base_; }
  // The geoms of `object` (a body's geoms and its descendants', or one geom).
  const std::vector<int>& Geoms(const std::string& object) const {
    return objects_.at(object).geoms;
  }
  // Every placement now (for playback of the state after step i).
  std::vector<GeomPlacement> Placements(std::size_t step) const;
  // The index of the first motion step (steps.size() when there is none): the attaches and
  // detaches before it are the world the program starts in (a task whose first step is an
  // attach starts holding the part).
  std::size_t FirstMotionStep() const;

 private:
  struct Object {
    std::vector<int> geoms;
    std::vector<int> gripper;  // bodies
    enum class State { kHome, kCarried, kReleased } state = State::kHome;
    std::vector<Pose> local;  // per geom: in the TCP body's frame (carried) or world (released)
  };
  struct Grasp {
    std::string object;
    bool at_end = false;  // an approach: the grasp is the step's end (a retreat: its start)
  };
  // Resolves an object's name to its geoms; throws InputError (prefixed `where`).
  Object Resolve(const std::string& name, const std::string& where) const;
  std::shared_ptr<const Scene> base_;
  const TaskMotion& motion_;
  std::map<std::string, Object> objects_;
  std::vector<std::vector<Grasp>> grasp_;  // per step: objects in the grasp (approach/retreat)
};

// The closest a part and a gripper link may be at a grasp (metres): each bounded pair keeps its
// distance there less this, so that the approach can end at the grasp (a bound the grasp itself
// meets with room) and no motion about the grasp goes deeper than the grasp does.
inline constexpr double kGraspSlack = 1e-5;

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

// The end configuration of a motion step from q (a move's last waypoint, a line's inverse
// kinematics at its target); false, with *why, when a line cannot be built.
bool TaskStepEnd(const std::shared_ptr<const Scene>& scene, const TaskMotionStep& step,
                 const JointVector& q, JointVector* end, std::string* why);

// The scene motion step i of `world` is certified in, from q: TaskWorld::BoundedSceneFor about a
// grasp, SceneFor otherwise. Null with *refusal when the grasp cannot be bounded or the step's
// end cannot be found.
std::shared_ptr<const Scene> CertificationScene(TaskWorld& world, std::size_t i,
                                                const TaskMotionStep& step, const JointVector& q,
                                                std::string* refusal);

// One motion step on its scene, from `q` (the step's start): for the planner of `urplan task plan`,
// which certifies each step as it goes.
TaskStepCertificate CertifyTaskStep(const std::shared_ptr<const Scene>& scene,
                                    const TaskMotionStep& step, const JointVector& q,
                                    const TaskCertifyOptions& options);

}  // namespace urplan
