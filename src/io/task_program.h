// A task's motion in files (issue 26): the task result JSON that `urplan task plan` writes, and
// the URScript program `urplan task export` writes and reads back.
//
// The program: `def NAME():`, a header, the start guard, `movej` to the start, then each step
// opened by a marker comment "# urplan: step N KIND [OBJECT [gripper A B ...]]" and followed by
// its statements: a move's movej lines (r = 0), a line's one movel(p[...], a, v, t=0, r=0), an
// output's set_tool_digital_out / set_digital_out, a sleep's sleep(S); an attach's
// set_target_payload adding the part's payload to the tool's, a detach's setting the tool's back
// (the tool's is read before the first step; src/io/urscript.h: PayloadLine). The gripper's
// output is the step before. TaskMotionOf reads exactly that back.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/core/task_motion.h"
#include "src/io/urscript.h"
#include "src/model/scene.h"

namespace urplan {

inline constexpr std::string_view kTaskFormat = "urplan-task-result";

// What the result file holds besides the motion: the scene it was planned on (as given) and how
// it was loaded, the padding certified, and the figures and certificate (informational: verify
// recomputes them).
struct TaskResultFile {
  std::string task;   // the task file
  std::string scene;  // the scene file
  SceneOptions scene_options;
  double padding = 0.001;
  TaskMotion motion;
  nlohmann::ordered_json steps_extra = nlohmann::ordered_json::array();  // per step: certificate
  nlohmann::ordered_json summary = nlohmann::ordered_json::object();
};

nlohmann::ordered_json TaskResultJson(const TaskResultFile& file);
// Throws InputError naming the file and the step.
TaskResultFile ReadTaskResult(const std::string& path);
TaskResultFile ParseTaskResult(const std::string& text, const std::string& path);
// Whether a JSON file's text is a task result (its "format"), for commands that take either.
bool LooksLikeTaskResult(const std::string& text);

// The program for `motion`; `tolerance` the start guard's (rad, > 0). Throws InputError for an
// invalid name or a non-finite number.
UrProgram TaskProgram(const TaskMotion& motion, const std::string& name, double tolerance,
                      const std::vector<std::string>& header);
// The motion a task program encodes; the start guard's tolerance in `tolerance`. Throws
// InputError naming the line for a program that is not one (a statement outside a step, a step
// whose statements do not fit its kind, no guard or no movej to the start).
TaskMotion TaskMotionOf(const UrProgram& program, const std::string& source, double* tolerance);

}  // namespace urplan
