#include "src/app/bench_moveit.h"

#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>

#include "src/app/moveit.h"
#include "src/core/types.h"
#include "src/edit/new_scene.h"
#include "src/model/moveit_request.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;

// The problems of one folder by number: scene and request files.
std::map<std::string, MoveItBenchProblem> ProblemsIn(const fs::path& folder,
                                                     const std::string& scenario) {
  static const std::regex name(R"((scene|request)(\d+)\.yaml)");
  std::map<std::string, MoveItBenchProblem> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    std::smatch m;
    const std::string file = e.path().filename().string();
    if (!e.is_regular_file() || !std::regex_match(file, m, name)) continue;
    MoveItBenchProblem& p = out[m[2].str()];
    p.scenario = scenario;
    p.number = m[2].str();
    (m[1].str() == "scene" ? p.scene_yaml : p.request_yaml) = e.path().string();
  }
  // The partner of a file alone: named as it would be, so that reading it says what is missing.
  for (auto& [number, p] : out) {
    if (p.scene_yaml.empty()) p.scene_yaml = (folder / ("scene" + number + ".yaml")).string();
    if (p.request_yaml.empty()) p.request_yaml = (folder / ("request" + number + ".yaml")).string();
  }
  return out;
}

// A temporary folder removed when it goes.
struct TemporaryFolder {
  std::string path;
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "urplan-bench-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw InputError("cannot make a temporary folder");
    path = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

std::vector<MoveItBenchProblem> FindMoveItProblems(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("--moveit " + dir + ": not a folder");
  std::vector<MoveItBenchProblem> out;
  // The folder itself as one scenario, or its sub-folders.
  fs::path name = fs::absolute(dir).lexically_normal();
  if (name.filename().empty()) name = name.parent_path();  // "DIR/"
  const auto own = ProblemsIn(dir, name.filename().string());
  for (const auto& [number, p] : own) out.push_back(p);
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory()) folders.push_back(e.path());
  }
  std::sort(folders.begin(), folders.end());
  for (const fs::path& folder : folders) {
    for (const auto& [number, p] : ProblemsIn(folder, folder.filename().string())) out.push_back(p);
  }
  if (out.empty()) {
    throw InputError("--moveit " + dir +
                     ": holds no problem (sceneNNNN.yaml and requestNNNN.yaml, in the folder or "
                     "in a folder per scenario)");
  }
  return out;
}

void CheckMoveItRobot(const std::string& robot, const UrdfImportOptions& urdf) {
  if (!fs::is_regular_file(robot)) throw InputError("--robot " + robot + ": no such file");
  const TemporaryFolder temp;
  const std::string out = (fs::path(temp.path) / "robot.xml").string();
  std::vector<std::string> notes;
  const std::string text = NewScene(robot, out, {}, 0.0, Eigen::Vector3d::Zero(), urdf, &notes);
  WriteFileAtomically(out, text);
  try {
    (void)Scene::Load(out);
  } catch (const InputError& e) {
    throw InputError("--robot " + robot + ": " + e.what());
  }
}

MoveItBenchScene LoadMoveItProblem(const MoveItBenchProblem& problem, const std::string& robot,
                                   const UrdfImportOptions& urdf, const std::string& scene_out) {
  MoveItBenchScene out;
  const std::string text =
      ImportMoveItScene(problem.scene_yaml, robot, scene_out, urdf, &out.notes);
  WriteFileAtomically(scene_out, text);
  const MoveItRequest request = ReadMoveItRequest(problem.request_yaml);
  out.scene = Scene::Load(scene_out, RequestSceneOptions(request, {}));
  out.notes.insert(out.notes.end(), request.notes.begin(), request.notes.end());
  out.problem = ProblemFromMoveItRequest(request, *out.scene, scene_out, &out.notes);
  out.problem.path = problem.request_yaml;
  return out;
}

}  // namespace urplan
