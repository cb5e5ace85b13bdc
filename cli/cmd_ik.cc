// urplan ik: every joint configuration within the limits that puts the TCP (or a site) at a pose
// given as the pendant writes it, checked for collisions.
#include <iostream>

#include "cli/cli.h"
#include "src/app/ik.h"
#include "src/core/joint_input.h"

namespace urplan::cli {
namespace {

struct IkOptionsCli {
  std::string scene;
  std::string pose;
  std::string site;
  std::string frame = "base";
  std::string near;
  bool mm = false;
  bool degrees = false;
  bool numeric = false;
  double padding = 0.0;
  int restarts = 48;
  std::uint64_t seed = 1;
  int limit = 0;  // print at most this many solutions (0: all)
  SceneFlags scene_flags;
};

std::string SingularText(const std::vector<std::string>& singular) {
  std::string out;
  for (const std::string& s : singular) {
    out += (out.empty() ? "" : ", ") + s;
  }
  return out;
}

int RunIk(const IkOptionsCli& o) {
  // The text first: a typo is reported before MuJoCo's work.
  PoseTarget target;
  target.pose = ParsePendantPose(o.pose, o.mm, "--pose");
  target.frame = ParsePoseFrame(o.frame, "--frame");
  target.site = o.site;
  IkOptions ik;
  if (!o.near.empty()) ik.near = ParseJointList(o.near, o.degrees, "--near");
  ik.restarts = o.restarts;
  ik.seed = o.seed;
  ik.force_numeric = o.numeric;
  const std::shared_ptr<const Scene> scene = Scene::Load(o.scene, o.scene_flags.options());
  CheckerOptions checker_options;
  checker_options.padding = o.padding;
  CollisionChecker checker(scene, checker_options);
  const IkReport report = SolvePose(scene, target, checker, ik);
  nlohmann::ordered_json out = ToJson(*scene, target, report);
  if (o.degrees) {
    for (std::size_t i = 0; i < report.candidates.size(); ++i) {
      nlohmann::ordered_json deg = nlohmann::ordered_json::array();
      for (int k = 0; k < kArmJoints; ++k) deg.push_back(RadToDeg(report.candidates[i].q[k]));
      out["solutions"][i]["q_deg"] = deg;
    }
  }
  const int valid = report.valid_count();
  std::string message;
  if (report.candidates.empty()) {
    message = "no solution: " + report.outcome.message;
  } else if (valid == 0) {
    message = "reachable only in collision: all " + std::to_string(report.candidates.size()) +
              " solutions within the limits collide";
  }
  if (!report.outcome.singular.empty()) {
    std::cerr << "urplan ik: the pose is at a " << SingularText(report.outcome.singular)
              << " singularity"
              << (std::find(report.outcome.singular.begin(), report.outcome.singular.end(),
                            "wrist") != report.outcome.singular.end()
                      ? " (joint 6 turns about the same axis as joints 2-4: one of infinitely "
                        "many solutions per branch is given, joint 6 at --near's value)"
                      : "")
              << "\n";
  }
  if (!message.empty()) {
    out["message"] = message;
    std::cerr << "urplan ik: " << message << "\n";
  }
  // --limit: the first N solutions (nearest first, as the report orders them) and the count.
  if (o.limit > 0 && out.contains("solutions") && out["solutions"].is_array() &&
      out["solutions"].size() > static_cast<std::size_t>(o.limit)) {
    out["solutions_total"] = out["solutions"].size();
    out["solutions"].erase(out["solutions"].begin() + o.limit, out["solutions"].end());
    std::cerr << "urplan ik: " << o.limit << " of " << out["solutions_total"].get<std::size_t>()
              << " solutions printed (--limit)\n";
  }
  PrintJson(out);
  return valid > 0 ? kExitOk : kExitNo;
}

}  // namespace

void RegisterIk(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<IkOptionsCli>();
  CLI::App* app = root.add_subcommand(
      "ik",
      "Inverse kinematics: every configuration within the limits that puts the TCP at a pose "
      "p[x,y,z,rx,ry,rz]; exit 0 when one is collision-free, 1 when none is");
  app->add_option("--scene", o->scene, "MJCF or URDF scene file")->required();
  app->add_option("--pose", o->pose,
                  "The pose as the pendant writes it: p[x,y,z,rx,ry,rz] (metres, rotation vector "
                  "in radians) or the six numbers, in the arm's base frame (see --frame)")
      ->required();
  app->add_option("--site", o->site,
                  "The frame to place: a site (tcp, flange, ...) or BODY:X,Y,Z (default: --tcp)");
  app->add_option("--frame", o->frame,
                  "The frame the pose is in: base (the arm's base, as the pendant) or world")
      ->capture_default_str();
  app->add_flag("--mm", o->mm, "x, y, z are millimetres (as the pendant shows them)");
  app->add_option("--near", o->near,
                  "Order the solutions by distance from this configuration (default: zeros)");
  app->add_flag("--deg", o->degrees, "--near is in degrees; solutions also get q_deg");
  app->add_option("--padding", o->padding,
                  "Required distance between geoms for a solution to count as valid [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_flag("--numeric", o->numeric,
                "Use the numeric solver even for an arm with the UR structure");
  app->add_option("--restarts", o->restarts, "Numeric solver: random starts")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app->add_option("--limit", o->limit, "Print at most N solutions, nearest first (0: all)")
      ->check(CLI::Range(0, 1000000));
  app->add_option("--seed", o->seed, "Numeric solver: the starts' random seed")
      ->capture_default_str();
  o->scene_flags.Add(app);
  app->footer(
      "Examples:\n"
      "  urplan ik --scene mjcf/ur5.xml --pose 'p[0.4,0.2,0.3,0,3.1416,0]'\n"
      "  urplan ik --scene mjcf/ur5.xml --pose '400,200,300,0,3.1416,0' --mm --site flange\n"
      "  urplan ik --scene mjcf/scenes/seed_workspace.xml --pose 'p[...]' --near 0,-90,90,0,0,0 "
      "--deg");
  commands.push_back({app, [o] { return RunIk(*o); }});
}

}  // namespace urplan::cli
