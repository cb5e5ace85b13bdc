#include "src/app/verify.h"

#include <cmath>
#include <filesystem>
#include <optional>

#include "src/app/ik.h"
#include "src/io/script_stamp.h"
#include "src/io/trajectory_file.h"
#include "src/platform/atomic_file.h"
#include "src/platform/sha256.h"

namespace urplan {

VerifyOptions ProgramVerifyOptions(VerifyOptions base) {
  base.goal_anywhere = true;
  return base;
}

void ApplyProblem(const Problem& problem, const Scene& scene, VerifyOptions* options) {
  options->start = problem.start;
  if (problem.goal_pose) {
    options->goal.reset();
    // The frame the problem names: its goal's site, else its TCP (tcp_site), as plan places it.
    const std::string& site = problem.goal_pose->site;
    options->goal_pose = VerifyOptions::GoalPose{
        TargetInBase(scene, *problem.goal_pose),
        TargetFrame(scene, site.empty() ? problem.scene_options.tcp : site)};
  } else {
    options->goal = problem.goal;
    options->more_goals = problem.more_goals;
  }
}

bool IsScriptPath(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".script" || ext == ".urscript";
}

MotionToVerify ReadMotionToVerify(const std::string& file, const Scene& scene, VerifyOptions base) {
  MotionToVerify out;
  if (!IsScriptPath(file)) {
    out.motion = ProgramMotion::Uniform(LoadTrajectory(file, scene), base.move);
    out.options = base;
    return out;
  }
  const std::string text = ReadFileBytes(file);
  const UrProgram program = ParseUrScript(text, file);
  const ScriptMotion motion = MotionOf(program, file);
  out.motion = motion;
  out.options = ProgramVerifyOptions(base);
  const StampCheck stamp = CheckStamp(text);
  out.program = {{"name", program.name},
                 {"movej", motion.path.size()},
                 {"sleep_s", motion.sleep_s},
                 {"stamp", StampStatusName(stamp.status)},
                 {"start_guard", nullptr}};
  const std::optional<double> header = HeaderStartTolerance(program.comments);
  if (!motion.guard && header && *header > 0) {
    throw InputError(file + ": its header records a start guard of " + ScriptNumber(*header) +
                     " rad and the program has none: the guard was removed");
  }
  if (motion.guard) {
    out.program["start_guard"] = {{"tolerance", motion.guard->tolerance},
                                  {"line", motion.guard_line}};
    // The header says what tolerance was exported; a guard that says otherwise was edited.
    if (header && *header == 0) {
      throw InputError(file + ":" + std::to_string(motion.guard_line) +
                       ": its header says the program has no start guard, and it has one");
    }
    if (header && *header != motion.guard->tolerance) {
      throw InputError(file + ":" + std::to_string(motion.guard_line) +
                       ": the start guard's tolerance " + ScriptNumber(motion.guard->tolerance) +
                       " rad is not the " + ScriptNumber(*header) +
                       " rad its header was exported with: the guard was edited");
    }
  } else {
    out.notes.push_back(
        "the program has no start guard: its first movej goes to the start from wherever the "
        "arm is, unchecked (export without --no-start-guard, or send checks the arm's pose)");
  }
  // A program exported with a follow tube is verified with it: the certificate send relies on.
  if (const std::optional<FollowTube> tube = HeaderFollowTube(program.comments)) {
    out.options.follow_tube = *tube;
    out.program["follow_tube"] = {{"tube", tube->tube},
                                  {"silence", tube->silence},
                                  {"stop_deadline", tube->stop_deadline},
                                  {"decel", tube->decel}};
  }
  if (stamp.status != StampCheck::Status::kAbsent || !stamp.scene.sha256.empty() ||
      !stamp.scene_sha256.empty()) {
    const std::string mismatch = SceneMismatch(stamp, scene.identity(), scene.path());
    out.program["scene_identity_matches"] = mismatch.empty();
    if (!mismatch.empty()) {
      out.notes.push_back("the program's header: " + mismatch + "; verifying it in " +
                          scene.path() + " (send --scene refuses it)");
    }
  }
  return out;
}

nlohmann::ordered_json FollowTubeJson(const VerifyReport::FollowTubeReport& t) {
  nlohmann::ordered_json segments = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < t.radii.radius.size(); ++k) {
    segments.push_back({{"speed", t.radii.speed[k]}, {"radius", t.radii.radius[k]}});
  }
  return {{"tube", t.tube.tube},
          {"silence", t.tube.silence},
          {"stop_deadline", t.tube.stop_deadline},
          {"decel", t.tube.decel},
          {"reaction_s", t.tube.Reaction()},
          {"certified", t.certified},
          {"clearance_bound", t.certified && std::isfinite(t.clearance_bound)
                                  ? nlohmann::ordered_json(t.clearance_bound)
                                  : nlohmann::ordered_json(nullptr)},
          {"start_radius", t.radii.start_radius},
          {"checks", t.checks},
          {"segments", segments}};
}

nlohmann::ordered_json VerifyReportJson(const Scene& scene, const VerifyReport& r,
                                        const VerifyOptions& options,
                                        const nlohmann::ordered_json& program) {
  nlohmann::ordered_json violations = nlohmann::ordered_json::array();
  for (const Violation& v : r.violations) {
    violations.push_back({{"kind", v.kind}, {"message", v.message}, {"segment", v.segment}});
  }
  nlohmann::ordered_json geoms = nlohmann::ordered_json::array();
  if (r.geom1 >= 0) geoms = {scene.GeomName(r.geom1), scene.GeomName(r.geom2)};
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  for (const ModelIdentity::File& f : scene.identity().files) {
    files.push_back({{"role", f.role},
                     {"name", f.name.empty() ? scene.path() : f.name},
                     {"sha256", f.sha256.empty() ? nlohmann::ordered_json(nullptr)
                                                 : nlohmann::ordered_json(f.sha256)}});
  }
  nlohmann::ordered_json doc = {
      {"verified", r.verified},
      {"scene", {{"path", scene.path()}, {"identity", scene.identity().sha256}, {"files", files}}},
      {"min_clearance", r.min_clearance_segment >= 0 ? r.min_clearance : 0.0},
      {"min_clearance_at",
       {{"segment", r.min_clearance_segment}, {"s", r.min_clearance_s}, {"geoms", geoms}}},
      {"segments", r.segments},
      {"checks", r.checks},
      {"blends", r.blends},
      {"duration_s", r.duration},
      {"clearance_required", options.clearance},
      {"excluded_pairs", scene.user_excluded()},
      {"violations", violations}};
  if (r.start_box) {
    const BoxCertificate& b = *r.start_box;
    auto finite = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr; };
    doc["start_guard"] = {{"tolerance", r.start_tolerance},
                          {"certified", b.certified},
                          {"clearance_bound", b.certified ? finite(b.clearance_bound) : nullptr},
                          {"start_clearance", finite(b.centre_clearance)},
                          {"certifiable_tolerance",
                           finite(std::max(0.0, b.certifiable_half_width - kStartGuardMargin))},
                          {"checks", b.checks}};
  }
  if (r.follow_tube) doc["follow_tube"] = FollowTubeJson(*r.follow_tube);
  if (!program.is_null()) doc["program"] = program;
  return doc;
}

}  // namespace urplan
