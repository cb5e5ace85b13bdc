// Sending an exported program to a UR controller: the decisions of `urplan send`, as data. A
// program is sent to the secondary interface (TCP, port 30002) only when it is a def program
// whose verification stamp matches its text (src/io/script_stamp.h), the scene (when given) is
// the one it was verified in, the arm, read over RTDE (src/io/rtde.h), is within the tolerance of
// the program's start, a guarded program meets a controller whose software is known to run its
// guard, the robot's TCP is the model's (with a scene), and an e-Series robot is in remote
// control (the dashboard server, src/io/dashboard.h). Then, unless told not to wait, it follows
// what the controller does with the program (RTDE runtime_state, robot_mode, safety_mode and the
// secondary interface's robot messages, src/io/secondary.h) until it has run to its end, and with
// `follow` it watches actual_q against the certified path and stops the program the moment it
// leaves the tube. The front ends print what comes back.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/core/program_motion.h"
#include "src/core/types.h"
#include "src/io/rtde.h"
#include "src/model/scene.h"

namespace urplan {

struct SendRequest {
  std::string program;  // the file
  std::string host;
  std::string scene;  // empty: the scene is not compared
  int port = 30002;
  int rtde_port = rtde::kDefaultPort;
  double timeout = 2.0;
  double tolerance = 0.0;  // 0: the program's start guard's, else kDefaultStartTolerance
  bool no_pose_check = false;
  bool wait = true;     // follow the program until it has run (false: --no-wait)
  bool follow = false;  // watch actual_q against the certified path (--follow)
  std::string log;      // the execution log to write (--log), when waiting
  // The tube around the certified path [rad, every joint] (0: with `follow`, the program's
  // certified follow tube, else the start tolerance).
  double tube = 0.0;
  double tcp_tolerance = 0.002;       // metres: the robot's TCP position against the model's
  double tcp_tolerance_rad = 0.01;    // radians: its orientation
  bool allow_old_controller = false;  // send a guarded program to unconfirmed software
  bool replace = false;               // replace a paused (pausing, resuming) program (--replace)
  int dashboard_port = 29999;
  int robot_api_port = 80;  // PolyScope X's Robot API (src/io/robot_api.h), its HTTP port
  // Controller seconds the program may take to start (0: `timeout`), and beyond its planned
  // duration to finish.
  double start_timeout = 0.0;
  double run_margin = 10.0;
  // --follow: RTDE silent this long (seconds) once the program is sent is a lost sight, and a
  // stop (0: the program's certified follow tube's silence, 0.1 s by default: 12 sample periods
  // at 125 Hz, beyond a loaded client's jitter). Part of the reaction the certificate covers.
  double follow_silence = 0.0;
  // --follow: each stop command's deadline (seconds): the dashboard's stop, then the stopj
  // program (0: the program's certified follow tube's, 0.05 s by default).
  double stop_deadline = 0.0;
  // --follow: how long (seconds) a stop may take to be confirmed over RTDE (the program not
  // playing, every joint slower than kStoppedSpeed).
  double stop_confirm = 1.0;
};

// A joint at most this fast [rad/s] between two RTDE samples is standing still.
inline constexpr double kStoppedSpeed = 0.01;

// Whether the start guard's functions (str_cat, norm(float), popup(..., blocking=True)) are
// confirmed on this controller software (CB3 >= 3.14.3, e-Series >= 5.9.4, PolyScope X >= 10.7,
// the versions UR's client library supports and uses them on): empty when they are, else why
// not.
std::string UnconfirmedGuardSoftware(const std::array<std::uint32_t, 4>& version);

// The robot's TCP (RTDE actual_TCP_pose, in its base frame) against the model's TCP at the same
// joints: `differs` says how, empty when within the tolerances.
struct TcpComparison {
  double position_offset = 0.0;     // metres
  double orientation_offset = 0.0;  // radians
  std::string differs;
  nlohmann::ordered_json json;  // {tcp, position_offset_m, orientation_offset_rad, ..., matches}
};
TcpComparison CompareTcp(const std::shared_ptr<const Scene>& scene, const rtde::ArmState& arm,
                         double tolerance_m, double tolerance_rad);

// `urplan status`: the arm's state over RTDE (joints, TCP pose, runtime state, robot and safety
// modes, whether a program runs), and with a scene the TCP check against it.
struct StatusRequest {
  std::string host;
  int port = rtde::kDefaultPort;
  double timeout = 2.0;
  std::string scene;  // empty: no TCP check
  double tcp_tolerance = 0.002, tcp_tolerance_rad = 0.01;
};
struct StatusOutcome {
  bool read = false;
  std::string error;              // why it could not be read
  nlohmann::ordered_json report;  // host, port, protocol_version, rtde::ToJson, tcp_check
};
// InputError for a scene that cannot be loaded or has no TCP.
StatusOutcome ControllerStatus(const StatusRequest& request);

// One sample of a followed run, in the controller's time (RTDE timestamp, seconds from the
// first sample).
struct RunSample {
  double t = 0.0;
  JointVector actual_q = JointVector::Zero(), target_q = JointVector::Zero();
  int runtime_state = 0, robot_mode = 0, safety_mode = 0;
  // From the part of the certified path the controller executes (max norm, rad; see
  // ExecutingPart), or from the whole path when its target lies on none.
  double distance = 0.0;
  int joint = 0;          // the joint that sets it
  int part = kOffPath;    // the segment executed (-1: the start box)
  bool stopping = false;  // read after a stop was sent
};

struct SendOutcome {
  bool sent = false;
  // Why nothing was sent (empty when sent): the program, the stamp, the scene, the arm's pose,
  // the connection.
  std::string refusal;
  // What a user should know either way (the controller's messages, a missing start guard, a
  // tolerance wider than the guard's), one line each.
  std::vector<std::string> notes;
  // When sent: {"sent", "bytes", "host", "port", "program", "stamp", "start_guard",
  // "pose_check", "tcp_check", "run"} as `urplan send` prints it.
  nlohmann::ordered_json report;
  // When waited for: whether the program ran to its end, and if not, what the controller did
  // (a compile error, a runtime exception, a stop, a program that never started or left its
  // tube), one line.
  bool completed = false;
  std::string failure;
  // --follow: a stop was sent (after a failure that left the program running, or a lost sight),
  // and whether RTDE confirmed it; `stopped_by` says which command stopped it.
  bool stop_sent = false;
  bool stop_confirmed = false;
  std::string stopped_by;
  // A stop was tried (sent or not) and RTDE did not confirm it: the arm may still be moving.
  bool StopUnconfirmed() const { return !stopped_by.empty() && !stop_confirmed; }
  // --follow, after a stop: the farthest the arm went from the part it executed when the stop
  // was decided, against the radius the program's follow tube certified there (rad).
  // stop_outside: a sample after the stop went beyond the radius certified for the part it
  // was nearest of the decided one and the next.
  double stop_travel = 0.0, stop_certified_radius = 0.0;
  bool stop_outside = false;
  bool StopOutsideCertificate() const { return !stopped_by.empty() && stop_outside; }
  std::vector<RunSample> samples;  // every sample followed (with `follow`)
};

// Throws InputError for a file that cannot be read or is not a program urplan reads, and for a
// follow of a program without a certified path (no def, no stamp) or with blends; everything
// else (an edited program, another scene, the arm elsewhere, old software, another TCP, no
// controller) is a refusal, and what the controller did is `completed` and `failure`.
SendOutcome SendProgram(const SendRequest& request);

// The execution log (`send --log`): {"format": "urplan-run-log", "version": 1, "program",
// "tube", "completed", "failure", "states", "messages", "samples": [{t, actual_q, target_q,
// distance, joint, runtime_state, robot_mode, safety_mode}]}.
nlohmann::ordered_json RunLogJson(const SendRequest& request, const SendOutcome& outcome);
// A log read back.
struct RunLog {
  std::string program;
  double tube = 0.0;  // 0 when the run was not followed against a tube
  bool completed = false;
  std::string failure;
  // --follow: a stop was sent (after a failure that left the program running, or a lost sight),
  // and whether RTDE confirmed it; `stopped_by` says which command stopped it.
  bool stop_sent = false;
  bool stop_confirmed = false;
  std::string stopped_by;
  // A stop was tried (sent or not) and RTDE did not confirm it: the arm may still be moving.
  bool StopUnconfirmed() const { return !stopped_by.empty() && !stop_confirmed; }
  std::vector<RunSample> samples;  // in time order; none when the run failed before the first
};
// InputError naming the file (and the sample) for anything that is not a urplan run log.
RunLog LoadRunLog(const std::string& path);

// The deviation over time as an SVG plot: the distance from the certified path of every sample
// [mrad] and the tube.
std::string DeviationPlotSvg(const RunLog& log);

}  // namespace urplan
