// urplan check: is a configuration (or a problem's start and goal) valid, how much clearance it
// has, and which geoms touch.
#include <iostream>

#include "cli/cli.h"
#include "src/app/check.h"

namespace urplan::cli {
namespace {

struct CheckOptions {
  ConfigurationInput input;
  double padding = 0.0;
};

nlohmann::ordered_json CheckOne(CollisionChecker& checker, Kinematics& kinematics,
                                const JointVector& q, const std::string& what, bool degrees,
                                bool* valid, bool* in_limits) {
  const Scene& scene = checker.scene();
  const ConfigurationCheck check = CheckConfiguration(checker, q);
  nlohmann::ordered_json out;
  out["q"] = JointsJson(q);
  *in_limits = check.within_limits;
  out["within_limits"] = *in_limits;
  if (!*in_limits) {
    nlohmann::ordered_json violations = nlohmann::ordered_json::array();
    for (const auto& v : check.violations) {
      const std::string message = what + ": " + scene.DescribeViolation(v, degrees);
      std::cerr << "urplan check: " << message << "\n";
      violations.push_back({{"joint", scene.joint_names()[v.joint]},
                            {"value", v.value},
                            {"lower", scene.lower()[v.joint]},
                            {"upper", scene.upper()[v.joint]}});
    }
    out["limit_violations"] = violations;
    if (!degrees && scene.LooksLikeDegrees(q)) {
      std::cerr << "urplan check: " << what
                << ": these look like degrees (as degrees they are within the limits): add --deg, "
                   "or \"degrees\": true in a problem file\n";
    }
  }
  *valid = check.valid;
  out["valid"] = *valid;
  out["clearance"] = check.clearance;
  nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
  for (const Contact& c : check.contacts) contacts.push_back(ContactJson(scene, c));
  out["contacts"] = contacts;
  if (scene.has_tcp()) out["tcp"] = PoseJson(scene, scene.tcp_name(), kinematics.TcpPose(q));
  return out;
}

int RunCheck(const CheckOptions& options) {
  const auto loaded = options.input.Load();
  CheckerOptions checker_options;
  checker_options.padding = options.padding;
  CollisionChecker checker(loaded.scene, checker_options);
  Kinematics kinematics(loaded.scene);
  bool all_valid = true, all_in_limits = true;
  nlohmann::ordered_json out;
  for (const auto& [name, q] : loaded.configurations) {
    bool valid = false, in_limits = false;
    nlohmann::ordered_json result =
        CheckOne(checker, kinematics, q,
                 loaded.configurations.size() == 1 ? loaded.source : loaded.source + " " + name,
                 loaded.degrees, &valid, &in_limits);
    all_valid = all_valid && valid;
    all_in_limits = all_in_limits && in_limits;
    if (loaded.configurations.size() == 1) {
      out = result;
    } else {
      out[name] = result;
    }
  }
  if (loaded.configurations.size() > 1) {
    out["valid"] = all_valid;
    out["scene"] = loaded.scene->path();
  }
  PrintJson(out);
  if (!all_in_limits) return kExitBadInput;
  return all_valid ? kExitOk : kExitNo;
}

}  // namespace

void RegisterCheck(CLI::App& root, Commands& commands) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* app = root.add_subcommand(
      "check",
      "Validity of a configuration: joint limits, contacts, clearance [m]; exit 0 valid, 1 not");
  options->input.Add(app);
  app->add_option("--padding", options->padding,
                  "Required distance between geoms for a configuration to count as valid [m]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->footer(
      "Examples:\n"
      "  urplan check --scene mjcf/scenes/seed_workspace.xml --q 0,-90,90,-90,-90,0 --deg\n"
      "  urplan check --problem mjcf/problems/seed.json     (start and goal)");
  commands.push_back({app, [options] { return RunCheck(*options); }});
}

}  // namespace urplan::cli
