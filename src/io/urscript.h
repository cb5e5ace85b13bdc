// URScript programs of the subset urplan writes and reads back: an optional `def NAME():` ...
// `end` wrapper, comments, `movej([6 joint radians], a, v, t, r)` (positional or keyword
// arguments), `sleep(s)`, `textmsg(...)` and the start guard urplan writes before the first
// movej (StartGuardLines; its lines must be exactly those). Anything else is refused with its
// line number.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/certify/follow_tube.h"
#include "src/core/path.h"
#include "src/core/pose.h"
#include "src/core/program_motion.h"
#include "src/core/timing.h"

namespace urplan {

// URScript's own movej defaults, for a movej that leaves a or v out.
inline constexpr double kUrScriptDefaultA = 1.4;   // rad/s^2
inline constexpr double kUrScriptDefaultV = 1.05;  // rad/s

// The start guard's tolerance must lie in (0, kMaxStartTolerance] radians.
inline constexpr double kMaxStartTolerance = 0.5;
inline constexpr double kDefaultStartTolerance = 0.01;

struct ScriptStep {
  // kMovel, kOutput and kMarker are a task program's (src/io/task_program.h): movel(p[...], a, v,
  // t, r), set_tool_digital_out(N, b) / set_digital_out(N, b), and the "# urplan: step ..." comment
  // that opens each of its steps.
  enum class Kind {
    kMovej,
    kSleep,
    kTextmsg,
    kStartGuard,
    kMovel,
    kOutput,
    kMarker,
    // A task program's payload (PayloadSaveLines, PayloadLine, kPayloadRestoreLine): the tool's
    // payload read at the start, the part's added at an attach, the tool's set back at a detach.
    kPayloadSave,
    kPayload,
    kPayloadRestore
  } kind = Kind::kMovej;
  double payload_mass = 0.0;                              // kPayload: the part's (kg)
  Eigen::Vector3d payload_cog = Eigen::Vector3d::Zero();  // kPayload: its, flange frame (m)
  PendantPose pose{};                                     // movel: the target (base frame)
  bool tool_output = false;             // output: set_tool_digital_out, else set_digital_out
  int pin = 0;                          // output
  bool value = false;                   // output
  JointVector q = JointVector::Zero();  // movej: the target; start guard: the start (radians)
  double tolerance = 0.0;               // start guard: per joint (radians)
  MoveParameters move;                  // movej: a, v, t, r
  double seconds = 0.0;                 // sleep
  std::string text;                     // textmsg; marker: after "urplan: step "
  int line = 0;                         // where it was read (1-based), 0 when built in code
};

struct UrProgram {
  std::string name;                   // the def's name; empty for a bare program
  std::vector<std::string> comments;  // header comment lines, without the leading "# "
  std::vector<ScriptStep> steps;
};

// A valid program name: [A-Za-z_][A-Za-z0-9_]*, at most 31 characters.
bool IsValidProgramName(std::string_view name);

// The start guard's lines, without indentation (nesting is shown by `level`): before any motion
// the program reads get_actual_joint_positions() and, when a joint is farther than `tolerance`
// from `start`, shows an error popup naming the joint and halts.
struct GuardLine {
  int level = 0;
  std::string text;
};
std::vector<GuardLine> StartGuardLines(const JointVector& start, double tolerance);

// A task program's payload statements (e-Series 5.10 and later, PolyScope X: set_target_payload,
// get_target_payload, get_target_payload_cog). Before its first step the program reads the
// payload the controller has (the tool's, as the installation sets it) into urplan_tool_mass and
// urplan_tool_cog; an attach sets the tool's and the part's together (masses added, centres of
// gravity weighted by mass), a detach sets the tool's back.
std::vector<std::string> PayloadSaveLines();
std::string PayloadLine(double mass, const Eigen::Vector3d& cog);
inline constexpr std::string_view kPayloadRestoreLine =
    "set_target_payload(urplan_tool_mass, urplan_tool_cog)";

// The comment that opens each step of a task program: "# urplan: step N KIND ...".
inline constexpr std::string_view kStepMarker = "urplan: step ";

// The header line that records an exported program's start guard: "start_guard: T rad ..." or
// "start_guard: none ...". The tolerance it records: nullopt without such a line, 0 for none.
// Throws InputError for a start_guard line that is neither.
inline constexpr std::string_view kStartGuardHeader = "start_guard: ";
std::optional<double> HeaderStartTolerance(const std::vector<std::string>& comments);

// The header line that records the follow tube an exported program was certified with
// (export --follow-tube): "follow_tube: tube=T silence=S stop_deadline=D decel=A; ..." (the
// prose after ';' is for the reader). nullopt without such a line; throws InputError for a
// follow_tube line that does not read so, or more than one.
inline constexpr std::string_view kFollowTubeHeader = "follow_tube: ";
std::string FollowTubeHeader(const FollowTube& tube, const FollowRadii& radii);
std::optional<FollowTube> HeaderFollowTube(const std::vector<std::string>& comments);

// Formats a number so that reading it back gives the same double exactly (shortest fixed-point
// form, as URScript reads it; no exponent).
std::string ScriptNumber(double x);

// The program as text: plain ASCII, '\n' line ends; with a name, `def NAME():` in column 0,
// every body line indented by two spaces, `end` in column 0. Throws InputError for an invalid
// name, a comment that is not printable ASCII, or a non-finite number.
std::string WriteUrScript(const UrProgram& program);

// Parses a program; `source` names it in errors ("file.script:12: ..."). Throws InputError.
UrProgram ParseUrScript(std::string_view text, const std::string& source);
UrProgram LoadUrScript(const std::string& path);

// The motion a program encodes: its movej targets in order, joined by straight segments.
// A program's motion (src/core/program_motion.h) and where in its text each part is.
struct ScriptMotion : ProgramMotion {
  std::vector<int> lines;  // the line of each target's movej
  int guard_line = 0;      // the start guard's first line, when there is one
};

// Throws InputError (naming the source) for a program without a movej, a start guard after a
// movej or twice, a guard whose start is not the first movej's target, and a task program's
// statements (movel, outputs, step markers: read those with TaskMotionOf).
ScriptMotion MotionOf(const UrProgram& program, const std::string& source);

}  // namespace urplan
