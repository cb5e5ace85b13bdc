// urplan export: verifies a trajectory as the program will run it, then writes the URScript
// program (src/io/urscript.h) with a header that says what was verified and a verification stamp.
// Nothing is written unless the program read back from the text is the motion that was verified.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "src/io/atomic_file.h"
#include "src/io/script_stamp.h"
#include "src/io/sha256.h"
#include "src/io/trajectory_io.h"
#include "src/io/urscript.h"
#include "src/certify/verifier.h"
#include "cli/cli.h"

namespace urplan::cli {
namespace {

struct ExportOptions {
  std::string scene, trajectory, problem, out, name = "urplan_program";
  SceneFlags scene_flags;
  VerifyOptions verify;
  double sleep = 2.0;
  bool one_way = false, bare = false;
};

// The planner and seed recorded in the trajectory file ("unknown" when it has none).
std::string PlannerOf(const std::string& trajectory) {
  std::ifstream in(trajectory);
  const auto doc = nlohmann::json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.contains("planner") || !doc["planner"].is_object()) {
    return "unknown";
  }
  const auto& p = doc["planner"];
  std::string out = p.value("name", std::string("unknown"));
  if (p.contains("seed") && p["seed"].is_number_integer()) {
    out += ", seed " + std::to_string(p["seed"].get<long long>());
  }
  return out;
}

// The report's program: start -> goal, sleep, goal -> start, sleep. The arm stops (r = 0) at
// the first target and wherever a sleep follows.
UrProgram Program(const Path& path, const ExportOptions& o) {
  UrProgram program;
  program.name = o.bare ? "" : o.name;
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
    s.seconds = o.sleep;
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

std::vector<std::string> Header(const ExportOptions& o, const Scene& scene,
                                const std::string& scene_sha, const VerifyReport& r) {
  const MoveParameters& m = o.verify.move;
  std::string closest =
      r.geom1 >= 0 ? " (" + scene.GeomName(r.geom1) + " vs " + scene.GeomName(r.geom2) + ")" : "";
  return {
      "urplan export: the motion below was verified before it was written (urplan verify)",
      "scene: " + std::filesystem::path(o.scene).filename().string(),
      std::string(kSceneShaComment.substr(2)) + scene_sha,
      "trajectory: " + std::filesystem::path(o.trajectory).filename().string(),
      "planner: " + PlannerOf(o.trajectory),
      "min_clearance: " + Fixed(r.min_clearance, 6) + " m" + closest + ", required " +
          ScriptNumber(o.verify.clearance) + " m; every segment certified, not sampled",
      "limits: joint ranges; speed <= " + ScriptNumber(o.verify.max_speed) +
          " rad/s, acceleration <= " + ScriptNumber(o.verify.max_accel) + " rad/s^2",
      "movej: a=" + ScriptNumber(m.a) + " v=" + ScriptNumber(m.v) + " t=" + ScriptNumber(m.t) +
          " r=" + ScriptNumber(m.r) +
          (r.blends ? " (" + std::to_string(r.blends) + " blended corners certified)" : "") +
          "; duration " + Fixed(r.duration, 3) + " s with sleeps" +
          (m.r > 0 ? " (blends shorten it)" : ""),
      "start the program with the arm at the start: the first movej goes there from wherever "
      "it is",
      "the TCP of the controller must match the model's TCP '" + scene.tcp_name() +
          "' for the blend radius to mean what was verified",
  };
}

bool SameMotion(const ScriptMotion& a, const ScriptMotion& b) {
  if (a.path.size() != b.path.size() || a.moves.size() != b.moves.size()) return false;
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    if (a.path[i] != b.path[i] || a.blend[i] != b.blend[i]) return false;
  }
  for (std::size_t i = 0; i < a.moves.size(); ++i) {
    const MoveParameters &x = a.moves[i], &y = b.moves[i];
    if (x.a != y.a || x.v != y.v || x.t != y.t || x.r != y.r) return false;
  }
  return a.sleep_s == b.sleep_s;
}

int RunExport(ExportOptions o) {
  if (!o.bare && !IsValidProgramName(o.name)) {
    throw InputError("--name '" + o.name +
                     "' must be [A-Za-z_][A-Za-z0-9_]* of at most 31 characters");
  }
  const auto scene = Scene::Load(o.scene, o.scene_flags.options());
  const Path path = LoadTrajectory(o.trajectory, *scene);
  if (!o.problem.empty()) {
    const Problem p = LoadProblem(o.problem);
    o.verify.start = p.start;
    o.verify.goal = p.goal;
  }
  UrProgram program = Program(path, o);
  const ScriptMotion motion = MotionOf(program, o.trajectory);
  const VerifyReport report = Verify(scene, motion.path, ProgramVerifyOptions(motion, o.verify));
  if (!report.verified) {
    for (const Violation& v : report.violations)
      std::cerr << "urplan export: " << v.message << "\n";
    std::cerr << "urplan export: not verified; nothing written to " << o.out << "\n";
    return kExitNo;
  }
  const std::string scene_sha = Sha256OfFile(o.scene);
  std::string text;
  if (!o.bare) {
    program.comments = Header(o, *scene, scene_sha, report);
    text = InsertStamp(WriteUrScript(program), "# the TCP of the controller");
  } else {
    text = WriteUrScript(program);
  }
  // What is written must be what was verified: read the text back and compare exactly.
  const ScriptMotion written = MotionOf(ParseUrScript(text, o.out), o.out);
  if (!SameMotion(written, motion)) {
    throw std::logic_error("the program text does not read back as the verified motion");
  }
  WriteFileAtomically(o.out, text);
  nlohmann::ordered_json doc = {{"written", o.out},
                                {"verified", true},
                                {"movej", motion.path.size()},
                                {"min_clearance", report.min_clearance},
                                {"blends_certified", report.blends},
                                {"duration_s", report.duration},
                                {"checks", report.checks},
                                {"scene_sha256", scene_sha}};
  if (!o.bare) doc["stamp"] = CheckStamp(text).stamp;
  PrintJson(doc);
  return kExitOk;
}

}  // namespace

void RegisterExport(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* app = root.add_subcommand(
      "export", "Verify a trajectory as the program will run it, then write it as URScript");
  app->add_option("trajectory", o->trajectory, "Trajectory JSON (from urplan plan)")->required();
  app->add_option("--scene", o->scene, "MJCF scene file")->required();
  app->add_option("--out", o->out, "URScript file to write")->required();
  o->scene_flags.Add(app);
  app->add_option("--problem", o->problem, "Problem JSON whose start and goal must match");
  VerifyOptions& v = o->verify;
  AddVerifyOptions(app, v, "blend radius [m] at intermediate waypoints (certified)");
  app->add_option("--sleep", o->sleep, "seconds to hold at the goal and back at the start")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app->add_flag("--one-way", o->one_way, "Start to goal only (no return to the start)");
  app->add_flag("--bare", o->bare,
                "The report's exact format: movej and sleep lines, no def, header or stamp");
  app->add_option("--name", o->name, "Program name (def NAME():)")->capture_default_str();
  app->footer(
      "Examples:\n"
      "  urplan export --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json \\\n"
      "      --out out/seed.script\n"
      "  urplan export --scene S.xml t.json --out p.script --r 0.02 --clearance 0.001");
  commands.push_back({app, [o] { return RunExport(*o); }});
}

}  // namespace urplan::cli
