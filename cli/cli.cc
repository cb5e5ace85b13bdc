#include "cli/cli.h"

#include <cstdio>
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

// Registers each described setting as a flag with its range; the value goes to the flag's own
// storage until ApplyTo.
template <typename Flag>
class SettingFlags : public SettingsVisitor {
 public:
  SettingFlags(CLI::App* app, std::vector<std::unique_ptr<Flag>>& flags)
      : app_(app), flags_(flags) {}
  void Real(const SettingInfo& i, double& v) override { Add(i, v, false); }
  void Integer(const SettingInfo& i, int& v) override { Add(i, v, true); }
  void Integer64(const SettingInfo& i, std::int64_t& v) override {
    Add(i, static_cast<double>(v), true);
  }

 private:
  void Add(const SettingInfo& i, double default_value, bool integer) {
    if (!i.flag) return;  // not on the command line (a flag of its own gives it)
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
    auto flag = std::make_unique<Flag>();
    flag->key = i.key;
    flag->flag = i.flag;
    flag->value = default_value;
    flag->option = app_->add_option(i.flag, flag->value, i.help)->check(range);
    // A setting several planners share has a default for each: its help gives them.
    const std::string key = i.key;
    if (integer) {
      // An integer setting reads as one in --help: INT, and its default in digits (1000000,
      // not 1e+06).
      flag->option->type_name("INT");
      char digits[32];
      std::snprintf(digits, sizeof digits, "%.0f", default_value);
      flag->option->default_str(digits);
    } else if (key != "step" && key != "goal_bias") {
      flag->option->capture_default_str();
    }
    flags_.push_back(std::move(flag));
  }
  CLI::App* app_;
  std::vector<std::unique_ptr<Flag>>& flags_;
};

}  // namespace

void PlannerSettingFlags::Add(CLI::App* app) {
  PlannerOptions defaults;
  SettingFlags<Flag> visitor(app, flags_);
  DescribeAllSettings(defaults, visitor);
}

void PlannerSettingFlags::ApplyTo(const std::string& planner, PlannerOptions& options) const {
  for (const auto& f : flags_) {
    if (f->option->count() == 0) continue;
    try {
      SetPlannerSetting(planner, options, f->key, f->value);
    } catch (const InputError& e) {
      throw InputError(f->flag + ": " + e.what());
    }
  }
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
