#include "src/app/export.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "src/app/verify.h"
#include "src/io/script_stamp.h"
#include "src/platform/sha256.h"

namespace urplan {
namespace {

// The report's program: start -> goal, sleep, goal -> start, sleep. The arm stops (r = 0) at
// the first target and wherever a sleep follows.
UrProgram Program(const Path& path, const ProgramOptions& o) {
  UrProgram program;
  program.name = o.bare ? "" : o.name;
  if (!o.bare && o.start_guard) {
    ScriptStep guard;
    guard.kind = ScriptStep::Kind::kStartGuard;
    guard.q = path.front();
    guard.tolerance = o.start_tolerance;
    program.steps.push_back(guard);
  }
  auto move = [&](const JointVector& q, bool stop) {
    ScriptStep s;
    s.q = q;
    s.move = o.verify.move;
    if (stop) s.move.r = 0.0;
    program.steps.push_back(s);
  };
  auto sleep = [&] {
    ScriptStep s;
    s.kind = ScriptStep::Kind::kSleep;
    s.seconds = o.sleep_s;
    program.steps.push_back(s);
  };
  for (std::size_t i = 0; i < path.size(); ++i) move(path[i], i == 0 || i + 1 == path.size());
  sleep();
  if (!o.one_way) {
    for (std::size_t i = path.size() - 1; i-- > 0;) move(path[i], i == 0);
    sleep();
  }
  return program;
}

std::string Fixed(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string FileName(const std::string& path, const char* fallback) {
  return path.empty() ? fallback : std::filesystem::path(path).filename().string();
}

std::vector<std::string> Header(const ProgramOptions& o, const Scene& scene,
                                const TrajectoryFile& trajectory, const VerifyReport& r) {
  const MoveParameters& m = o.verify.move;
  std::string closest =
      r.geom1 >= 0 ? " (" + scene.GeomName(r.geom1) + " vs " + scene.GeomName(r.geom2) + ")" : "";
  std::vector<std::string> lines = {
      "urplan export: the motion below was verified before it was written (urplan verify)",
      "scene: " + FileName(scene.path(), "(none)"),
      "trajectory: " + FileName(trajectory.source, "(in memory)"),
      "planner: " + trajectory.PlannerSummary(),
      "min_clearance: " + Fixed(r.min_clearance, 6) + " m" + closest + ", required " +
          ScriptNumber(o.verify.clearance) + " m; every segment certified, not sampled",
      "limits: joint ranges; speed <= " + ScriptNumber(o.verify.max_speed) +
          " rad/s, acceleration <= " + ScriptNumber(o.verify.max_accel) + " rad/s^2",
      "movej: a=" + ScriptNumber(m.a) + " v=" + ScriptNumber(m.v) + " t=" + ScriptNumber(m.t) +
          " r=" + ScriptNumber(m.r) +
          (r.blends ? " (" + std::to_string(r.blends) + " blended corners certified)" : "") +
          "; duration " + Fixed(r.duration, 3) + " s with sleeps" +
          (m.r > 0 ? " (blends shorten it)" : ""),
      o.start_guard
          ? std::string(kStartGuardHeader) + ScriptNumber(o.start_tolerance) +
                " rad: before any motion the program halts with an error popup unless every "
                "joint is within it of the start; the first movej, from anywhere within it, is "
                "certified" +
                (r.start_box && std::isfinite(r.start_box->clearance_bound)
                     ? " (clearance >= " + Fixed(r.start_box->clearance_bound, 6) + " m)"
                     : std::string())
          : std::string(kStartGuardHeader) +
                "none (export --no-start-guard): the first movej goes to the start from "
                "wherever the arm is, unchecked; start the program with the arm at the start",
      "the TCP of the controller must match the model's TCP '" + scene.tcp_name() +
          "' for the blend radius to mean what was verified",
  };
  if (r.follow_tube) lines.push_back(FollowTubeHeader(r.follow_tube->tube, r.follow_tube->radii));
  // The files the motion was verified in (the model's identity): send --scene compares them.
  const std::vector<std::string> identity = IdentityComments(scene.identity());
  lines.insert(lines.begin() + 2, identity.begin(), identity.end());
  if (!scene.user_excluded().empty()) {
    std::string pairs;
    for (const std::string& p : scene.user_excluded()) pairs += (pairs.empty() ? "" : ", ") + p;
    lines.push_back("not checked (--exclude): the body pairs " + pairs +
                    ", which MuJoCo collides; every other pair MuJoCo collides was");
  }
  return lines;
}

}  // namespace

nlohmann::ordered_json ExportedProgram::ToJson(const std::string& written) const {
  nlohmann::ordered_json doc = {{"written", written},
                                {"verified", verified},
                                {"movej", movej},
                                {"min_clearance", report.min_clearance},
                                {"blends_certified", report.blends},
                                {"duration_s", report.duration},
                                {"checks", report.checks},
                                {"scene_identity", scene_identity}};
  if (!stamp.empty()) doc["stamp"] = stamp;
  if (report.follow_tube) doc["follow_tube"] = FollowTubeJson(*report.follow_tube);
  return doc;
}

ExportedProgram ExportProgram(const std::shared_ptr<const Scene>& scene,
                              const TrajectoryFile& trajectory, const ProgramOptions& o) {
  if (!o.bare && !IsValidProgramName(o.name)) {
    throw InputError("the program name '" + o.name +
                     "' must be [A-Za-z_][A-Za-z0-9_]* of at most 31 characters");
  }
  if (trajectory.path.empty()) throw InputError("the trajectory has no points");
  if (!o.bare && o.start_guard &&
      !(o.start_tolerance > 0 && o.start_tolerance <= kMaxStartTolerance)) {
    throw InputError("the start tolerance must be in (0, " + ScriptNumber(kMaxStartTolerance) +
                     "] rad");
  }
  if (o.verify.follow_tube && o.bare) {
    throw InputError(
        "--follow-tube is recorded in the program's stamped header, and a --bare "
        "export has none");
  }
  const std::string label = trajectory.source.empty() ? "trajectory" : trajectory.source;
  UrProgram program = Program(trajectory.path, o);
  const ScriptMotion motion = MotionOf(program, label);
  ExportedProgram out;
  out.report = Verify(scene, motion, ProgramVerifyOptions(o.verify));
  out.movej = motion.path.size();
  if (!out.report.verified) return out;
  out.scene_identity = scene->identity().sha256;
  std::string text;
  if (!o.bare) {
    program.comments = Header(o, *scene, trajectory, out.report);
    text = InsertStamp(WriteUrScript(program), "# the TCP of the controller");
  } else {
    text = WriteUrScript(program);
  }
  // What is written must be what was verified: read the text back and compare exactly.
  const ScriptMotion written = MotionOf(ParseUrScript(text, label), label);
  if (!SameMotion(written, motion)) {
    throw std::logic_error("the program text does not read back as the verified motion");
  }
  out.verified = true;
  out.text = std::move(text);
  if (!o.bare) out.stamp = CheckStamp(out.text).stamp;
  return out;
}

}  // namespace urplan
