// urplan export: verifies a trajectory as the program will run it, then writes the URScript
// program (src/app/export.h: the header, the stamp and the read-back check live there).
#include <iostream>

#include "cli/cli.h"
#include "src/app/export.h"
#include "src/platform/atomic_file.h"

namespace urplan::cli {
namespace {

struct ExportCliOptions {
  std::string scene, trajectory, problem, out;
  SceneFlags scene_flags;
  ProgramOptions program;
  bool no_start_guard = false, tolerance_given = false;
  // --follow-tube and the stop it certifies (src/certify/follow_tube.h).
  double follow_tube = 0.0;
  FollowTube follow;
};

int RunExport(ExportCliOptions o) {
  if (!o.program.bare && !IsValidProgramName(o.program.name)) {
    throw InputError("--name '" + o.program.name +
                     "' must be [A-Za-z_][A-Za-z0-9_]* of at most 31 characters");
  }
  if (IsTaskInput(o.trajectory)) {
    // A task result (urplan task plan): re-certified and written as one program.
    if (!o.problem.empty() || o.program.bare || o.no_start_guard) {
      throw InputError(o.trajectory +
                       " is a task result: --problem, --bare and --no-start-guard do not apply");
    }
    if (o.follow_tube > 0) {
      throw InputError(o.trajectory +
                       " is a task result: --follow-tube does not apply (send "
                       "--follow follows movej programs)");
    }
    return ExportTaskFor(o.trajectory, o.scene, o.out, o.program.name, o.program.start_tolerance);
  }
  std::optional<Problem> problem;
  if (!o.problem.empty()) problem = LoadProblem(o.problem);
  const auto scene = Scene::Load(o.scene, o.scene_flags.options(problem));
  const TrajectoryFile trajectory = ReadTrajectoryFile(o.trajectory, *scene);
  if (problem) ApplyProblem(*problem, *scene, &o.program.verify);
  if (o.program.bare && (o.no_start_guard || o.tolerance_given)) {
    throw InputError(std::string(o.no_start_guard ? "--no-start-guard" : "--start-tolerance") +
                     " with --bare: a bare program has no start guard");
  }
  if (o.no_start_guard && o.tolerance_given) {
    throw InputError("--start-tolerance with --no-start-guard: there is no guard to set");
  }
  o.program.start_guard = !o.no_start_guard;
  if (o.follow_tube > 0) {
    o.follow.tube = o.follow_tube;
    if (const std::string why = FollowTubeProblem(o.follow); !why.empty()) {
      throw InputError("--follow-tube: " + why);
    }
    o.program.verify.follow_tube = o.follow;
  }
  const ExportedProgram exported = ExportProgram(scene, trajectory, o.program);
  if (!exported.verified) {
    for (const Violation& v : exported.report.violations)
      std::cerr << "urplan export: " << v.message << "\n";
    std::cerr << "urplan export: not verified; nothing written to " << o.out << "\n";
    return kExitNo;
  }
  WriteFileAtomically(o.out, exported.text);
  if (o.program.bare) {
    std::cerr << "urplan export: " << o.out
              << " is bare (--bare): no start guard, header or stamp; its first movej goes to "
                 "the start from wherever the arm is, unchecked\n";
  } else if (o.no_start_guard) {
    std::cerr << "urplan export: " << o.out
              << " has no start guard (--no-start-guard): its first movej goes to the start "
                 "from wherever the arm is, unchecked\n";
  }
  PrintJson(exported.ToJson(o.out));
  return kExitOk;
}

}  // namespace

void RegisterExport(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<ExportCliOptions>();
  CLI::App* app = root.add_subcommand(
      "export", "Verify a trajectory as the program will run it, then write it as URScript");
  app->add_option("trajectory", o->trajectory,
                  "Trajectory JSON (from urplan plan), or a task result (urplan task plan)")
      ->required();
  app->add_option("--scene", o->scene, "MJCF scene file")->required();
  app->add_option("--out", o->out, "URScript file to write")->required();
  o->scene_flags.Add(app);
  app->add_option("--problem", o->problem, "Problem JSON whose start and goal must match");
  VerifyOptions& v = o->program.verify;
  AddVerifyOptions(app, v, "blend radius [m] at intermediate waypoints (certified)");
  app->add_option("--sleep", o->program.sleep_s,
                  "seconds to hold at the goal and back at the start")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app->add_flag("--one-way", o->program.one_way, "Start to goal only (no return to the start)");
  app->add_flag("--bare", o->program.bare,
                "The report's exact format: movej and sleep lines, no def, header or stamp");
  app->add_option("--start-tolerance", o->program.start_tolerance,
                  "Start guard: the program halts, before any motion, unless every joint is "
                  "within this many rad of the start (certified: the first movej from anywhere "
                  "within it)")
      ->check(CLI::Range(1e-9, kMaxStartTolerance))
      ->capture_default_str()
      ->each([o](const std::string&) { o->tolerance_given = true; });
  app->add_flag("--no-start-guard", o->no_start_guard,
                "No start guard: the first movej goes to the start from wherever the arm is "
                "(said in the header)");
  app->add_option("--name", o->program.name, "Program name (def NAME():)")->capture_default_str();
  CLI::Option* follow_tube =
      app->add_option("--follow-tube", o->follow_tube,
                      "Certify the tube send --follow holds the run to (rad, every joint) and the "
                      "stop it makes: every segment widened by the tube and what the arm sweeps "
                      "until it stands still")
          ->check(CLI::Range(kMinFollowTube, kMaxStartTolerance));
  app->add_option("--follow-silence", o->follow.silence,
                  "With --follow-tube: the RTDE silence (s) send --follow calls a lost sight")
      ->check(CLI::Range(0.008, 10.0))
      ->capture_default_str()
      ->needs(follow_tube);
  app->add_option("--stop-deadline", o->follow.stop_deadline,
                  "With --follow-tube: each stop command's deadline (s): the dashboard stop, "
                  "then the stopj program")
      ->check(CLI::Range(1e-3, 1.0))
      ->capture_default_str()
      ->needs(follow_tube);
  app->add_option("--stop-decel", o->follow.decel,
                  "With --follow-tube: the stop's deceleration (rad/s^2, stopj's a)")
      ->check(CLI::Range(0.1, 40.0))
      ->capture_default_str()
      ->needs(follow_tube);
  app->footer(
      "Examples:\n"
      "  urplan export --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json \\\n"
      "      --out out/seed.script\n"
      "  urplan export --scene S.xml t.json --out p.script --r 0.02 --clearance 0.001\n"
      "  urplan export --scene S.xml t.json --out p.script --start-tolerance 0.015\n"
      "  urplan export --scene S.xml t.json --out p.script --v 0.3 --follow-tube 0.01");
  commands.push_back({app, [o] { return RunExport(*o); }});
}

}  // namespace urplan::cli
