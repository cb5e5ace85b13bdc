// urplan scene: edit a scene's obstacles (capsules, the report's N x 7 matrix), the robot's
// mount and the obstacles' safety margin, as MJCF text (src/scene_edit.h).
#include <iostream>

#include "src/atomic_file.h"
#include "src/joint_input.h"
#include "src/scene_edit.h"
#include "tools/cli.h"

namespace urplan::cli {
namespace {

nlohmann::ordered_json Vec(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

nlohmann::ordered_json ObstaclesJson(const std::vector<Capsule>& obstacles) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Capsule& c : obstacles) {
    out.push_back(
        {{"name", c.name}, {"from", Vec(c.from)}, {"to", Vec(c.to)}, {"radius", c.radius}});
  }
  return out;
}

// What every edit shares: where the result goes.
struct EditTarget {
  std::string scene, out;
  bool dry_run = false;
  void Add(CLI::App* app) {
    app->add_option("scene", scene, "MJCF scene file")->required();
    app->add_option("--out", out, "Write the result here (the input stays as it is)");
    app->add_flag("--dry-run", dry_run, "Print the result; write nothing");
  }
  // Compiles the edited text and writes it (or prints it).
  int Finish(const SceneFile& file, const std::string& what) const {
    const std::string target = out.empty() ? scene : out;
    const std::string text = file.Result(target);
    if (dry_run) {
      std::cout << text;
      return kExitOk;
    }
    WriteFileAtomically(target, text);
    const SceneFile written(target);
    PrintJson({{"written", target}, {"edit", what}, {"obstacles", written.obstacles().size()}});
    return kExitOk;
  }
};

Eigen::Vector3d Point(const std::string& text, const std::string& what) {
  return ParsePoint(text, what);
}

void RegisterNew(CLI::App& scene, Commands& commands) {
  struct Options {
    std::string robot, obstacles, xyz = "0,0,0", out;
    double yaw_deg = 0;
    bool dry_run = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = scene.add_subcommand("new", "A new scene: the robot on a mount, and obstacles");
  app->add_option("--robot", o->robot, "The robot's MJCF (e.g. mjcf/ur5.xml)")->required();
  app->add_option("--obstacles", o->obstacles, "Obstacles: N x 7 CSV or JSON");
  app->add_option("--yaw-deg", o->yaw_deg, "Mount yaw about z [deg]")->capture_default_str();
  app->add_option("--xyz", o->xyz, "Mount position X,Y,Z [m]")->capture_default_str();
  app->add_option("--out", o->out, "The scene file to write")->required();
  app->add_flag("--dry-run", o->dry_run, "Print the scene; write nothing");
  commands.push_back(
      {app, [o] {
         const std::vector<Capsule> obstacles =
             o->obstacles.empty() ? std::vector<Capsule>{} : ReadObstacles(o->obstacles);
         const std::string text =
             NewScene(o->robot, o->out, obstacles, DegToRad(o->yaw_deg), Point(o->xyz, "--xyz"));
         if (o->dry_run) {
           std::cout << text;
           return kExitOk;
         }
         WriteFileAtomically(o->out, text);
         PrintJson({{"written", o->out}, {"obstacles", obstacles.size()}});
         return kExitOk;
       }});
}

void RegisterList(CLI::App& scene, Commands& commands) {
  struct Options {
    std::string scene;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app =
      scene.add_subcommand("list", "The obstacles (name, from, to, radius) and the mount");
  app->add_option("scene", o->scene, "MJCF scene file")->required();
  app->add_flag("--json", o->json, "Print JSON");
  commands.push_back(
      {app, [o] {
         const SceneFile file(o->scene);
         if (o->json) {
           nlohmann::ordered_json doc = {{"scene", o->scene},
                                         {"obstacles", ObstaclesJson(file.obstacles())}};
           if (file.mount()) {
             const Mount& m = *file.mount();
             doc["mount"] = {{"body", m.body},
                             {"pos", Vec(m.pos)},
                             {"quat", {m.quat[0], m.quat[1], m.quat[2], m.quat[3]}},
                             {"yaw_deg", RadToDeg(m.yaw)},
                             {"editable", m.in_file}};
           }
           if (file.inflation()) doc["inflation"] = *file.inflation();
           PrintJson(doc);
           return kExitOk;
         }
         if (file.mount()) {
           const Mount& m = *file.mount();
           std::printf("mount %s: pos %.6g %.6g %.6g, yaw %.6g deg\n", m.body.c_str(), m.pos[0],
                       m.pos[1], m.pos[2], RadToDeg(m.yaw));
         }
         if (file.inflation()) std::printf("inflated by %.6g m\n", *file.inflation());
         std::printf("%zu obstacles [x1 y1 z1 x2 y2 z2 r]:\n", file.obstacles().size());
         for (const Capsule& c : file.obstacles()) {
           std::printf("  %-16s %9.4f %9.4f %9.4f  %9.4f %9.4f %9.4f  %.4f\n",
                       c.name.empty() ? "(unnamed)" : c.name.c_str(), c.from[0], c.from[1],
                       c.from[2], c.to[0], c.to[1], c.to[2], c.radius);
         }
         return kExitOk;
       }});
}

void RegisterEdits(CLI::App& scene, Commands& commands) {
  {
    struct Options : EditTarget {
      std::string from, to, name;
      double radius = 0;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand("add-capsule", "Add a capsule obstacle");
    o->Add(app);
    app->add_option("--from", o->from, "End point X,Y,Z [m]")->required();
    app->add_option("--to", o->to, "End point X,Y,Z [m]")->required();
    app->add_option("--radius", o->radius, "Radius [m]")->required();
    app->add_option("--name", o->name, "Geom name (default obs_N)");
    commands.push_back(
        {app, [o] {
           SceneFile file(o->scene);
           file.AddCapsule({o->name, Point(o->from, "--from"), Point(o->to, "--to"), o->radius});
           return o->Finish(file, "add-capsule");
         }});
  }
  {
    struct Options : EditTarget {
      std::string name;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand("remove", "Remove an obstacle by name");
    o->Add(app);
    app->add_option("name", o->name, "Obstacle name")->required();
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          file.Remove(o->name);
                          return o->Finish(file, "remove");
                        }});
  }
  {
    struct Options : EditTarget {
      std::string name, from, to;
      std::optional<double> radius;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand("move", "Move (and resize) an obstacle");
    o->Add(app);
    app->add_option("name", o->name, "Obstacle name")->required();
    app->add_option("--from", o->from, "End point X,Y,Z [m]")->required();
    app->add_option("--to", o->to, "End point X,Y,Z [m]")->required();
    app->add_option("--radius", o->radius, "New radius [m] (default: as it is)");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          file.Move(o->name, Point(o->from, "--from"), Point(o->to, "--to"),
                                    o->radius);
                          return o->Finish(file, "move");
                        }});
  }
  {
    struct Options : EditTarget {
      std::string obstacles;
      bool replace = false;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand("import", "Add obstacles from an N x 7 CSV or JSON");
    o->Add(app);
    app->add_option("obstacles", o->obstacles, "CSV or JSON file")->required();
    app->add_flag("--replace", o->replace, "Remove the scene's obstacles first");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          file.Import(ReadObstacles(o->obstacles), o->replace);
                          return o->Finish(file, "import");
                        }});
  }
  {
    struct Options : EditTarget {
      double yaw_deg = 0;
      std::string xyz;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app =
        scene.add_subcommand("mount", "Set the robot's mount pose (yaw about z, position)");
    o->Add(app);
    app->add_option("--yaw-deg", o->yaw_deg, "Yaw [deg]")->required();
    app->add_option("--xyz", o->xyz, "Position X,Y,Z [m] (default: as it is)");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          std::optional<Eigen::Vector3d> pos;
                          if (!o->xyz.empty()) pos = Point(o->xyz, "--xyz");
                          file.SetMount(DegToRad(o->yaw_deg), pos);
                          return o->Finish(file, "mount");
                        }});
  }
  {
    struct Options : EditTarget {
      double margin = 0;
      bool again = false;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand(
        "inflate", "Grow every obstacle's radius by a safety margin (recorded in the file)");
    o->Add(app);
    app->add_option("--margin", o->margin, "Margin [m]")->required();
    app->add_flag("--again", o->again, "Inflate a scene that is already inflated (adds up)");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          file.Inflate(o->margin, o->again);
                          return o->Finish(file, "inflate");
                        }});
  }
  {
    struct Options {
      std::string scene, format = "csv", out;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app =
        scene.add_subcommand("export", "The obstacles as an N x 7 matrix (CSV or JSON)");
    app->add_option("scene", o->scene, "MJCF scene file")->required();
    app->add_option("--format", o->format, "csv or json")
        ->check(CLI::IsMember({"csv", "json"}))
        ->capture_default_str();
    app->add_option("--out", o->out, "Write here instead of stdout");
    commands.push_back(
        {app, [o] {
           const SceneFile file(o->scene);
           const std::string text =
               o->format == "csv"
                   ? ObstaclesCsv(file.obstacles())
                   : nlohmann::ordered_json{{"obstacles", ObstaclesJson(file.obstacles())}}.dump(
                         2) +
                         "\n";
           if (o->out.empty()) {
             std::cout << text;
           } else {
             WriteFileAtomically(o->out, text);
           }
           return kExitOk;
         }});
  }
}

}  // namespace

void RegisterScene(CLI::App& root, Commands& commands) {
  CLI::App* scene = root.add_subcommand(
      "scene", "Edit a scene's obstacles, mount and safety margin (MJCF, compiled before writing)");
  scene->require_subcommand(1);
  scene->footer(
      "Examples:\n"
      "  urplan scene new --robot mjcf/ur5.xml --obstacles obs.csv --yaw-deg 22.5 --out lab.xml\n"
      "  urplan scene list lab.xml --json\n"
      "  urplan scene add-capsule lab.xml --from 0.4,0,0 --to 0.4,0,0.5 --radius 0.05 --name post\n"
      "  urplan scene move lab.xml post --from 0.5,0.1,0 --to 0.5,0.1,0.5\n"
      "  urplan scene inflate lab.xml --margin 0.02\n"
      "  urplan scene export lab.xml --format json");
  RegisterNew(*scene, commands);
  RegisterList(*scene, commands);
  RegisterEdits(*scene, commands);
}

}  // namespace urplan::cli
