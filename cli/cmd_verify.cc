// urplan verify: certifies a trajectory as the controller will run it (see src/certify/verifier.h).
#include <filesystem>
#include <iostream>

#include "src/io/atomic_file.h"
#include "src/scene/problem.h"
#include "src/io/script_stamp.h"
#include "src/io/sha256.h"
#include "src/io/trajectory_io.h"
#include "src/io/urscript.h"
#include "src/certify/verifier.h"
#include "cli/cli.h"

namespace urplan::cli {
namespace {

struct VerifyCliOptions {
  std::string scene, trajectory, problem;
  SceneFlags scene_flags;
  VerifyOptions verify;
};

int RunVerify(VerifyCliOptions options) {
  const auto scene = Scene::Load(options.scene, options.scene_flags.options());
  if (!options.problem.empty()) {
    const Problem p = LoadProblem(options.problem);
    options.verify.start = p.start;
    options.verify.goal = p.goal;
  }
  Path path;
  nlohmann::ordered_json program_json;
  if (IsScriptPath(options.trajectory)) {
    // The motion the program encodes, with its own movej parameters, blends and sleeps.
    const std::string text = ReadFileBytes(options.trajectory);
    const UrProgram program = ParseUrScript(text, options.trajectory);
    const ScriptMotion motion = MotionOf(program, options.trajectory);
    path = motion.path;
    options.verify = ProgramVerifyOptions(motion, options.verify);
    const StampCheck stamp = CheckStamp(text);
    program_json = {{"name", program.name},
                    {"movej", motion.path.size()},
                    {"sleep_s", motion.sleep_s},
                    {"stamp", StampStatusName(stamp.status)}};
    if (!stamp.scene_sha256.empty()) {
      const bool same = stamp.scene_sha256 == Sha256OfFile(options.scene);
      program_json["scene_sha256_matches"] = same;
      if (!same) {
        std::cerr << "urplan verify: note: the program's header names another scene (SHA-256 "
                  << stamp.scene_sha256 << "); verifying it in " << options.scene << "\n";
      }
    }
  } else {
    path = LoadTrajectory(options.trajectory, *scene);
  }
  const VerifyReport r = Verify(scene, path, options.verify);
  nlohmann::ordered_json violations = nlohmann::ordered_json::array();
  for (const Violation& v : r.violations) {
    violations.push_back({{"kind", v.kind}, {"message", v.message}, {"segment", v.segment}});
    std::cerr << "urplan verify: " << v.message << "\n";
  }
  nlohmann::ordered_json geoms = nlohmann::ordered_json::array();
  if (r.geom1 >= 0) geoms = {scene->GeomName(r.geom1), scene->GeomName(r.geom2)};
  nlohmann::ordered_json doc = {
      {"verified", r.verified},
      {"min_clearance", r.min_clearance_segment >= 0 ? r.min_clearance : 0.0},
      {"min_clearance_at",
       {{"segment", r.min_clearance_segment}, {"s", r.min_clearance_s}, {"geoms", geoms}}},
      {"segments", r.segments},
      {"checks", r.checks},
      {"blends", r.blends},
      {"duration_s", r.duration},
      {"clearance_required", options.verify.clearance},
      {"violations", violations}};
  if (!program_json.is_null()) doc["program"] = program_json;
  PrintJson(doc);
  return r.verified ? kExitOk : kExitNo;
}

}  // namespace

void RegisterVerify(CLI::App& root, Commands& commands) {
  auto options = std::make_shared<VerifyCliOptions>();
  CLI::App* app = root.add_subcommand(
      "verify",
      "Certify a trajectory: every segment collision-free (not sampled), limits, speeds; exit 0/1");
  app->add_option("trajectory", options->trajectory,
                  "Trajectory JSON (from urplan plan) or URScript program (.script)")
      ->required();
  app->add_option("--scene", options->scene, "MJCF scene file")->required();
  options->scene_flags.Add(app);
  app->add_option("--problem", options->problem, "Problem JSON whose start and goal must match");
  VerifyOptions& v = options->verify;
  AddVerifyOptions(app, v, "movej blend radius [m] (a trajectory JSON's corners)");
  app->footer(
      "Examples:\n"
      "  urplan verify --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json\n"
      "  urplan verify --scene mjcf/scenes/seed_workspace.xml t.json --clearance 0.001 \\\n"
      "      --problem mjcf/problems/seed.json\n"
      "  urplan verify --scene mjcf/scenes/seed_workspace.xml out/seed.script\n"
      "A program is verified with its own movej parameters (--a --v --t --r are ignored).");
  commands.push_back({app, [options] { return RunVerify(*options); }});
}

}  // namespace urplan::cli
