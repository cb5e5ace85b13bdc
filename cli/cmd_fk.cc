// urplan fk: the world pose of the TCP (or another site) for a configuration.
#include "cli/cli.h"

namespace urplan::cli {
namespace {

struct FkOptions {
  ConfigurationInput input;
  std::string site;
};

int RunFk(const FkOptions& options) {
  const auto loaded = options.input.Load();
  const Scene& scene = *loaded.scene;
  // --site names another site; without it the TCP (a site, or a body and an offset).
  const int site = options.site.empty() ? -1 : scene.FindSite(options.site);
  const std::string site_name = site >= 0 ? options.site : scene.tcp().name;
  for (const auto& [name, q] : loaded.configurations) {
    scene.RequireWithinLimits(
        q, loaded.configurations.size() == 1 ? loaded.source : loaded.source + " " + name,
        loaded.degrees);
  }
  Kinematics kinematics(loaded.scene);
  nlohmann::ordered_json out;
  for (const auto& [name, q] : loaded.configurations) {
    const Pose p = site >= 0 ? kinematics.SitePose(q, site) : kinematics.TcpPose(q);
    nlohmann::ordered_json pose = PoseJson(scene, site_name, p);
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
      "fk",
      "Forward kinematics: the pose of the TCP or a site: {site, pos [m], quat [w,x,y,z]} in the "
      "world, pose [x,y,z,rx,ry,rz] in the arm's base frame as the pendant writes it");
  options->input.Add(app);
  app->add_option("--site", options->site, "A site to report instead of the TCP (--tcp)");
  app->footer(
      "Examples:\n"
      "  urplan fk --scene mjcf/ur5.xml --q 0,-90,90,0,0,0 --deg\n"
      "  urplan fk --scene mjcf/ur5.xml --q 0,0,0,0,0,0 --site flange\n"
      "  urplan fk --scene arm.urdf --q 0,-90,90,0,0,0 --deg --tcp wrist_3_link:0,0,0.15\n"
      "  urplan fk --problem mjcf/problems/seed.json     (start and goal)");
  commands.push_back({app, [options] { return RunFk(*options); }});
}

}  // namespace urplan::cli
