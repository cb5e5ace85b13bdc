#include "src/edit/new_scene.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "src/core/types.h"
#include "src/edit/decompose_model.h"
#include "src/edit/mjcf_file.h"
#include "src/edit/scene_edit.h"
#include "src/platform/atomic_file.h"

namespace urplan {

namespace fs = std::filesystem;

std::string NewScene(const std::string& robot, const std::string& out,
                     const std::vector<Obstacle>& obstacles, double yaw, const Eigen::Vector3d& pos,
                     const UrdfImportOptions& urdf, std::vector<std::string>* notes) {
  std::string robot_text = ReadFileBytes(robot);
  const bool from_urdf = LooksLikeUrdf(robot_text);
  if (from_urdf) {
    UrdfImport imported = ImportUrdf(robot, FolderOf(robot).string(), urdf);
    robot_text = std::move(imported.mjcf);
    if (notes) *notes = std::move(imported.notes);
  } else if (!urdf.srdf.empty()) {
    throw InputError(robot +
                     ": --srdf goes with a URDF robot (this one is MJCF: write its "
                     "<contact><exclude>s in it)");
  }
  XmlText original = ReadMjcf(robot_text, robot);
  RewritePaths(original, FolderOf(robot), FolderOf(out));
  const XmlText text(original.Edited(), robot);
  const std::string& t = text.text();
  const auto& tags = text.tags();
  std::set<std::string> bodies;
  for (const auto& tag : tags) {
    if (tag.name == "body" && tag.Find("name")) bodies.insert(tag.Find("name")->value);
  }
  std::string mount = "robot_mount";
  for (int k = 1; bodies.count(mount); ++k) mount = "robot_mount_" + std::to_string(k);

  // An element's text, moved from its depth to `depth` (two spaces a level).
  auto copy = [&](const XmlText::Tag& tag, int depth) {
    std::string body = t.substr(tag.begin, tag.element_end - tag.begin);
    const int shift = 2 * (depth - tag.depth);
    std::string out_text = std::string(2 * depth, ' ');
    for (std::size_t i = 0; i < body.size(); ++i) {
      out_text += body[i];
      if (body[i] == '\n' && shift > 0) out_text += std::string(shift, ' ');
    }
    return out_text + "\n";
  };
  std::string sections, lights, robot_bodies;
  bool visual = false, camera = false;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const auto& tag = tags[i];
    if (tag.depth != 1) continue;
    if (tag.name != "worldbody") {
      visual = visual || tag.name == "visual";
      sections += copy(tag, 1);
      continue;
    }
    for (std::size_t j = i + 1; j < tags.size() && tags[j].begin < tag.element_end; ++j) {
      if (tags[j].depth != 2) continue;
      if (tags[j].name == "light" || tags[j].name == "camera") {
        camera = camera || tags[j].name == "camera";
        lights += copy(tags[j], 2);
      } else {
        robot_bodies += copy(tags[j], 3);
      }
    }
  }
  if (robot_bodies.empty()) throw InputError(robot + ": its <worldbody> has no robot body");
  std::string s;
  s += "<!-- Written by urplan scene new from " + fs::path(robot).filename().string() +
       ": the robot on the body \"" + mount +
       "\" (urplan scene mount), and obstacles in metres: capsules [x1 y1 z1 x2 y2 z2 r], boxes, "
       "cylinders, spheres (urplan scene add-capsule, add-box, import, list). -->\n";
  s += "<mujoco model=\"" + fs::path(out).stem().string() + "\">\n";
  s += sections;
  if (!visual) s += "  <visual>\n    <global offwidth=\"1920\" offheight=\"1080\"/>\n  </visual>\n";
  s += "  <worldbody>\n" + lights;
  if (!camera) {
    s += "    <camera name=\"overview\" mode=\"targetbody\" target=\"" + mount + "\" pos=\"" +
         Numbers({pos[0] + 0.25, pos[1] - 1.95, pos[2] + 1.55}) + "\"/>\n";
  }
  s += "    <body name=\"" + mount + "\" pos=\"" + Numbers({pos[0], pos[1], pos[2]}) +
       "\" quat=\"" + Numbers({std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}) + "\">\n";
  s += robot_bodies + "    </body>\n  </worldbody>\n</mujoco>\n";
  CompileAt(s, out);
  if (from_urdf && urdf.decompose) {
    DecomposedModel pieces = DecomposeMjcf(s, out, urdf.pieces);
    s = std::move(pieces.mjcf);
    if (notes) notes->insert(notes->end(), pieces.notes.begin(), pieces.notes.end());
  }
  if (obstacles.empty()) return s;
  // Obstacles go in through the editor, with its names and checks.
  const std::string temp = TemporaryBeside(out, "new", s);
  try {
    SceneFile scene(temp);
    scene.Import(obstacles, false);
    s = scene.Result(out);
  } catch (...) {
    unlink(temp.c_str());
    throw;
  }
  unlink(temp.c_str());
  return s;
}

}  // namespace urplan
