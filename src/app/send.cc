#include "src/app/send.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <optional>

#include "src/app/task.h"
#include "src/io/dashboard.h"
#include "src/io/robot_api.h"
#include "src/io/script_stamp.h"
#include "src/io/secondary.h"
#include "src/io/task_program.h"
#include "src/io/urscript.h"
#include "src/kinematics/kinematics.h"
#include "src/model/scene.h"
#include "src/platform/atomic_file.h"
#include "src/platform/interrupt.h"
#include "src/platform/sha256.h"
#include "src/platform/socket.h"

namespace urplan {
namespace {

// The controller's names of the joints, base to tip.
constexpr const char* kUrJointNames[kArmJoints] = {"base",    "shoulder", "elbow",
                                                   "wrist 1", "wrist 2",  "wrist 3"};

SendOutcome Refuse(SendOutcome out, std::string why) {
  out.sent = false;
  out.refusal = std::move(why);
  return out;
}

std::string Num(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

nlohmann::ordered_json JointsJson(const JointVector& q) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (int i = 0; i < kArmJoints; ++i) out.push_back(q[i]);
  return out;
}

// The RTDE outputs a followed run reads, in this order.
const std::vector<std::string> kRunOutputs = {"timestamp",     "actual_q",   "target_q",
                                              "runtime_state", "robot_mode", "safety_mode"};

// Halts the program: the dashboard server's "stop" (CB3 and e-Series; on e-Series in remote
// control, which a sent program needed anyway), else a program of one stopj on the secondary
// interface, which replaces the running one. Returns which stopped it, or why neither did.
// After RTDE reports the program stopped, how long the secondary interface is read for the
// message saying why (seconds).
constexpr double kStoppedDrain = 0.25;

std::string StopProgram(const SendRequest& o, double deadline, double decel,
                        const std::array<std::uint32_t, 4>& version) {
  std::string why;
  if (version[0] >= 10) {
    // PolyScope X: no dashboard server; the Robot API's stop from 10.11.
    if (robot_api::HasStop(version[0], version[1])) {
      why = robot_api::StopProgram(o.host, o.robot_api_port, deadline);
      if (why.empty()) return "Robot API stop";
    } else {
      why = "PolyScope X " + std::to_string(version[0]) + "." + std::to_string(version[1]) +
            " has no Robot API stop (it came with 10.11)";
    }
  } else {
    try {
      // One deadline for the whole exchange: connecting, the welcome line, the reply.
      dashboard::Client dash(o.host, o.dashboard_port, DeadlineIn(deadline));
      const std::string reply = dash.Command("stop");
      if (reply.rfind("Stopped", 0) == 0) return "dashboard stop";
      why = "the dashboard server answered '" + reply + "'";
    } catch (const NetworkError& e) {
      why = e.what();
    }
  }
  try {
    const auto until = DeadlineIn(deadline);
    TcpConnection conn(o.host, o.port, until);
    conn.SendAll("def urplan_stop():\n  stopj(" + ScriptNumber(decel) + ")\nend\n", until);
    conn.ShutdownWrite();
    conn.DrainUntilClosed(DeadlineIn(std::min(o.timeout, 0.5)));
    return "stopj program (" + why + ")";
  } catch (const NetworkError& e) {
    return "not stopped: " + why + "; " + e.what();
  }
}

}  // namespace

std::string UnconfirmedGuardSoftware(const std::array<std::uint32_t, 4>& v) {
  const std::string version = std::to_string(v[0]) + "." + std::to_string(v[1]) + "." +
                              std::to_string(v[2]) + "." + std::to_string(v[3]);
  auto at_least = [&](std::uint32_t major, std::uint32_t minor, std::uint32_t bugfix) {
    if (v[0] != major) return v[0] > major;
    if (v[1] != minor) return v[1] > minor;
    return v[2] >= bugfix;
  };
  const bool confirmed = (v[0] == 3 && at_least(3, 14, 3)) || (v[0] == 5 && at_least(5, 9, 4)) ||
                         (v[0] >= 10 && at_least(10, 7, 0));
  if (confirmed) return "";
  return "the controller runs software " + version +
         ": the start guard's str_cat, norm(float) and popup(..., blocking=True) are confirmed on "
         "CB3 >= 3.14.3, e-Series >= 5.9.4 and PolyScope X >= 10.7, not on it";
}

TcpComparison CompareTcp(const std::shared_ptr<const Scene>& scene, const rtde::ArmState& arm,
                         double tolerance_m, double tolerance_rad) {
  Kinematics kinematics(scene);
  const Pose model =
      scene->base_pose().Inverse() * kinematics.FramePose(arm.actual_q, scene->tcp());
  PendantPose reported;
  for (int i = 0; i < 6; ++i) reported[i] = arm.actual_tcp_pose[i];
  const Pose robot = FromPendant(reported);
  TcpComparison out;
  out.position_offset = (robot.pos - model.pos).norm();
  out.orientation_offset = RotationDistance(robot.rot, model.rot);
  if (!(out.position_offset <= tolerance_m)) {
    out.differs += Num("position by %.2f mm", out.position_offset * 1e3) +
                   Num(" (tolerance %.2f mm)", tolerance_m * 1e3);
  }
  if (!(out.orientation_offset <= tolerance_rad)) {
    out.differs += std::string(out.differs.empty() ? "" : ", ") +
                   Num("orientation by %.4f rad", out.orientation_offset) +
                   Num(" (tolerance %.4f rad)", tolerance_rad);
  }
  out.json = {{"tcp", scene->tcp_name()},
              {"position_offset_m", out.position_offset},
              {"orientation_offset_rad", out.orientation_offset},
              {"tolerance_m", tolerance_m},
              {"tolerance_rad", tolerance_rad},
              {"matches", out.differs.empty()}};
  return out;
}

StatusOutcome ControllerStatus(const StatusRequest& o) {
  std::shared_ptr<const Scene> scene;
  if (!o.scene.empty()) {
    scene = Scene::Load(o.scene);
    if (!scene->has_tcp()) throw InputError(o.scene + ": the scene has no TCP to compare");
  }
  StatusOutcome out;
  rtde::ArmState arm;
  try {
    arm = rtde::ReadArmState(o.host, o.port, o.timeout);
  } catch (const NetworkError& e) {
    out.error = "cannot read the arm's state over RTDE (" + o.host + ":" + std::to_string(o.port) +
                "): " + e.what();
    return out;
  }
  out.read = true;
  out.report = {{"host", o.host}, {"port", o.port}, {"protocol_version", arm.protocol}};
  out.report.update(rtde::ToJson(arm));
  if (scene) {
    const TcpComparison tcp = CompareTcp(scene, arm, o.tcp_tolerance, o.tcp_tolerance_rad);
    out.report["tcp_check"] = tcp.json;
  }
  return out;
}

SendOutcome SendProgram(const SendRequest& o) {
  SendOutcome out;
  if (!(std::isfinite(o.tcp_tolerance) && o.tcp_tolerance > 0) ||
      !(std::isfinite(o.tcp_tolerance_rad) && o.tcp_tolerance_rad > 0)) {
    throw InputError(
        "the TCP tolerance must be a finite positive number (--tcp-tolerance, "
        "--tcp-tolerance-rad)");
  }
  if (o.follow && !o.wait) throw InputError("--follow watches the run: drop --no-wait");
  if (o.tube < 0 || !std::isfinite(o.tube)) {
    throw InputError("--tube must be a finite number >= 0");
  }
  const std::string text = ReadFileBytes(o.program);
  const UrProgram program = ParseUrScript(text, o.program);  // the subset urplan verifies
  if (program.name.empty()) {
    throw InputError(o.program +
                     ": not a def ... end program (a --bare export carries no stamp and the "
                     "controller runs each line of it on its own)");
  }
  const StampCheck stamp = CheckStamp(text);
  if (stamp.status != StampCheck::Status::kValid) {
    if (o.follow) {
      throw InputError(o.program +
                       ": --follow needs a program whose certified path its stamp "
                       "vouches for, and this one " +
                       (stamp.status == StampCheck::Status::kAbsent ? "has no stamp"
                                                                    : "was edited after export"));
    }
    return Refuse(out, o.program +
                           (stamp.status == StampCheck::Status::kAbsent
                                ? ": has no verification stamp (export it with urplan export)"
                                : ": its verification stamp does not match its text: it was "
                                  "edited after urplan export verified it; export it again") +
                           "; nothing sent");
  }
  // A task program (src/io/task_program.h): its start and guard; it is timed on its scene.
  bool task = false, payload = false;
  for (const ScriptStep& s : program.steps) {
    task |= s.kind == ScriptStep::Kind::kMovel || s.kind == ScriptStep::Kind::kOutput ||
            s.kind == ScriptStep::Kind::kMarker;
    payload |= s.kind == ScriptStep::Kind::kPayload;
  }
  ScriptMotion motion;
  double task_duration = 0.0;
  JointVector task_end = JointVector::Zero();
  if (task) {
    if (o.follow) {
      throw InputError(o.program +
                       ": --follow measures the distance to movej segments, and this task "
                       "program has movel lines; send it without --follow");
    }
    double guard_tolerance = 0.0;
    const TaskMotion task_motion = TaskMotionOf(program, o.program, &guard_tolerance);
    motion.path = {task_motion.start};
    motion.lines = {program.steps.size() > 1 ? program.steps[1].line : 0};
    motion.blend = {0.0};
    motion.hold = {0.0};
    motion.guard = StartGuard{task_motion.start, guard_tolerance};
    if (o.wait) {
      if (o.scene.empty()) {
        throw InputError(o.program +
                         ": a task program is timed on its scene (its lines' "
                         "lengths): give --scene");
      }
      const TaskTimeline timeline = MakeTaskTimeline(Scene::Load(o.scene), task_motion);
      task_duration = timeline.duration;
      task_end = timeline.At(timeline.duration, nullptr);
    }
  } else {
    motion = MotionOf(program, o.program);
  }
  // --follow: the program's certified follow tube, and this run's within it.
  FollowTube follow;
  FollowRadii certified_radii;
  if (o.follow) {
    const std::optional<FollowTube> certified = HeaderFollowTube(program.comments);
    if (!certified) {
      throw InputError(o.program +
                       ": --follow needs a program whose stop is certified: export it with "
                       "--follow-tube (the tube, and what the arm sweeps until a stop holds it, "
                       "certified around every segment)");
    }
    follow = *certified;
    if (o.tube > 0) follow.tube = o.tube;
    if (o.follow_silence > 0) follow.silence = o.follow_silence;
    if (o.stop_deadline > 0) follow.stop_deadline = o.stop_deadline;
    if (const std::string why = FollowTubeProblem(follow); !why.empty()) {
      throw InputError("--tube, --follow-silence, --stop-deadline: " + why);
    }
    auto over = [&](const char* option, double run, double was, const char* unit) {
      throw InputError(std::string(option) + " " + ScriptNumber(run) + unit + " is more than " +
                       o.program + " was certified with (" + ScriptNumber(was) + unit +
                       "): what the arm may sweep before it stops would leave the certified "
                       "tube; export it with --follow-tube and the stop's numbers this run needs");
    };
    if (follow.tube > certified->tube) over("--tube", follow.tube, certified->tube, " rad");
    if (follow.silence > certified->silence) {
      over("--follow-silence", follow.silence, certified->silence, " s");
    }
    if (follow.stop_deadline > certified->stop_deadline) {
      over("--stop-deadline", follow.stop_deadline, certified->stop_deadline, " s");
    }
    certified_radii = FollowTubeRadii(motion, *certified);
    for (std::size_t i = 0; i < motion.blend.size(); ++i) {
      if (motion.blend[i] > 0) {
        throw InputError(o.program + ":" + std::to_string(motion.lines[i]) +
                         ": --follow measures the distance to the movej segments, and this movej "
                         "blends (r > 0); export with r = 0 to follow it");
      }
    }
  }
  std::shared_ptr<const Scene> scene;
  if (!o.scene.empty()) {
    // The scene's identity (every file it is made of, read once), against the program's.
    std::string why;
    const ModelSource source = ReadModelSource(o.scene, &why);
    if (source.identity.empty()) {
      throw InputError(o.scene + ": urplan cannot tell which files this model is made of (" + why +
                       ")");
    }
    const std::string mismatch = SceneMismatch(stamp, IdentityOf(source), o.scene);
    if (!mismatch.empty()) return Refuse(out, o.program + ": " + mismatch + "; nothing sent");
    if (!o.no_pose_check) scene = Scene::Load(o.scene);
    if (scene && !scene->has_tcp()) scene.reset();  // no TCP to compare
  }
  const JointVector& start = motion.path.front();
  const double tolerance = o.tolerance > 0 ? o.tolerance
                           : motion.guard  ? motion.guard->tolerance
                                           : kDefaultStartTolerance;
  const double tube = o.follow ? follow.tube : o.tube > 0 ? o.tube : tolerance;
  if (motion.guard && o.tolerance > motion.guard->tolerance) {
    out.notes.push_back("--tolerance " + ScriptNumber(o.tolerance) +
                        " rad is wider than the program's start guard (" +
                        ScriptNumber(motion.guard->tolerance) +
                        " rad): the guard will still halt the program beyond its own");
  }
  nlohmann::ordered_json pose_check = nullptr, tcp_check = nullptr;
  std::array<std::uint32_t, 4> version{};
  if (o.no_pose_check && o.follow) {
    out.notes.push_back(
        "--no-pose-check: the controller's software was not read, so a stop "
        "tries the dashboard server and then a stopj program (PolyScope X's "
        "Robot API is not tried)");
  }
  if (o.no_pose_check) {
    out.notes.push_back(std::string("--no-pose-check: the arm's pose, the controller's version "
                                    "and its TCP were not read; ") +
                        (motion.guard ? "the program's start guard still checks the pose"
                                      : "the program has no start guard, so its first movej goes "
                                        "to the start from wherever the arm is"));
  } else {
    rtde::ArmState arm;
    try {
      arm = rtde::ReadArmState(o.host, o.rtde_port, o.timeout);
    } catch (const NetworkError& e) {
      return Refuse(out, "cannot read the arm's pose over RTDE (" + o.host + ":" +
                             std::to_string(o.rtde_port) + "): " + e.what() +
                             "; nothing sent (--no-pose-check sends without it)");
    }
    version = arm.controller_version;
    for (const std::string& m : arm.messages) out.notes.push_back("controller: " + m);
    // set_target_payload and get_target_payload came with e-Series 5.10 (PolyScope X has them).
    if (payload && !(version[0] >= 10 || (version[0] == 5 && version[1] >= 10))) {
      const std::string why =
          "the program sets its payload with set_target_payload and reads the "
          "tool's with get_target_payload, which came with e-Series 5.10, and "
          "the controller runs software " +
          rtde::VersionString(arm);
      if (!o.allow_old_controller) {
        return Refuse(out, why + "; nothing sent (--allow-old-controller sends it anyway)");
      }
      out.notes.push_back(why + " (--allow-old-controller: sent anyway)");
    }
    if (motion.guard) {
      if (const std::string why = UnconfirmedGuardSoftware(version); !why.empty()) {
        if (!o.allow_old_controller) {
          return Refuse(out, why +
                                 "; nothing sent (--allow-old-controller sends it anyway, or "
                                 "export with --no-start-guard)");
        }
        out.notes.push_back(why + " (--allow-old-controller: sent anyway)");
      }
    }
    std::string off;
    double worst = 0.0;
    for (int i = 0; i < kArmJoints; ++i) {
      const double d = std::abs(arm.actual_q[i] - start[i]);
      worst = std::max(worst, d);
      if (!(d <= tolerance)) {
        char away[96];
        std::snprintf(away, sizeof away, " is %.4f rad (%.2f deg) away", d, d * 180 / kPi);
        off += std::string(off.empty() ? "" : ", ") + "joint " + std::to_string(i + 1) + " (" +
               kUrJointNames[i] + ")" + away;
      }
    }
    if (!off.empty()) {
      return Refuse(out, "the arm is not at the program's start (tolerance " +
                             ScriptNumber(tolerance) + " rad): " + off +
                             "; nothing sent (move the arm to the start, the first movej of " +
                             o.program + ")");
    }
    if (rtde::SafetyModeStops(arm.safety_mode)) {
      return Refuse(out, "the robot is in " + rtde::SafetyModeName(arm.safety_mode) +
                             " (robot mode " + rtde::RobotModeName(arm.robot_mode) +
                             "); nothing sent (clear the stop on the pendant first)");
    }
    if (arm.runtime_state == 2) {
      return Refuse(out,
                    "a program is running on the controller, and a program sent now would "
                    "replace it mid-motion; nothing sent (stop it first)");
    }
    // Pausing, paused or resuming: a program that may go on where it was; one sent now replaces
    // it, which its owner may not expect.
    if (arm.runtime_state >= 3 && arm.runtime_state <= 5) {
      if (!o.replace) {
        return Refuse(out, "a program is " + rtde::RuntimeStateName(arm.runtime_state) +
                               " on the controller, and a program sent now would replace it; "
                               "nothing sent (--replace to replace it)");
      }
      out.notes.push_back("a program was " + rtde::RuntimeStateName(arm.runtime_state) +
                          " on the controller: replaced (--replace)");
    }
    if (arm.robot_mode != 7) {
      out.notes.push_back("the robot is not running (robot mode " +
                          rtde::RobotModeName(arm.robot_mode) +
                          "): the controller may not start the program");
    }
    if (scene) {
      const TcpComparison tcp = CompareTcp(scene, arm, o.tcp_tolerance, o.tcp_tolerance_rad);
      tcp_check = tcp.json;
      if (!tcp.differs.empty()) {
        return Refuse(out, "the robot's TCP is not the model's TCP '" + scene->tcp_name() +
                               "': at the arm's joints they differ in " + tcp.differs +
                               "; the robot's configured TCP or mount is not the model's, so "
                               "blends and pose goals would not be what was verified; nothing "
                               "sent (--tcp-tolerance to widen)");
      }
    } else {
      out.notes.push_back("no --scene: the robot's TCP was not compared with the model's");
    }
    if (!motion.guard) {
      out.notes.push_back(
          "the program has no start guard: its first movej, from where the arm is now (within " +
          ScriptNumber(tolerance) +
          " rad of the start), was not certified (export it without --no-start-guard)");
    }
    pose_check = {{"rtde_port", o.rtde_port},      {"controller_version", rtde::VersionString(arm)},
                  {"rtde_protocol", arm.protocol}, {"tolerance", tolerance},
                  {"max_joint_offset", worst},     {"actual_q", rtde::ToJson(arm)["actual_q"]}};
  }
  // e-Series and later run a program from the secondary interface only in remote control.
  nlohmann::ordered_json remote = nullptr;
  if (version[0] >= 10) {
    // PolyScope X: the Robot API says it from 10.12; before that nothing can, and before 10.11
    // only a stopj program can stop a followed run.
    const std::string software = std::to_string(version[0]) + "." + std::to_string(version[1]) +
                                 "." + std::to_string(version[2]);
    if (robot_api::HasControlMode(version[0], version[1])) {
      try {
        const std::string mode = robot_api::ControlMode(o.host, o.robot_api_port, o.timeout);
        remote = mode;
        if (mode != "REMOTE") {
          return Refuse(out, "the robot is not in remote control (PolyScope X's Robot API says '" +
                                 mode +
                                 "'): the controller would not run the program; switch it to "
                                 "remote control on the pendant; nothing sent");
        }
      } catch (const NetworkError& e) {
        out.notes.push_back(std::string("cannot ask PolyScope X's Robot API whether the robot is "
                                        "in remote control: ") +
                            e.what());
      }
    } else {
      out.notes.push_back("PolyScope X " + software +
                          " cannot say whether the robot is in remote control (the Robot API "
                          "says it from 10.12): not checked");
    }
    if (o.follow && !robot_api::HasStop(version[0], version[1])) {
      out.notes.push_back("PolyScope X " + software +
                          " has no dashboard server and no Robot API stop (from 10.11): only a "
                          "stopj program can stop the followed run");
    }
  } else if (version[0] >= 5) {
    try {
      dashboard::Client dash(o.host, o.dashboard_port, o.timeout);
      const std::string reply = dash.Command("is in remote control");
      remote = reply;
      if (reply == "false") {
        return Refuse(out, "the robot is not in remote control (the dashboard server says '" +
                               reply +
                               "'): the controller would not run the program; switch it "
                               "to remote control on the pendant; nothing sent");
      }
      if (reply != "true") {
        // The command came with e-Series 5.6: before it the answer is "could not understand",
        // which says nothing; from it, an answer other than true or false is not a yes.
        remote = "unknown";
        const bool knows = version[0] > 5 || (version[0] == 5 && version[1] >= 6);
        const std::string software = std::to_string(version[0]) + "." + std::to_string(version[1]) +
                                     "." + std::to_string(version[2]);
        if (knows) {
          return Refuse(out, "the dashboard server's answer to 'is in remote control' is '" +
                                 reply + "', neither true nor false (software " + software +
                                 " has the command): remote control unknown; nothing sent");
        }
        out.notes.push_back("software " + software +
                            " cannot say whether the robot is in remote control (the dashboard "
                            "command came with 5.6; it answered '" +
                            reply + "'): not checked");
      }
    } catch (const NetworkError& e) {
      out.notes.push_back(std::string("cannot ask the dashboard server whether the robot is in "
                                      "remote control: ") +
                          e.what());
    }
  }

  // Follow the run from before the program is sent, so that no state change is missed.
  std::unique_ptr<rtde::TcpStream> run_stream;
  std::unique_ptr<rtde::Client> run;
  if (o.wait) {
    try {
      run_stream = std::make_unique<rtde::TcpStream>(o.host, o.rtde_port, o.timeout);
      run = std::make_unique<rtde::Client>(*run_stream);
      run->SetupOutputs(kRunOutputs, o.follow ? 125.0 : 10.0);
      run->Start();
    } catch (const NetworkError& e) {
      return Refuse(out, "cannot follow the run over RTDE (" + o.host + ":" +
                             std::to_string(o.rtde_port) + "): " + e.what() +
                             "; nothing sent (--no-wait sends without following)");
    }
  }
  std::unique_ptr<TcpConnection> conn;
  try {
    conn = std::make_unique<TcpConnection>(o.host, o.port, DeadlineIn(o.timeout));
    conn->SendAll(text, DeadlineIn(o.timeout));
    // A program without `def NAME():` ... `end` has no closing line: the end of the stream ends it.
    const bool wrapped = text.rfind("def ", 0) == 0;
    if (!o.wait || !wrapped) conn->ShutdownWrite();
    if (!o.wait) {
      // The controller streams its state on this port; closing with it unread would reset the
      // connection, which may drop the program before the controller has read it.
      conn->DrainUntilClosed(DeadlineIn(std::min(o.timeout, 0.5)));
    }
    // Followed: the socket stays open both ways until the outcome, as UR's own clients keep it
    // (whether a controller still reports a compile error to a half-closed client is not
    // documented); the controller takes the program at its closing top-level `end`.
  } catch (const NetworkError& e) {
    return Refuse(out, e.what());
  }
  out.sent = true;
  out.report = {
      {"sent", o.program},
      {"bytes", text.size()},
      {"host", o.host},
      {"port", o.port},
      {"program", program.name},
      {"stamp", stamp.stamp},
      {"start_guard", motion.guard ? nlohmann::ordered_json(motion.guard->tolerance) : nullptr},
      {"pose_check", pose_check},
      {"tcp_check", tcp_check},
      {"remote_control", remote},
      {"run", nullptr}};
  if (!o.wait) {
    out.notes.push_back("--no-wait: what the controller did with the program was not followed");
    return out;
  }

  // What the controller does, until the program has run to its end or failed.
  const Timing planned = TimePath(motion.path, motion.moves);
  const double planned_s = task ? task_duration : planned.duration + motion.sleep_s;
  const double run_limit = planned_s + o.run_margin;
  const JointVector last_target = task ? task_end : motion.path.back();
  const double start_limit = o.start_timeout > 0 ? o.start_timeout : o.timeout;
  nlohmann::ordered_json states = nlohmann::ordered_json::array();
  nlohmann::ordered_json messages = nlohmann::ordered_json::array();
  std::string secondary_bytes;
  bool secondary_open = true;
  double t0 = -1.0, t = 0.0, played_at = -1.0;
  int last_runtime = -1, last_robot = -100, last_safety = -1;
  std::string stopped_by;
  bool stop_needed = false;                  // a failure that may leave the program running
  double reaction_s = 0.0, confirm_s = 0.0;  // a stop's command time, its confirmation deadline
  // --follow, after a stop: the most any sample went beyond the radius certified where it is.
  double stop_excess = -std::numeric_limits<double>::infinity();
  // --follow: SIGINT and SIGTERM are a stop too (recorded here, acted on in the loop).
  std::optional<CooperativeInterrupts> interrupts;
  if (o.follow) interrupts.emplace();
  auto fail = [&](std::string why) {
    if (out.failure.empty()) out.failure = std::move(why);  // the first cause is the cause
  };
  // Reads what the secondary interface has sent so far (and for `wait` seconds more, unless a
  // message decides the run first): a runtime exception (a compile error included) or a fault
  // (violation or fault level) ends the run with the controller's own text; other messages are
  // logged.
  auto drain_secondary = [&](double wait = 0.0) {
    const TcpConnection::Deadline until = DeadlineIn(wait);
    for (;;) {
      while (secondary_open) {
        try {
          secondary_open = conn->Receive(&secondary_bytes, DeadlineIn(0));
        } catch (const TimeoutError&) {
          break;
        }
      }
      while (std::optional<secondary::Package> p = secondary::TakePackage(&secondary_bytes)) {
        const std::optional<secondary::RobotMessage> m = secondary::ParseRobotMessage(*p);
        if (!m || m->type == secondary::kVersion) continue;
        messages.push_back({{"t", t}, {"type", m->type}, {"text", m->Describe()}});
        if (!out.failure.empty()) continue;
        if (m->IsRuntimeException()) {
          fail(std::string(m->IsCompileError() ? "the controller could not compile the program: "
                                               : "the program stopped on a runtime exception: ") +
               m->Describe());
        } else if (m->IsFault()) {
          fail("the controller reported " + m->Describe());
          stop_needed = true;
        }
      }
      if (!out.failure.empty() || !secondary_open || std::chrono::steady_clock::now() >= until) {
        return;
      }
      try {
        secondary_open = conn->Receive(&secondary_bytes, until);
      } catch (const TimeoutError&) {
        return;
      }
    }
  };
  try {
    while (out.failure.empty() && !out.completed) {
      // The secondary interface first: a compile error or exception names the line.
      drain_secondary();
      if (!out.failure.empty()) break;
      if (const int signal = o.follow ? PendingInterrupt() : 0; signal != 0) {
        fail(std::string("interrupted by ") + (signal == SIGINT    ? "SIGINT"
                                               : signal == SIGTERM ? "SIGTERM"
                                                                   : "a signal"));
        stop_needed = true;
        break;
      }
      // Once the program is sent, a follow that hears nothing for follow_silence has lost sight.
      if (o.follow) {
        run_stream->Renew(follow.silence, "--follow-silence");
      } else {
        run_stream->Renew(o.timeout);
      }
      const std::vector<std::vector<double>> v = run->Next();
      if (t0 < 0) t0 = v[0][0];
      t = v[0][0] - t0;
      RunSample sample;
      sample.t = t;
      for (int i = 0; i < kArmJoints; ++i) {
        sample.actual_q[i] = v[1][i];
        sample.target_q[i] = v[2][i];
      }
      sample.runtime_state = static_cast<int>(v[3][0]);
      sample.robot_mode = static_cast<int>(v[4][0]);
      sample.safety_mode = static_cast<int>(v[5][0]);
      // The part the controller executes (its target's), so that a stop's sweep is measured
      // from the segment whose speed it has.
      sample.part = ExecutingPart(motion, sample.target_q);
      const PathDistance d = sample.part == kOffPath
                                 ? DistanceToPath(motion, sample.actual_q)
                                 : DistanceToPart(motion, sample.part, sample.actual_q);
      sample.distance = d.distance;
      sample.joint = d.joint;
      if (sample.runtime_state != last_runtime || sample.robot_mode != last_robot ||
          sample.safety_mode != last_safety) {
        states.push_back({{"t", t},
                          {"runtime_state", rtde::RuntimeStateName(sample.runtime_state)},
                          {"robot_mode", rtde::RobotModeName(sample.robot_mode)},
                          {"safety_mode", rtde::SafetyModeName(sample.safety_mode)}});
        last_runtime = sample.runtime_state;
        last_robot = sample.robot_mode;
        last_safety = sample.safety_mode;
      }
      if (o.follow) out.samples.push_back(sample);
      if (!out.failure.empty()) break;
      if (rtde::SafetyModeStops(sample.safety_mode) && (drain_secondary(), out.failure.empty())) {
        fail(Num("at t = %.3f s the robot entered ", t) + rtde::SafetyModeName(sample.safety_mode) +
             " (robot mode " + rtde::RobotModeName(sample.robot_mode) + ")");
        stop_needed = true;
        break;
      }
      if (!out.failure.empty()) break;
      if (played_at < 0) {
        if (sample.runtime_state == 2) {
          played_at = t;
        } else if (t > start_limit && (drain_secondary(), out.failure.empty())) {
          fail(Num("the program did not start within %g s", start_limit) + " (runtime state " +
               rtde::RuntimeStateName(sample.runtime_state) + ", robot mode " +
               rtde::RobotModeName(sample.robot_mode) + ", safety mode " +
               rtde::SafetyModeName(sample.safety_mode) + ")");
          stop_needed = true;  // it may start later, unwatched
          break;
        }
        continue;
      }
      if (o.follow && sample.distance > tube) {
        fail(Num("at t = %.3f s the arm left the certified path: ", t) + "joint " +
             std::to_string(d.joint + 1) + " (" + kUrJointNames[d.joint] + ") is " +
             Num("%.4f rad", sample.distance) + " beyond it, the tube is " + ScriptNumber(tube) +
             " rad");
        stop_needed = true;
        break;
      }
      if (sample.runtime_state == 1 || sample.runtime_state == 0) {
        // Stopped: by an exception the controller has reported (its message may come on the
        // secondary interface after RTDE's "stopped": waited for kStoppedDrain s, as UR's client
        // library drains messages after a program stops), else at its end only if the arm is at
        // the last target.
        drain_secondary(kStoppedDrain);
        if (!out.failure.empty()) break;
        int joint = 0;
        const double away = (sample.actual_q - last_target).cwiseAbs().maxCoeff(&joint);
        if (away > tube) {
          fail(Num("at t = %.3f s the program stopped before its end: ", t) + "joint " +
               std::to_string(joint + 1) + " (" + kUrJointNames[joint] + ") is " +
               Num("%.4f rad", away) + " from the last target");
        } else {
          out.completed = true;
        }
        break;
      }
      if (t - played_at > run_limit) {
        fail(Num("the program was still running %.1f s after it started", t - played_at) +
             Num(" (planned %.1f s with sleeps)", planned_s));
        stop_needed = true;
        break;
      }
    }
  } catch (const NetworkError& e) {
    fail(std::string(o.follow ? "lost sight of the run: "
                              : "lost the controller while following "
                                "the run: ") +
         e.what());
    stop_needed = true;
  }
  // A followed program that may still be running is stopped, and the stop confirmed over RTDE:
  // the program no longer playing and every joint standing still within o.stop_confirm.
  if (o.follow && stop_needed) {
    // The part executed when the stop was decided, and the radius certified around it.
    const int part = out.samples.empty() ? kOffPath : out.samples.back().part;
    double speed_there = 0.0;
    if (part >= 0) {
      out.stop_certified_radius = certified_radii.radius[static_cast<std::size_t>(part)];
      speed_there = certified_radii.speed[static_cast<std::size_t>(part)];
    } else if (part == -1) {
      out.stop_certified_radius = certified_radii.start_radius;
      speed_there = certified_radii.start_speed;
    } else {
      for (std::size_t k = 0; k < certified_radii.radius.size(); ++k) {
        if (certified_radii.radius[k] > out.stop_certified_radius) {
          out.stop_certified_radius = certified_radii.radius[k];
          speed_there = certified_radii.speed[k];
        }
      }
    }
    if (!out.samples.empty()) {
      out.stop_travel = out.samples.back().distance;
      stop_excess = out.stop_travel - out.stop_certified_radius;
    }
    const auto decided = std::chrono::steady_clock::now();
    stopped_by = StopProgram(o, follow.stop_deadline, follow.decel, version);
    reaction_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - decided).count();
    out.stop_sent = stopped_by.rfind("not stopped", 0) != 0;
    // The computed stopping time (the reaction and stopj's deceleration from the part's peak
    // speed): the confirmation may take that long, and at least o.stop_confirm.
    const double stop_time = follow.Reaction() + speed_there / follow.decel;
    confirm_s = std::max(o.stop_confirm, stop_time);
    std::string unconfirmed = "no confirmation";
    try {
      const auto until = DeadlineIn(confirm_s);
      std::optional<std::pair<double, JointVector>> last;
      while (std::chrono::steady_clock::now() < until) {
        run_stream->Renew(std::min(o.timeout, confirm_s));
        const std::vector<std::vector<double>> v = run->Next();
        JointVector q;
        for (int i = 0; i < kArmJoints; ++i) q[i] = v[1][i];
        const int runtime = static_cast<int>(v[3][0]);
        RunSample sample;
        sample.t = t0 >= 0 ? v[0][0] - t0 : 0.0;
        sample.actual_q = q;
        for (int i = 0; i < kArmJoints; ++i) sample.target_q[i] = v[2][i];
        sample.runtime_state = runtime;
        sample.robot_mode = static_cast<int>(v[4][0]);
        sample.safety_mode = static_cast<int>(v[5][0]);
        sample.part = part;
        PathDistance d =
            part == kOffPath ? DistanceToPath(motion, q) : DistanceToPart(motion, part, q);
        // The stop may land on the next part (the program went on during the reaction): the
        // nearer of the two, each against its own certified radius.
        double excess = d.distance - out.stop_certified_radius;
        if (part != kOffPath && part + 1 < static_cast<int>(certified_radii.radius.size())) {
          const PathDistance next = DistanceToPart(motion, part + 1, q);
          const double next_excess =
              next.distance - certified_radii.radius[static_cast<std::size_t>(part + 1)];
          if (next_excess < excess) {
            excess = next_excess;
            d = next;
            sample.part = part + 1;
          }
        }
        sample.distance = d.distance;
        sample.joint = d.joint;
        sample.stopping = true;
        out.stop_travel = std::max(out.stop_travel, d.distance);
        stop_excess = std::max(stop_excess, excess);
        out.samples.push_back(sample);
        double speed = std::numeric_limits<double>::infinity();
        if (last && v[0][0] > last->first) {
          speed = (q - last->second).cwiseAbs().maxCoeff() / (v[0][0] - last->first);
        }
        last = {{v[0][0], q}};
        if (runtime != 2 && speed <= kStoppedSpeed) {
          out.stop_confirmed = out.stop_sent;
          break;
        }
        unconfirmed = std::string("the program is ") + rtde::RuntimeStateName(runtime) +
                      Num(", the arm moves at %.3f rad/s", std::isfinite(speed) ? speed : 0.0);
      }
    } catch (const NetworkError& e) {
      unconfirmed = std::string("RTDE: ") + e.what();
    }
    if (out.stop_confirmed) {
      out.failure += "; stopped by " + stopped_by + ", confirmed";
    } else {
      out.failure += "; stopped by " + stopped_by + ", NOT CONFIRMED (" + unconfirmed +
                     Num(" within %g s): the arm may still be moving", confirm_s);
    }
    out.stop_outside = stop_excess > 0;
    if (out.StopOutsideCertificate()) {
      out.failure += Num("; THE STOP WENT %.4f rad FROM THE PATH, ", out.stop_travel) +
                     Num("%.4f rad beyond the radius its follow tube certified there", stop_excess);
    }
    if (reaction_s > 2 * follow.stop_deadline) {
      out.failure += Num("; the stop took %.3f s to send, ", reaction_s) +
                     Num("beyond the %.3f s (two stop deadlines) the certificate allows",
                         2 * follow.stop_deadline);
    }
  }
  out.stopped_by = stopped_by;
  try {
    run->Pause();
  } catch (const NetworkError&) {
  }
  double max_distance = 0.0;  // while the run was followed, before any stop
  for (const RunSample& s : out.samples) {
    if (!s.stopping) max_distance = std::max(max_distance, s.distance);
  }
  nlohmann::ordered_json stop_json = nullptr;
  if (o.follow && !stopped_by.empty()) {
    stop_json = {{"stopped_by", stopped_by},
                 {"confirmed", out.stop_confirmed},
                 {"command_s", reaction_s},
                 {"confirm_deadline_s", confirm_s},
                 {"travel", out.stop_travel},
                 {"certified_radius", out.stop_certified_radius},
                 {"within_certificate", !out.StopOutsideCertificate()}};
  }
  nlohmann::ordered_json certificate = nullptr;
  if (o.follow) {
    certificate = {{"tube", follow.tube},
                   {"silence", follow.silence},
                   {"stop_deadline", follow.stop_deadline},
                   {"decel", follow.decel},
                   {"reaction_s", follow.Reaction()}};
  }
  out.report["run"] = {
      {"completed", out.completed},
      {"failure", out.failure.empty() ? nullptr : nlohmann::ordered_json(out.failure)},
      {"duration_s", played_at >= 0 ? t - played_at : 0.0},
      {"planned_duration_s", planned_s},
      {"states", states},
      {"messages", messages},
      {"follow",
       o.follow ? nlohmann::ordered_json{{"tube", tube},
                                         {"samples", out.samples.size()},
                                         {"max_distance", max_distance},
                                         {"stopped_by", stopped_by.empty()
                                                            ? nullptr
                                                            : nlohmann::ordered_json(stopped_by)},
                                         {"stop_confirmed", out.stop_confirmed},
                                         {"follow_tube", certificate},
                                         {"stop", stop_json}}
                : nlohmann::ordered_json(nullptr)}};
  return out;
}

