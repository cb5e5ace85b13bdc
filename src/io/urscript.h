// URScript programs of the subset urplan writes and reads back: an optional `def NAME():` ...
// `end` wrapper, comments, `movej([6 joint radians], a, v, t, r)` (positional or keyword
// arguments), `sleep(s)` and `textmsg(...)`. Anything else is refused with its line number.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "src/motion/path.h"
#include "src/motion/timing.h"

namespace urplan {

// URScript's own movej defaults, for a movej that leaves a or v out.
inline constexpr double kUrScriptDefaultA = 1.4;   // rad/s^2
inline constexpr double kUrScriptDefaultV = 1.05;  // rad/s

struct ScriptStep {
  enum class Kind { kMovej, kSleep, kTextmsg } kind = Kind::kMovej;
  JointVector q = JointVector::Zero();  // movej: the target (radians)
  MoveParameters move;                  // movej: a, v, t, r
  double seconds = 0.0;                 // sleep
  std::string text;                     // textmsg
  int line = 0;                         // where it was read (1-based), 0 when built in code
};

struct UrProgram {
  std::string name;                   // the def's name; empty for a bare program
  std::vector<std::string> comments;  // header comment lines, without the leading "# "
  std::vector<ScriptStep> steps;
};

// A valid program name: [A-Za-z_][A-Za-z0-9_]*, at most 31 characters.
bool IsValidProgramName(std::string_view name);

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
struct ScriptMotion {
  Path path;                          // the movej targets
  std::vector<MoveParameters> moves;  // moves[i]: the movej that goes from path[i] to path[i+1]
  // blend[i]: the blend radius at path[i] (metres); 0 where the arm stops: the last target and
  // targets followed by a sleep. (A blend at the first target, which the arm reaches from
  // wherever it is, cannot be certified: the verifier says so.)
  std::vector<double> blend;
  std::vector<int> lines;    // the line of each target's movej
  std::vector<double> hold;  // hold[i]: seconds of sleep at path[i] (before the first movej: at 0)
  double sleep_s = 0.0;      // total time spent in sleep
};

// Throws InputError (naming the source) for a program without a movej.
ScriptMotion MotionOf(const UrProgram& program, const std::string& source);

}  // namespace urplan
