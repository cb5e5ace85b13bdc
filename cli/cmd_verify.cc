// urplan verify: certifies a trajectory as the controller will run it (see src/certify/verifier.h).
#include <iostream>

#include "cli/cli.h"
#include "src/app/verify.h"
#include "src/model/problem.h"

namespace urplan::cli {
namespace {

struct VerifyCliOptions {
  std::string scene, trajectory, problem;
  SceneFlags scene_flags;
  VerifyOptions verify;
};

int RunVerify(VerifyCliOptions options) {
  if (IsTaskInput(options.trajectory)) {
    if (!options.problem.empty()) {
      throw InputError(options.trajectory + " is a task: --problem does not apply");
    }
    return VerifyTaskFor(options.trajectory, options.scene);
  }
  std::optional<Problem> problem;
  if (!options.problem.empty()) problem = LoadProblem(options.problem);
  const auto scene = Scene::Load(options.scene, options.scene_flags.options(problem));
  if (problem) ApplyProblem(*problem, *scene, &options.verify);
  const MotionToVerify motion = ReadMotionToVerify(options.trajectory, *scene, options.verify);
  for (const std::string& note : motion.notes) std::cerr << "urplan verify: note: " << note << "\n";
  const VerifyReport r = Verify(scene, motion.motion, motion.options);
  for (const Violation& v : r.violations) std::cerr << "urplan verify: " << v.message << "\n";
  const nlohmann::ordered_json doc = VerifyReportJson(*scene, r, motion.options, motion.program);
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
                  "Trajectory JSON (from urplan plan), URScript program (.script), or a task "
                  "result or task program (urplan task)")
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