nlohmann::ordered_json RunLogJson(const SendRequest& o, const SendOutcome& r) {
  nlohmann::ordered_json samples = nlohmann::ordered_json::array();
  for (const RunSample& s : r.samples) {
    samples.push_back({{"t", s.t},
                       {"actual_q", JointsJson(s.actual_q)},
                       {"target_q", JointsJson(s.target_q)},
                       {"distance", s.distance},
                       {"joint", s.joint},
                       {"segment", s.part == kOffPath ? nlohmann::ordered_json(nullptr)
                                                      : nlohmann::ordered_json(s.part)},
                       {"stopping", s.stopping},
                       {"runtime_state", s.runtime_state},
                       {"robot_mode", s.robot_mode},
                       {"safety_mode", s.safety_mode}});
  }
  const nlohmann::ordered_json& run = r.report.contains("run") ? r.report["run"] : nullptr;
  return {{"format", "urplan-run-log"},
          {"version", 1},
          {"program", o.program},
          {"tube", run.is_object() && run["follow"].is_object() ? run["follow"]["tube"]
                                                                : nlohmann::ordered_json(nullptr)},
          {"completed", r.completed},
          {"failure", r.failure.empty() ? nullptr : nlohmann::ordered_json(r.failure)},
          {"states", run.is_object() ? run["states"] : nlohmann::ordered_json::array()},
          {"messages", run.is_object() ? run["messages"] : nlohmann::ordered_json::array()},
          {"samples", samples}};
}

