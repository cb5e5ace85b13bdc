#include "src/app/send.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "src/io/script_stamp.h"
#include "src/io/urscript.h"
#include "src/platform/atomic_file.h"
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

}  // namespace

SendOutcome SendProgram(const SendRequest& o) {
  SendOutcome out;
  const std::string text = ReadFileBytes(o.program);
  const UrProgram program = ParseUrScript(text, o.program);  // the subset urplan verifies
  if (program.name.empty()) {
    throw InputError(o.program +
                     ": not a def ... end program (a --bare export carries no stamp and the "
                     "controller runs each line of it on its own)");
  }
  const StampCheck stamp = CheckStamp(text);
  if (stamp.status != StampCheck::Status::kValid) {
    return Refuse(out, o.program +
                           (stamp.status == StampCheck::Status::kAbsent
                                ? ": has no verification stamp (export it with urplan export)"
                                : ": its verification stamp does not match its text: it was "
                                  "edited after urplan export verified it; export it again") +
                           "; nothing sent");
  }
  if (!o.scene.empty()) {
    const std::string sha = Sha256OfFile(o.scene);
    if (sha != stamp.scene_sha256) {
      return Refuse(out, o.program + " was verified in a scene with SHA-256 " + stamp.scene_sha256 +
                             "; " + o.scene + " has " + sha + " (the scene changed); nothing sent");
    }
  }
  const ScriptMotion motion = MotionOf(program, o.program);
  const JointVector& start = motion.path.front();
  const double tolerance = o.tolerance > 0 ? o.tolerance
                           : motion.guard  ? motion.guard->tolerance
                                           : kDefaultStartTolerance;
  if (motion.guard && o.tolerance > motion.guard->tolerance) {
    out.notes.push_back("--tolerance " + ScriptNumber(o.tolerance) +
                        " rad is wider than the program's start guard (" +
                        ScriptNumber(motion.guard->tolerance) +
                        " rad): the guard will still halt the program beyond its own");
  }
  nlohmann::ordered_json pose_check = nullptr;
  if (o.no_pose_check) {
    out.notes.push_back(std::string("--no-pose-check: the arm's pose was not read; ") +
                        (motion.guard ? "the program's start guard still checks it"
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
    for (const std::string& m : arm.messages) out.notes.push_back("controller: " + m);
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
  try {
    TcpConnection conn(o.host, o.port, DeadlineIn(o.timeout));
    conn.SendAll(text, DeadlineIn(o.timeout));
    conn.ShutdownWrite();
    // The controller streams its state on this port; closing with it unread would reset the
    // connection, which may drop the program before the controller has read it.
    conn.DrainUntilClosed(DeadlineIn(std::min(o.timeout, 0.5)));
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
      {"pose_check", pose_check}};
  return out;
}

}  // namespace urplan
