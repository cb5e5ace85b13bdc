// urplan scene: edit a scene's obstacles (capsules, the report's N x 7 matrix, and boxes,
// cylinders, spheres), the robot's mount and the obstacles' safety margin, as MJCF text
// (src/edit/scene_edit.h).
#include <algorithm>
#include <iostream>

#include "cli/cli.h"
#include "src/app/moveit.h"
#include "src/core/joint_input.h"
#include "src/edit/new_scene.h"
#include "src/edit/obstacle_io.h"
#include "src/edit/scene_edit.h"
#include "src/platform/atomic_file.h"

namespace urplan::cli {
namespace {

nlohmann::ordered_json Vec(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

// Each obstacle with its type's fields (ReadObstacles reads them back); a capsule keeps the
// fields it had before obstacles had types, so that readers of those still read capsules.
nlohmann::ordered_json ObstaclesJson(const std::vector<Obstacle>& obstacles) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const Obstacle& c : obstacles) {
    nlohmann::ordered_json o = {{"name", c.name}, {"type", TypeName(c.type)}};
    switch (c.type) {
      case ObstacleType::kCapsule:
      case ObstacleType::kCylinder:
        o["from"] = Vec(c.from);
        o["to"] = Vec(c.to);
        o["radius"] = c.radius;
        break;
      case ObstacleType::kSphere:
        o["pos"] = Vec(c.pos);
        o["radius"] = c.radius;
        break;
      case ObstacleType::kBox:
        o["pos"] = Vec(c.pos);
        o["size"] = Vec(c.size);
        o["quat"] = {c.quat[0], c.quat[1], c.quat[2], c.quat[3]};
        break;
    }
    out.push_back(o);
  }
  return out;
}

// One line of `scene list`'s table.
void PrintObstacle(const Obstacle& c) {
  std::printf("  %-16s %-8s", c.name.empty() ? "(unnamed)" : c.name.c_str(), TypeName(c.type));
  if (c.type == ObstacleType::kCapsule || c.type == ObstacleType::kCylinder) {
    std::printf(" %9.4f %9.4f %9.4f  %9.4f %9.4f %9.4f  r %.4f\n", c.from[0], c.from[1], c.from[2],
                c.to[0], c.to[1], c.to[2], c.radius);
  } else if (c.type == ObstacleType::kSphere) {
    std::printf(" %9.4f %9.4f %9.4f  r %.4f\n", c.pos[0], c.pos[1], c.pos[2], c.radius);
  } else {
    const Eigen::Vector3d e = EulerFromQuat(c.quat);
    std::printf(" %9.4f %9.4f %9.4f  half %.4f %.4f %.4f  euler %.4g %.4g %.4g deg\n", c.pos[0],
                c.pos[1], c.pos[2], c.size[0], c.size[1], c.size[2], RadToDeg(e[0]), RadToDeg(e[1]),
                RadToDeg(e[2]));
  }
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

// Degrees on the command line, radians inside (as DegToRad rounds them everywhere).
Eigen::Vector3d Euler(const std::string& text, const std::string& what) {
  const Eigen::Vector3d deg = ParsePoint(text, what);
  return {DegToRad(deg[0]), DegToRad(deg[1]), DegToRad(deg[2])};
}

void RegisterImportMoveIt(CLI::App& scene, Commands& commands) {
  struct Options {
    std::string yaml, robot, out;
    UrdfImportOptions urdf;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = scene.add_subcommand(
      "import-moveit",
      "A scene from a MoveIt planning scene (YAML or .scene text) and the robot (URDF or MJCF)");
  app->add_option("scene", o->yaml,
                  "moveit_msgs/PlanningScene as YAML, or MoveIt's .scene text (by the extension)")
      ->required();
  app->add_option("--robot", o->robot, "The robot: URDF (with --srdf) or MJCF")->required();
  app->add_option("--srdf", o->urdf.srdf, "The URDF robot's SRDF (as scene new)");
  app->add_option("--package-path", o->urdf.package_paths,
                  "Folders of ROS packages (as scene new)");
  app->add_flag("--hulls{false}", o->urdf.decompose,
                "Collide each URDF collision mesh as its convex hull (as scene new)");
  app->add_option("--out", o->out, "The scene file to write")->required();
  app->footer(
      "Example:\n"
      "  urplan scene import-moveit tests/data/moveit/ur5_cell_scene.yaml --robot mjcf/ur5.xml "
      "--out cell.xml");
  commands.push_back({app, [o] {
                        std::vector<std::string> notes;
                        const std::string text =
                            ImportMoveItScene(o->yaml, o->robot, o->out, o->urdf, &notes);
                        for (const std::string& note : notes) {
                          std::cerr << "urplan scene import-moveit: " << note << "\n";
                        }
                        WriteFileAtomically(o->out, text);
                        PrintJson({{"written", o->out}, {"notes", notes}});
                        return kExitOk;
                      }});
}

void RegisterNew(CLI::App& scene, Commands& commands) {
  struct Options {
    std::string robot, obstacles, xyz = "0,0,0", out;
    double yaw_deg = 0;
    bool dry_run = false;
    UrdfImportOptions urdf;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = scene.add_subcommand("new", "A new scene: the robot on a mount, and obstacles");
  app->add_option("--robot", o->robot, "The robot's MJCF (e.g. mjcf/ur5.xml) or URDF")->required();
  app->add_option("--srdf", o->urdf.srdf,
                  "The URDF robot's SRDF: disable_collisions as excludes, checked as MoveIt "
                  "checks (filterparent off)");
  app->add_option("--package-path", o->urdf.package_paths,
                  "A folder holding ROS packages, for package:// paths (repeatable; then "
                  "ROS_PACKAGE_PATH, then the URDF's folder and those above it)");
  app->add_flag("--visual", o->urdf.visual,
                "Also the URDF's visual meshes MuJoCo can read (contype 0, group 1)");
  app->add_flag("--hulls{false}", o->urdf.decompose,
                "Collide each URDF collision mesh as MuJoCo's convex hull of it (by default one "
                "far from convex is collided as convex pieces: urplan model decompose)");
  app->add_option("--obstacles", o->obstacles, "Obstacles: N x 7 CSV or JSON");
  app->add_option("--yaw-deg", o->yaw_deg, "Mount yaw about z [deg]")->capture_default_str();
  app->add_option("--xyz", o->xyz, "Mount position X,Y,Z [m]")->capture_default_str();
  app->add_option("--out", o->out, "The scene file to write")->required();
  app->add_flag("--dry-run", o->dry_run, "Print the scene; write nothing");
  commands.push_back(
      {app, [o] {
         const std::vector<Obstacle> obstacles =
             o->obstacles.empty() ? std::vector<Obstacle>{} : ReadObstacles(o->obstacles);
         std::vector<std::string> notes;
         const std::string text = NewScene(o->robot, o->out, obstacles, DegToRad(o->yaw_deg),
                                           Point(o->xyz, "--xyz"), o->urdf, &notes);
         for (const std::string& note : notes) std::cerr << "urplan scene new: " << note << "\n";
         if (o->dry_run) {
           std::cout << text;
           return kExitOk;
         }
         WriteFileAtomically(o->out, text);
         PrintJson({{"written", o->out}, {"obstacles", obstacles.size()}, {"notes", notes}});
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
      scene.add_subcommand("list", "The obstacles (name, type, geometry) and the mount");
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
         // Capsules and cylinders: from, to, r; spheres: centre, r; boxes: centre, half
         // extents, orientation (MJCF's euler, sequence xyz).
         std::printf(
             "%zu obstacles (capsule, cylinder: from, to, r; sphere: centre, r; box: "
             "centre, half extents, euler xyz):\n",
             file.obstacles().size());
         for (const Obstacle& c : file.obstacles()) PrintObstacle(c);
         return kExitOk;
       }});
}

// add-capsule and add-cylinder: an obstacle between two points with a radius.
void RegisterAddBetween(CLI::App& scene, Commands& commands, ObstacleType type,
                        const std::string& command, const std::string& help,
                        const std::string& from_help, const std::string& to_help,
                        const std::string& example) {
  struct Options : EditTarget {
    std::string from, to, name;
    double radius = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = scene.add_subcommand(command, help);
  o->Add(app);
  app->add_option("--from", o->from, from_help)->required();
  app->add_option("--to", o->to, to_help)->required();
  app->add_option("--radius", o->radius, "Radius [m]")->required();
  app->add_option("--name", o->name, "Geom name (default obs_N)");
  app->footer("Example:\n  " + example);
  commands.push_back(
      {app, [o, type, command] {
         SceneFile file(o->scene);
         Obstacle c{o->name, Point(o->from, "--from"), Point(o->to, "--to"), o->radius};
         c.type = type;
         file.Add(c);
         return o->Finish(file, command);
       }});
}

void RegisterEdits(CLI::App& scene, Commands& commands) {
  RegisterAddBetween(scene, commands, ObstacleType::kCapsule, "add-capsule",
                     "Add a capsule obstacle", "End point X,Y,Z [m]", "End point X,Y,Z [m]",
                     "urplan scene add-capsule lab.xml --from 0.4,0,0 --to 0.4,0,0.5 --radius "
                     "0.05 --name post");
  RegisterAddBetween(scene, commands, ObstacleType::kCylinder, "add-cylinder",
                     "Add a cylinder obstacle (flat ends)", "Centre of one end X,Y,Z [m]",
                     "Centre of the other end X,Y,Z [m]",
                     "urplan scene add-cylinder lab.xml --from 0.4,0,0 --to 0.4,0,0.5 --radius "
                     "0.05 --name drum");
  {
    struct Options : EditTarget {
      std::string pos, name;
      double radius = 0;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand("add-sphere", "Add a sphere obstacle");
    o->Add(app);
    app->add_option("--pos", o->pos, "Centre X,Y,Z [m]")->required();
    app->add_option("--radius", o->radius, "Radius [m]")->required();
    app->add_option("--name", o->name, "Geom name (default obs_N)");
    app->footer(
        "Example:\n  urplan scene add-sphere lab.xml --pos 0.5,0.2,0.3 --radius 0.08 "
        "--name ball");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          Obstacle c;
                          c.name = o->name;
                          c.type = ObstacleType::kSphere;
                          c.pos = Point(o->pos, "--pos");
                          c.radius = o->radius;
                          file.Add(c);
                          return o->Finish(file, "add-sphere");
                        }});
  }
  {
    struct Options : EditTarget {
      std::string pos, size, euler = "0,0,0", name;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand("add-box", "Add a box obstacle");
    o->Add(app);
    app->add_option("--pos", o->pos, "Centre X,Y,Z [m]")->required();
    app->add_option("--size", o->size, "Half extents HX,HY,HZ [m] (MJCF's box size)")->required();
    app->add_option("--euler", o->euler,
                    "Orientation RX,RY,RZ [deg]: about x, then the new y, then the new z (MJCF's "
                    "default eulerseq xyz); written as quat")
        ->capture_default_str();
    app->add_option("--name", o->name, "Geom name (default obs_N)");
    app->footer(
        "Example:\n  urplan scene add-box lab.xml --pos 0.5,0,0.2 --size 0.1,0.2,0.05 "
        "--euler 0,0,30 --name crate");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          Obstacle c;
                          c.name = o->name;
                          c.type = ObstacleType::kBox;
                          c.pos = Point(o->pos, "--pos");
                          c.size = Point(o->size, "--size");
                          c.quat = QuatFromEuler(Euler(o->euler, "--euler"));
                          file.Add(c);
                          return o->Finish(file, "add-box");
                        }});
  }
  {
    struct Options : EditTarget {
      std::string name;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand(
        "remove", "Remove an obstacle (capsule, box, cylinder, sphere) by name");
    o->Add(app);
    app->add_option("name", o->name, "Obstacle name")->required();
    app->footer("Example:\n  urplan scene remove lab.xml crate --dry-run");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          file.Remove(o->name);
                          return o->Finish(file, "remove");
                        }});
  }
  {
    struct Options : EditTarget {
      std::string name, from, to, pos, size, euler;
      std::optional<double> radius;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand(
        "move", "Move (and resize) an obstacle: what is not given stays as it is");
    o->Add(app);
    app->add_option("name", o->name, "Obstacle name")->required();
    app->add_option("--from", o->from, "Capsule, cylinder: end point X,Y,Z [m] (with --to)");
    app->add_option("--to", o->to, "Capsule, cylinder: end point X,Y,Z [m] (with --from)");
    app->add_option("--radius", o->radius, "Capsule, cylinder, sphere: new radius [m]");
    app->add_option("--pos", o->pos, "Box, sphere: centre X,Y,Z [m]");
    app->add_option("--size", o->size, "Box: half extents HX,HY,HZ [m]");
    app->add_option("--euler", o->euler, "Box: orientation RX,RY,RZ [deg] (eulerseq xyz)");
    app->footer(
        "Examples:\n"
        "  urplan scene move lab.xml post --from 0.5,0.1,0 --to 0.5,0.1,0.5 --radius 0.06\n"
        "  urplan scene move lab.xml crate --pos 0.6,0,0.2 --euler 0,0,45\n"
        "  urplan scene move lab.xml ball --pos 0.5,0.3,0.3");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          ObstacleChange change;
                          if (!o->from.empty()) change.from = Point(o->from, "--from");
                          if (!o->to.empty()) change.to = Point(o->to, "--to");
                          if (!o->pos.empty()) change.pos = Point(o->pos, "--pos");
                          if (!o->size.empty()) change.size = Point(o->size, "--size");
                          if (!o->euler.empty()) {
                            change.euler = Euler(o->euler, "--euler");
                          }
                          change.radius = o->radius;
                          file.Move(o->name, change);
                          return o->Finish(file, "move");
                        }});
  }
  {
    struct Options : EditTarget {
      std::string obstacles;
      bool replace = false;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand(
        "import", "Add obstacles from an N x 7 CSV (capsules) or JSON (any type)");
    o->Add(app);
    app->footer(
        "JSON objects: {\"name\", \"type\": \"capsule\" (the default) | \"cylinder\", \"from\", "
        "\"to\",\n"
        "\"radius\"}, {\"type\": \"sphere\", \"pos\", \"radius\"}, {\"type\": \"box\", \"pos\", "
        "\"size\"\n"
        "(half extents), \"quat\" (w x y z) or \"euler_deg\"}: what export --format json writes.\n"
        "Example:\n  urplan scene import lab.xml more.json --replace");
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
        "inflate",
        "Grow every obstacle by a safety margin (recorded in the file): capsule and sphere radii, "
        "cylinder radius and half-length, box half extents");
    o->Add(app);
    app->add_option("--margin", o->margin, "Margin [m]")->required();
    app->add_flag("--again", o->again, "Inflate a scene that is already inflated (adds up)");
    app->footer("Example:\n  urplan scene inflate lab.xml --margin 0.02");
    commands.push_back({app, [o] {
                          SceneFile file(o->scene);
                          file.Inflate(o->margin, o->again);
                          return o->Finish(file, "inflate");
                        }});
  }
  {
    struct Options {
      std::string scene, format = "csv", out;
      bool no_names = false, capsules_only = false;
    };
    auto o = std::make_shared<Options>();
    CLI::App* app = scene.add_subcommand(
        "export", "The obstacles: the capsules as an N x 7 matrix (CSV), or all of them (JSON)");
    app->add_option("scene", o->scene, "MJCF scene file")->required();
    app->add_option("--format", o->format, "csv or json")
        ->check(CLI::IsMember({"csv", "json"}))
        ->capture_default_str();
    app->add_option("--out", o->out, "Write here instead of stdout");
    app->add_flag("--no-names", o->no_names,
                  "CSV: the bare N x 7 matrix, no header or name column (MATLAB's readmatrix)");
    app->add_flag("--capsules-only", o->capsules_only,
                  "CSV: leave out the boxes, cylinders and spheres (named on stderr) instead of "
                  "refusing the scene");
    app->footer(
        "The CSV holds capsules only: a scene with other obstacles is refused (exit 2) unless\n"
        "--capsules-only is given. Examples:\n"
        "  urplan scene export lab.xml --format csv --no-names --out obs.csv\n"
        "  urplan scene export lab.xml --format json");
    commands.push_back(
        {app, [o] {
           const SceneFile file(o->scene);
           std::vector<Obstacle> obstacles = file.obstacles();
           if (o->format == "json" && (o->no_names || o->capsules_only)) {
             throw InputError(std::string(o->no_names ? "--no-names" : "--capsules-only") +
                              " applies to --format csv only");
           }
           if (o->format == "csv") {
             // The matrix has no column for a type: other obstacles would be read back as
             // capsules, so they are refused, or left out when the user asks and told so.
             const std::string others = NonCapsules(obstacles);
             if (!others.empty() && !o->capsules_only) {
               throw InputError(o->scene +
                                ": the N x 7 CSV holds capsules only, and these obstacles are "
                                "not capsules: " +
                                others +
                                "; use --format json, or --capsules-only to leave them out");
             }
             if (!others.empty()) {
               std::cerr << "urplan scene export: left out (not capsules): " << others << "\n";
               obstacles.erase(std::remove_if(obstacles.begin(), obstacles.end(),
                                              [](const Obstacle& c) {
                                                return c.type != ObstacleType::kCapsule;
                                              }),
                               obstacles.end());
             }
           }
           const std::string text =
               o->format == "csv"
                   ? ObstaclesCsv(obstacles, !o->no_names)
                   : nlohmann::ordered_json{{"obstacles", ObstaclesJson(obstacles)}}.dump(2) + "\n";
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
      "  urplan scene new --robot ur5.urdf --srdf ur5.srdf --package-path ~/ws/src --out ur5.xml\n"
      "  urplan scene import-moveit tests/data/moveit/ur5_cell_scene.yaml --robot mjcf/ur5.xml \\\n"
      "      --out cell.xml\n"
      "  urplan scene list lab.xml --json\n"
      "  urplan scene add-capsule lab.xml --from 0.4,0,0 --to 0.4,0,0.5 --radius 0.05 --name post\n"
      "  urplan scene add-box lab.xml --pos 0.5,0,0.2 --size 0.1,0.2,0.05 --euler 0,0,30 --name "
      "crate\n"
      "  urplan scene add-cylinder lab.xml --from 0.4,0,0 --to 0.4,0,0.5 --radius 0.05 --name "
      "drum\n"
      "  urplan scene add-sphere lab.xml --pos 0.5,0.2,0.3 --radius 0.08 --name ball\n"
      "  urplan scene move lab.xml post --from 0.5,0.1,0 --to 0.5,0.1,0.5\n"
      "  urplan scene move lab.xml crate --pos 0.6,0,0.2 --euler 0,0,45\n"
      "  urplan scene inflate lab.xml --margin 0.02\n"
      "  urplan scene export lab.xml --format csv --capsules-only --no-names\n"
      "  urplan scene export lab.xml --format json");
  RegisterNew(*scene, commands);
  RegisterImportMoveIt(*scene, commands);
  RegisterList(*scene, commands);
  RegisterEdits(*scene, commands);
}

}  // namespace urplan::cli
