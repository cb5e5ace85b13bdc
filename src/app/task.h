// Tasks (issue 26): `urplan task plan` plans every move of a task file on the scene as the task has
// changed it so far (parts attached at the TCP are carried around the obstacles), builds every
// line on the inverse kinematics the controller follows, and certifies each step as it goes
// (src/certify/task_certifier.h); the result is one TaskMotion and its certificate.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planners/registry.h"
#include "src/certify/task_certifier.h"
#include "src/core/task_motion.h"
#include "src/io/task_program.h"
#include "src/kinematics/inverse_kinematics.h"
#include "src/model/task_file.h"

namespace urplan {

struct TaskStepReport {
  int index = 0;
  TaskMotionStep::Kind kind = TaskMotionStep::Kind::kMove;
  double plan_ms = 0.0;            // planning (moves) or building the line's joint path (lines)
  double certify_ms = 0.0;         // certifying the step
  nlohmann::ordered_json planner;  // moves: the planner that ran and its seed-determined figures
};

struct TaskPlan {
  bool ok = false;
  std::string failure;  // "step 3 (line): ...", when not ok
  TaskMotion motion;    // every step, moves planned and lines resolved to base-frame targets
  TaskCertificate certificate;
  double padding = 0.0;  // the clearance certified (metres): the task's, or the caller's override
  std::vector<TaskStepReport> reports;  // one per motion step planned
  double total_ms = 0.0;
};

struct TaskPlanOptions {
  PlannerOptions planner;      // seed, limits; padding from the task unless overridden
  std::string planner_name;    // empty: the task's
  bool padding_given = false;  // planner.padding overrides the task's
};

// Throws InputError for what the task file or the scene refuse (an unknown planner or object, a
// start outside the limits or in collision). A move that cannot be planned or a line that cannot
// be run or certified is a failure (ok false), naming the step.
TaskPlan PlanTask(const TaskSpec& task, const std::shared_ptr<const Scene>& scene,
                  const TaskPlanOptions& options);

// The result file of a plan: the motion, the scene it ran on, the per-step certificates and
// the seed-determined figures (no wall times: the same task and seed give the same file).
TaskResultFile TaskResultOf(const TaskSpec& task, const Scene& scene, const TaskPlan& plan);

// Re-certifies a task's motion from scratch (CertifyTask) and, with a start tolerance > 0, the
// start guard's box (every configuration within it of the start, so the first movej from
// anywhere the guard lets through). Throws InputError as CertifyTask does.
struct TaskVerification {
  TaskCertificate certificate;
  bool guard_certified = true;
  std::string refusal;  // the first reason it is not verified
  bool verified() const { return certificate.certified && guard_certified; }
};
TaskVerification VerifyTask(const std::shared_ptr<const Scene>& scene, const TaskMotion& motion,
                            double padding, double start_tolerance);

// The program of a verified task motion: verified first, written, read back (TaskMotionOf) and
// compared with what was certified (SameTaskMotion). Nothing to write unless `text` is set.
struct ExportedTask {
  TaskVerification verification;
  std::string text;
  std::string refusal;
};
ExportedTask ExportTask(const std::shared_ptr<const Scene>& scene, const TaskResultFile& result,
                        const std::string& name, double start_tolerance);

// A task's motion in time, as the controller runs it: a move's movej segments with the movej
// profile (stopping at every waypoint: r = 0), a line with movel's trapezoid along the line (tool
// acceleration a, speed v) on the inverse kinematics of its branch, a sleep as a hold; outputs,
// attach and detach take no time. Each sample knows its step, so that the part is drawn where the
// task has it (carried or released).
struct TaskTimeline {
  struct Piece {
    std::size_t step = 0;  // index into motion.steps
    double start = 0.0, duration = 0.0;
  };
  std::vector<Piece> pieces;
  double duration = 0.0;
  // Per step, the scene it runs in (TaskWorld::SceneFor after the steps before it).
  std::vector<std::shared_ptr<const Scene>> scenes;
  // The joints at time t (clamped to [0, duration]) and the step running then.
  JointVector At(double t, std::size_t* step) const;

  // Internals of At: per piece, what it runs.
  struct Run {
    Path path;                              // move: waypoints; hold: one configuration
    MoveParameters move;                    // move
    Pose from, to;                          // line
    int branch = -1;                        // line
    double length = 0.0, a = 0.0, v = 0.0;  // line: metres (or radians for a pure turn)
  };
  std::vector<Run> runs;
  std::shared_ptr<const Scene> base;
  std::shared_ptr<InverseKinematics> ik;
};
// Throws InputError as TaskWorld does, or when a line cannot be built (a motion not certified).
TaskTimeline MakeTaskTimeline(const std::shared_ptr<const Scene>& scene, const TaskMotion& motion);

// The line's target in the base frame for a line step from the TCP pose `from` (base frame).
Pose LineTarget(const Scene& scene, const TaskSpecStep& step, const Pose& from);

}  // namespace urplan