RunLog LoadRunLog(const std::string& path) {
  const std::string text = ReadFileBytes(path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || doc.value("format", "") != "urplan-run-log") {
    throw InputError(path +
                     ": not a urplan run log (its \"format\" is not \"urplan-run-log\"; "
                     "send --follow --log writes one)");
  }
  if (doc.value("version", 0) != 1) throw InputError(path + ": a run log of another version");
  if (!doc.contains("samples") || !doc["samples"].is_array()) {
    throw InputError(path + ": field 'samples' must be an array");
  }
  RunLog log;
  if (doc.contains("tube") && doc["tube"].is_number()) log.tube = doc["tube"].get<double>();
  if (doc.contains("program") && doc["program"].is_string()) log.program = doc["program"];
  log.completed = doc.value("completed", false);
  if (doc.contains("failure") && doc["failure"].is_string()) log.failure = doc["failure"];
  std::vector<RunSample>& out = log.samples;
  std::size_t i = 0;
  for (const auto& s : doc["samples"]) {
    const std::string at = path + ": samples[" + std::to_string(i++) + "]";
    auto joints = [&](const char* key) {
      if (!s.is_object() || !s.contains(key) || !s[key].is_array() || s[key].size() != 6) {
        throw InputError(at + ": field '" + key + "' must be 6 numbers");
      }
      JointVector q;
      for (int j = 0; j < 6; ++j) {
        if (!s[key][j].is_number() || !std::isfinite(s[key][j].get<double>())) {
          throw InputError(at + ": field '" + key + "' must be 6 finite numbers");
        }
        q[j] = s[key][j].get<double>();
      }
      return q;
    };
    RunSample r;
    r.actual_q = joints("actual_q");
    r.target_q = joints("target_q");
    auto number = [&](const char* key) {
      if (!s.contains(key) || !s[key].is_number() || !std::isfinite(s[key].get<double>())) {
        throw InputError(at + ": field '" + key + "' must be a finite number");
      }
      return s[key].get<double>();
    };
    r.t = number("t");
    r.distance = number("distance");
    r.joint = static_cast<int>(number("joint"));
    r.runtime_state = static_cast<int>(number("runtime_state"));
    r.robot_mode = static_cast<int>(number("robot_mode"));
    r.safety_mode = static_cast<int>(number("safety_mode"));
    // Since the follow tube: the segment executed and whether a stop had been sent.
    if (s.contains("segment") && s["segment"].is_number_integer()) r.part = s["segment"];
    if (s.contains("stopping")) {
      if (!s["stopping"].is_boolean())
        throw InputError(at + ": field 'stopping' must be a boolean");
      r.stopping = s["stopping"];
    }
    if (!out.empty() && r.t < out.back().t) throw InputError(at + ": its time goes back");
    out.push_back(r);
  }
  return log;  // a run that failed before its first sample has none
}

