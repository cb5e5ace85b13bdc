// urplan model decompose: an MJCF model's collision meshes as convex pieces
// (src/edit/decompose_model.h), for a model that is not imported from a URDF (where scene new
// decomposes them itself).
#include <iostream>

#include "cli/cli.h"
#include "src/edit/decompose_model.h"
#include "src/edit/mjcf_file.h"
#include "src/edit/urdf_import.h"
#include "src/platform/atomic_file.h"

namespace urplan::cli {

void RegisterModel(CLI::App& root, Commands& commands) {
  struct Options {
    std::string model, out;
    DecomposeOptions pieces;
    bool dry_run = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* model = root.add_subcommand("model", "Work on a robot or scene model (MJCF)");
  model->require_subcommand(1);
  CLI::App* app = model->add_subcommand(
      "decompose",
      "Collide each collision mesh far from convex as convex pieces that contain it, instead of "
      "MuJoCo's single convex hull");
  app->add_option("model", o->model, "The MJCF model or scene")->required();
  app->add_option("--out", o->out, "The model to write (the input's other parts unchanged)")
      ->required();
  app->add_option("--max-pieces", o->pieces.max_pieces, "At most this many pieces a mesh")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app->add_option("--min-gain", o->pieces.min_gain,
                  "A cut must remove this fraction of the mesh hull's volume")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app->add_flag("--dry-run", o->dry_run, "Print the model; write nothing");
  commands.push_back({app, [o] {
                        const std::string text = ReadFileBytes(o->model);
                        if (LooksLikeUrdf(text)) {
                          throw InputError(o->model + ": a URDF; urplan scene new --robot " +
                                           o->model + " decomposes its meshes as it imports them");
                        }
                        XmlText xml = ReadMjcf(text, o->model);
                        RewritePaths(xml, FolderOf(o->model), FolderOf(o->out));
                        const DecomposedModel d = DecomposeMjcf(xml.Edited(), o->out, o->pieces);
                        for (const std::string& note : d.notes) {
                          std::cerr << "urplan model decompose: " << note << "\n";
                        }
                        if (o->dry_run) {
                          std::cout << d.mjcf;
                          return kExitOk;
                        }
                        WriteFileAtomically(o->out, d.mjcf);
                        nlohmann::ordered_json meshes = nlohmann::ordered_json::array();
                        for (const MeshPieces& m : d.meshes) {
                          nlohmann::ordered_json row = {{"mesh", m.mesh},
                                                        {"body", m.body},
                                                        {"pieces", m.pieces},
                                                        {"mesh_volume", m.mesh_volume},
                                                        {"hull_volume", m.hull_volume},
                                                        {"pieces_volume", m.pieces_volume}};
                          if (!m.problem.empty()) row["kept_as_hull"] = m.problem;
                          meshes.push_back(row);
                        }
                        PrintJson({{"written", o->out}, {"meshes", meshes}});
                        return kExitOk;
                      }});
  model->footer(
      "Examples:\n"
      "  urplan model decompose my_scene.xml --out my_scene_pieces.xml\n"
      "  urplan model decompose robot.xml --out robot_pieces.xml --max-pieces 4");
}

}  // namespace urplan::cli
