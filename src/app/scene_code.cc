#include "src/app/scene_code.h"

#include <unistd.h>

#include <filesystem>

#include "src/core/types.h"
#include "src/edit/scene_edit.h"
#include "src/model/model_cache.h"
#include "src/platform/atomic_file.h"
#include "src/platform/sha256.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;

std::string Folder(const std::string& sub) {
  const fs::path folder = fs::path(CodeSceneFolder()) / sub;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError("cannot make the folder " + folder.string() + ": " + ec.message());
  return folder.string();
}

}  // namespace

std::string CodeSceneFolder() {
  const std::string cache = ModelCacheFolder();
  fs::path folder = cache.empty() ? fs::temp_directory_path() / "urplan-scenes"
                                  : fs::path(cache).parent_path() / "scenes";
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || access(folder.c_str(), W_OK) != 0) {
    folder = fs::temp_directory_path() / "urplan-scenes";
    fs::create_directories(folder, ec);
  }
  return folder.string();
}

std::string SceneWithObstacles(const std::string& path, const std::vector<Obstacle>& obstacles) {
  SceneFile file(path);
  std::string key = fs::absolute(path).string() + "\n" + ReadFileBytes(path) + "\n";
  for (const Obstacle& o : obstacles) {
    file.Add(o);
    key += std::string(TypeName(o.type)) + " " + o.name + " " + ObstacleGeometry(o) + "\n";
  }
  const fs::path stem = fs::path(path).stem();
  const std::string out =
      (fs::path(Folder("edited")) / (stem.string() + "-" + Sha256Hex(key).substr(0, 16) + ".xml"))
          .string();
  const std::string text = file.Result(out);
  if (!fs::exists(out) || ReadFileBytes(out) != text) WriteFileAtomically(out, text);
  return out;
}

std::string SceneFromXml(const std::string& text,
                         const std::map<std::string, std::string>& assets) {
  std::string key = text;
  for (const auto& [name, bytes] : assets) {
    const fs::path p(name);
    if (name.empty() || p.is_absolute()) {
      throw InputError("asset '" + name + "': give a relative file name (as the XML names it)");
    }
    for (const fs::path& part : p) {
      if (part == "..") throw InputError("asset '" + name + "': '..' would leave its folder");
    }
    key += "\n--" + name + "\n" + bytes;
  }
  const fs::path folder = fs::path(Folder("xml")) / Sha256Hex(key).substr(0, 16);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError("cannot make the folder " + folder.string() + ": " + ec.message());
  for (const auto& [name, bytes] : assets) {
    const fs::path p = folder / name;
    fs::create_directories(p.parent_path(), ec);
    WriteFileAtomically(p.string(), bytes);
  }
  const std::string model = (folder / "scene.xml").string();
  WriteFileAtomically(model, text);
  return model;
}

std::vector<Obstacle> SceneObstacles(const std::string& path) {
  return SceneFile(path).obstacles();
}

}  // namespace urplan
