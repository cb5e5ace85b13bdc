#include "cli/cli.h"

#include <iostream>
#include <type_traits>

#include "planners/registry.h"
#include "src/app/ik.h"
#include "src/core/joint_input.h"

namespace urplan::cli {

void SceneFlags::Add(CLI::App* app) {
  app->add_option("--joints", joints,
                  "The arm's six hinge joints, base to tip (default: auto-detect)")
      ->delimiter(',')
      ->expected(kArmJoints);
  tcp_option =
      app->add_option(
             "--tcp", tcp,
             "The tool centre point: a site, or a body with an optional offset in its "
             "frame, BODY:X,Y,Z in metres (URDF has no sites: --tcp wrist_3_link:0,0,0.15)")
          ->capture_default_str();
  app->add_option("--exclude", exclude,
                  "BODY:BODY: a body pair urplan does not check although MuJoCo collides it "
                  "(repeatable; for URDF, which cannot say <contact><exclude>: --exclude "
                  "base_link:shoulder_link); added to a problem's \"exclude\"");
}

SceneOverrides SceneFlags::overrides() const {
  SceneOverrides out;
  out.joints = joints;
  if (tcp_option && tcp_option->count() > 0) out.tcp = tcp;
  for (const std::string& pair : exclude) out.exclude.push_back(ParseBodyPair(pair, "--exclude"));
  return out;
}

SceneOptions SceneFlags::options(const std::optional<Problem>& problem) const {
  SceneOptions base;
  if (problem) base.exclude = problem->scene_options.exclude;
  return overrides().Apply(base);
}

void ConfigurationInput::Add(CLI::App* app) {
  auto* scene_opt = app->add_option("--scene", scene, "MJCF scene file");
  auto* q_opt = app->add_option("--q", q, "Six comma-separated joint values (radians; see --deg)");
  app->add_flag("--deg", degrees, "--q is in degrees");
  auto* problem_opt =
      app->add_option("--problem", problem, "Problem JSON: use its scene, start and goal");
  scene_opt->needs(q_opt);
  q_opt->needs(scene_opt);
  problem_opt->excludes(scene_opt)->excludes(q_opt);
  scene_flags.Add(app);
}

ConfigurationInput::Loaded ConfigurationInput::Load() const {
  Loaded out;
  if (!problem.empty()) {
    const ProblemScene loaded = LoadProblemScene(problem, scene_flags.overrides());
    const Problem& p = loaded.problem;
    out.scene = loaded.scene;
    out.configurations = {{"start", p.start}, {"goal", p.goal}};
    out.source = p.path;
    out.degrees = p.degrees;
  } else if (!scene.empty()) {
    // Parse --q before loading the scene so that a typo is reported without MuJoCo's work.
    const JointVector value = ParseJointList(q, degrees, "--q");
    out.scene = Scene::Load(scene, scene_flags.options());
    out.configurations = {{"q", value}};
    out.source = "--q";
    out.degrees = degrees;
  } else {
    throw InputError("give --scene S.xml --q Q, or --problem P.json");
  }
  return out;
}

nlohmann::ordered_json PoseJson(const Scene& scene, const std::string& site, const Pose& pose) {
  const Eigen::Vector4d quat = pose.quat();
  return {{"site", site},
          {"pos", {pose.pos[0], pose.pos[1], pose.pos[2]}},
          {"quat", {quat[0], quat[1], quat[2], quat[3]}},
          {"pose", ToPendant(WorldToBase(scene, pose))}};
}

namespace {

// Registers each described setting as a flag with its range.
class SettingFlags : public SettingsVisitor {
 public:
  explicit SettingFlags(CLI::App* app) : app_(app) {}
  void Real(const SettingInfo& i, double& v) override { Add(i, v); }
  void Integer(const SettingInfo& i, int& v) override { Add(i, v); }
  void Integer64(const SettingInfo& i, std::int64_t& v) override { Add(i, v); }

 private:
  template <typename T>
  void Add(const SettingInfo& i, T& v) {
    if (!i.flag) return;  // not on the command line (a flag of its own gives it)
    const bool integer = !std::is_floating_point_v<T>;
    CLI::Validator range(
        [i, integer](std::string& text) -> std::string {
          double x = 0;
          try {
            x = std::stod(text);
          } catch (const std::exception&) {
            return "not a number: " + text;
          }
          const std::string error = SettingValueError(i, x, integer);
          return error.empty() ? "" : "value " + text + " " + error;
        },
        "");
    app_->add_option(i.flag, v, i.help)->check(range)->capture_default_str();
  }
  CLI::App* app_;
};

}  // namespace

void AddPlannerSettingFlags(CLI::App* app, PlannerOptions& options) {
  SettingFlags flags(app);
  DescribeAllSettings(options, flags);
}

std::string PlannerHelp() {
  std::string out;
  for (const PlannerEntry& e : Planners()) {
    out += (out.empty() ? "" : "; ") + e.name + " (" + e.summary + ")";
  }
  return out;
}

void PrintJson(const nlohmann::ordered_json& doc) { std::cout << doc.dump(2) << std::endl; }

void AddVerifyOptions(CLI::App* app, VerifyOptions& v, const std::string& r_help) {
  app->add_option("--clearance", v.clearance, "Clearance [m] every configuration must keep")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app->add_option("--a", v.move.a, "movej acceleration [rad/s^2]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--v", v.move.v, "movej speed [rad/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--t", v.move.t, "movej duration [s] (0: from a and v)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--r", v.move.r, r_help)->check(CLI::Range(0.0, 2.0))->capture_default_str();
  app->add_option("--max-speed", v.max_speed, "Joint speed limit [rad/s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--max-accel", v.max_accel, "Joint acceleration limit [rad/s^2]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

}  // namespace urplan::cli
