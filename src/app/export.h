// Export as the application does it: the report's program (start -> goal, sleep, back to the
// start, sleep; or one way), verified as the controller will run it, with a header that says
// what was verified and a verification stamp; and the text read back and compared with the
// verified motion before anyone may write it.
#pragma once

#include <cstddef>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "src/certify/verifier.h"
#include "src/io/trajectory_file.h"
#include "src/io/urscript.h"

namespace urplan {

struct ProgramOptions {
  VerifyOptions verify;  // movej parameters, clearance, limits; start and goal to match
  double sleep_s = 2.0;  // held at the goal and back at the start
  bool one_way = false;  // start to goal only
  bool bare = false;     // the report's exact format: movej and sleep lines, no def or header
  // Before any motion the program halts unless the arm is within start_tolerance (rad, every
  // joint) of the start; the box that lets the arm begin in is certified. Never in a bare program.
  bool start_guard = true;
  double start_tolerance = kDefaultStartTolerance;
  std::string name = "urplan_program";  // def NAME():
};

struct ExportedProgram {
  bool verified = false;
  VerifyReport report;
  std::string text;            // the program; empty unless verified
  std::string scene_identity;  // the model identity the program is stamped with
  std::string stamp;           // empty for a bare program
  std::size_t movej = 0;
  // What `urplan export` prints once the text is written to `written`.
  nlohmann::ordered_json ToJson(const std::string& written) const;
};

// The program for the trajectory, verified in the scene. Not verified: `verified` false, the
// report's violations say why, and there is no text. Throws InputError for a bad program name,
// std::logic_error when the text does not read back as the verified motion.
ExportedProgram ExportProgram(const std::shared_ptr<const Scene>& scene,
                              const TrajectoryFile& trajectory, const ProgramOptions& options);

}  // namespace urplan
