#include "src/core/task_motion.h"

#include <algorithm>

namespace urplan {

const char* TaskStepKindName(TaskMotionStep::Kind kind) {
  switch (kind) {
    case TaskMotionStep::Kind::kMove:
      return "move";
    case TaskMotionStep::Kind::kLine:
      return "line";
    case TaskMotionStep::Kind::kIo:
      return "io";
    case TaskMotionStep::Kind::kSleep:
      return "sleep";
    case TaskMotionStep::Kind::kAttach:
      return "attach";
    case TaskMotionStep::Kind::kDetach:
      return "detach";
  }
  return "?";
}

bool SameTaskMotion(const TaskMotion& a, const TaskMotion& b) {
  if (a.start != b.start || a.steps.size() != b.steps.size()) return false;
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    const TaskMotionStep &x = a.steps[i], &y = b.steps[i];
    if (x.kind != y.kind) return false;
    switch (x.kind) {
      case TaskMotionStep::Kind::kMove:
        // The targets: a move's first waypoint is wherever the step before ended (a line's end
        // is the inverse kinematics of its target, which a program does not state).
        if (x.path.size() != y.path.size() ||
            !std::equal(x.path.begin() + 1, x.path.end(), y.path.begin() + 1) ||
            x.move.a != y.move.a || x.move.v != y.move.v || x.move.t != y.move.t ||
            x.move.r != y.move.r) {
          return false;
        }
        break;
      case TaskMotionStep::Kind::kLine:
        if (x.target != y.target || x.a != y.a || x.v != y.v) return false;
        break;
      case TaskMotionStep::Kind::kIo:
        if (x.tool != y.tool || x.pin != y.pin || x.value != y.value) return false;
        break;
      case TaskMotionStep::Kind::kSleep:
        if (x.seconds != y.seconds) return false;
        break;
      case TaskMotionStep::Kind::kAttach:
        if (x.payload_mass != y.payload_mass || x.payload_cog != y.payload_cog) return false;
        [[fallthrough]];
      case TaskMotionStep::Kind::kDetach:
        if (x.object != y.object || x.gripper != y.gripper) return false;
        break;
    }
  }
  return true;
}

}  // namespace urplan