std::string DeviationPlotSvg(const RunLog& log) {
  constexpr double kW = 800, kH = 300, kLeft = 60, kRight = 20, kTop = 20, kBottom = 40;
  const double t0 = log.samples.front().t, t1 = std::max(log.samples.back().t, t0 + 1e-9);
  double top = log.tube;
  for (const RunSample& s : log.samples) top = std::max(top, s.distance);
  top = top > 0 ? top * 1.1 : 1e-3;
  auto x = [&](double t) { return kLeft + (t - t0) / (t1 - t0) * (kW - kLeft - kRight); };
  auto y = [&](double d) { return kH - kBottom - d / top * (kH - kTop - kBottom); };
  std::string out = Num("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\"", kW) +
                    Num(" height=\"%g\">\n", kH);
  out += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out += "<text x=\"" + Num("%g", kLeft) +
         "\" y=\"14\" font-size=\"12\" font-family=\"sans-serif\">distance from the certified "
         "path [mrad] over time [s]" +
         (log.completed ? std::string(": ran to its end") : ": " + log.failure.substr(0, 80)) +
         "</text>\n";
  out += Num("<line x1=\"%g\"", kLeft) + Num(" y1=\"%g\"", y(0)) + Num(" x2=\"%g\"", kW - kRight) +
         Num(" y2=\"%g\" stroke=\"black\"/>\n", y(0));
  out += Num("<line x1=\"%g\"", kLeft) + Num(" y1=\"%g\"", y(0)) + Num(" x2=\"%g\"", kLeft) +
         Num(" y2=\"%g\" stroke=\"black\"/>\n", y(top));
  for (int k = 0; k <= 4; ++k) {
    const double d = top * k / 4, t = t0 + (t1 - t0) * k / 4;
    out +=
        Num("<text x=\"4\" y=\"%g\" font-size=\"10\">", y(d) + 3) + Num("%.3g</text>\n", d * 1e3);
    out += Num("<text x=\"%g\"", x(t) - 8) + Num(" y=\"%g\" font-size=\"10\">", kH - kBottom + 14) +
           Num("%.3g</text>\n", t);
  }
  if (log.tube > 0) {
    out += Num("<line x1=\"%g\"", kLeft) + Num(" y1=\"%g\"", y(log.tube)) +
           Num(" x2=\"%g\"", kW - kRight) +
           Num(" y2=\"%g\" stroke=\"red\" stroke-dasharray=\"6,4\"/>\n", y(log.tube));
    out += Num("<text x=\"%g\"", kW - kRight - 90) +
           Num(" y=\"%g\" font-size=\"10\" fill=\"red\">", y(log.tube) - 4) +
           Num("tube %.3g mrad</text>\n", log.tube * 1e3);
  }
  out += "<polyline fill=\"none\" stroke=\"#1f5fa8\" stroke-width=\"1.5\" points=\"";
  for (const RunSample& s : log.samples) out += Num("%.2f,", x(s.t)) + Num("%.2f ", y(s.distance));
  out += "\"/>\n</svg>\n";
  return out;
}

}  // namespace urplan
