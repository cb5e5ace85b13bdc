// urplan fk: the world pose of the TCP (or another site) for a configuration.
#include "tools/cli.h"

namespace urplan::cli {
namespace {

struct FkOptions {
  ConfigurationInput input;
  std::string site;
};

int RunFk(const FkOptions& options) {
  const auto loaded = options.input.Load();
  const Scene& scene = *loaded.scene;
  const int site = options.site.empty() ? scene.tcp_site() : scene.FindSite(options.site);
  const std::string site_name = mj_id2name(scene.model(), mjOBJ_SITE, site);
  for (const auto& [name, q] : loaded.configurations) {
    RequireWithinLimits(
        scene, q, loaded.configurations.size() == 1 ? loaded.source : loaded.source + " " + name,
        loaded.degrees);
  }
  Kinematics kinematics(loaded.scene);
  nlohmann::ordered_json out;
  for (const auto& [name, q] : loaded.configurations) {
    nlohmann::ordered_json pose = PoseJson(site_name, kinematics.SitePose(q, site));
    if (loaded.configurations.size() == 1) {
      out = pose;
    } else {
      out[name] = pose;
    }
  }
  PrintJson(out);
  return kExitOk;
}

}  // namespace

void RegisterFk(CLI::App& root, Commands& commands) {
  auto options = std::make_shared<FkOptions>();
  CLI::App* app = root.add_subcommand(
      "fk", "Forward kinematics: the world pose {site, pos [m], quat [w,x,y,z]} of a site");
  options->input.Add(app);
  app->add_option("--site", options->site, "Site to report (default: the TCP site)");
  app->footer(
      "Examples:\n"
      "  urplan fk --scene mjcf/ur5.xml --q 0,-90,90,0,0,0 --deg\n"
      "  urplan fk --scene mjcf/ur5.xml --q 0,0,0,0,0,0 --site flange\n"
      "  urplan fk --problem mjcf/problems/seed.json     (start and goal)");
  commands.push_back({app, [options] { return RunFk(*options); }});
}

}  // namespace urplan::cli
