// Verification as the application does it: the motion a file encodes (a trajectory, or a
// URScript program with its own movej parameters, blends and sleeps), and the report as JSON
// (what `urplan verify` prints and the Python binding returns).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/certify/verifier.h"
#include "src/io/urscript.h"
#include "src/model/problem.h"

namespace urplan {

// `base` for a program's motion: the goal anywhere along it (a program returns to its start).
// (The program's own movej parameters, blends, sleeps and guard are its ProgramMotion's.)
VerifyOptions ProgramVerifyOptions(VerifyOptions base);

// The problem's start and goal (joints or a pose) for the verifier to hold a motion to.
void ApplyProblem(const Problem& problem, const Scene& scene, VerifyOptions* options);

// Whether a path names a URScript program (.script, .urscript) rather than a trajectory JSON.
bool IsScriptPath(const std::string& path);

// What to verify, read from a file.
struct MotionToVerify {
  // A program's motion, or a trajectory's path with base.move everywhere.
  ProgramMotion motion;
  VerifyOptions options;           // `base`, with the goal anywhere for a program
  nlohmann::ordered_json program;  // a program's name, moves, sleep, stamp; null for a trajectory
  std::vector<std::string> notes;  // for the user (a program verified in another scene)
};
// Reads a trajectory JSON or a program. The scene's file is hashed to compare with the scene a
// program's header names. Throws InputError for a malformed file.
MotionToVerify ReadMotionToVerify(const std::string& file, const Scene& scene, VerifyOptions base);

// The follow tube's part of a report: tube, silence, stop_deadline, decel, reaction_s, certified,
// clearance_bound, start_radius and per segment {speed, radius}.
nlohmann::ordered_json FollowTubeJson(const VerifyReport::FollowTubeReport& tube);

// The report: verified, min_clearance (and where), segments, checks, blends, duration_s,
// clearance_required, violations; and "program" when given.
nlohmann::ordered_json VerifyReportJson(const Scene& scene, const VerifyReport& report,
                                        const VerifyOptions& options,
                                        const nlohmann::ordered_json& program = nullptr);

}  // namespace urplan
