#include "src/app/scene_code.h"

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "src/core/types.h"
#include "src/edit/mjcf_file.h"
#include "src/edit/scene_edit.h"
#include "src/edit/scene_parts.h"
#include "src/edit/xml_text.h"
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

// Every digit of a double, for the content key.
std::string KeyNumber(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::vector<double> ParseNumbers(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::vector<double> out;
  double x = 0;
  while (in >> x) out.push_back(x);
  if (!in.eof()) throw InputError(what + ": '" + text + "' is not a list of numbers");
  return out;
}

// The folder MuJoCo reads a scene's mesh files from: its own, or the compiler's meshdir.
fs::path MeshFolderOf(const XmlText& text, const std::string& path) {
  fs::path folder = FolderOf(path);
  for (const auto& tag : text.tags()) {
    if (tag.name == "compiler" && tag.Find("meshdir")) {
      const fs::path dir = tag.Find("meshdir")->value;
      folder = dir.is_absolute() ? dir : folder / dir;
    }
  }
  return folder;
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

bool SpansSolid(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < kMinMeshVertices) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  // Eigenvalues ascending: the thinnest direction's spread against the widest's.
  return eig[2] > 0 && eig[0] > 1e-12 * eig[2];
}

std::string SceneWithMeshes(const std::string& path, const std::vector<MeshObstacle>& meshes) {
  SceneFile file(path);
  const std::string original = ReadFileBytes(path);
  std::set<std::string> names;  // every name the file gives (geoms, meshes, bodies, ...)
  const XmlText scanned(original, path);
  for (const auto& tag : scanned.tags()) {
    if (const XmlText::Attribute* a = tag.Find("name")) names.insert(a->value);
  }
  std::string key = fs::absolute(path).string() + "\n" + original + "\n";
  SceneParts parts;
  int next = 1;
  for (const MeshObstacle& given : meshes) {
    MeshObstacle m = given;
    if (m.name.empty()) {
      while (names.count("mesh_" + std::to_string(next))) ++next;
      m.name = "mesh_" + std::to_string(next);
    } else if (names.count(m.name)) {
      throw InputError("mesh obstacle '" + m.name + "': the scene has that name already");
    }
    names.insert(m.name);
    const std::string what = "mesh obstacle '" + m.name + "'";
    PartMesh asset;
    asset.name = m.name + "_mesh";
    key += "mesh " + m.name;
    if (!m.file.empty()) {
      if (!m.vertices.empty()) throw InputError(what + ": give vertices or a file, not both");
      const std::string bytes = ReadFileBytes(m.file);
      const std::string hash = Sha256Hex(bytes);
      const fs::path copy = fs::path(Folder("meshes")) / (hash.substr(0, 16) + ".stl");
      if (!fs::exists(copy) || ReadFileBytes(copy.string()) != bytes) {
        WriteFileAtomically(copy.string(), bytes);
      }
      asset.file = copy.string();
      key += " file " + hash;
    } else {
      if (m.vertices.size() < kMinMeshVertices) {
        throw InputError(what + ": " + std::to_string(m.vertices.size()) +
                         " vertices; a mesh needs at least " + std::to_string(kMinMeshVertices));
      }
      for (const Eigen::Vector3d& v : m.vertices) {
        if (!v.allFinite()) throw InputError(what + ": a vertex is not finite");
        for (int k = 0; k < 3; ++k) key += " " + KeyNumber(v[k]);
      }
      if (!SpansSolid(m.vertices)) {
        throw InputError(what + ": the vertices lie in one plane; MuJoCo makes no hull of them");
      }
      asset.vertices = m.vertices;
    }
    if (!m.pos.allFinite() || !m.quat.allFinite() || !(m.quat.norm() > 1e-9)) {
      throw InputError(what + ": pos must be finite and quat a rotation (w x y z, not all 0)");
    }
    for (int k = 0; k < 3; ++k) key += " " + KeyNumber(m.pos[k]);
    for (int k = 0; k < 4; ++k) key += " " + KeyNumber(m.quat[k]);
    key += "\n";
    PartGeom geom;
    geom.kind = PartGeom::Kind::kMesh;
    geom.name = m.name;
    geom.mesh = asset.name;
    geom.pos = m.pos;
    geom.quat = m.quat;
    parts.meshes.push_back(asset);
    parts.world_geoms.push_back(geom);
  }
  const fs::path stem = fs::path(path).stem();
  const std::string out =
      (fs::path(Folder("edited")) / (stem.string() + "-" + Sha256Hex(key).substr(0, 16) + ".xml"))
          .string();
  const std::string text = AddSceneParts(file.Result(out), out, parts);
  if (!fs::exists(out) || ReadFileBytes(out) != text) WriteFileAtomically(out, text);
  return out;
}

std::vector<MeshObstacle> SceneMeshObstacles(const std::string& path) {
  const XmlText text = ReadMjcf(ReadFileBytes(path), path);
  const fs::path mesh_folder = MeshFolderOf(text, path);
  std::map<std::string, const XmlText::Tag*> assets;
  const XmlText::Tag* worldbody = nullptr;
  for (const auto& tag : text.tags()) {
    if (tag.name == "mesh" && tag.depth == 2 && tag.Find("name")) {
      assets[tag.Find("name")->value] = &tag;
    }
    if (tag.name == "worldbody" && tag.depth == 1) worldbody = &tag;
  }
  std::vector<MeshObstacle> out;
  if (!worldbody) return out;
  for (const auto& tag : text.tags()) {
    if (tag.depth != 2 || tag.name != "geom" || tag.begin < worldbody->begin ||
        tag.begin >= worldbody->element_end || !tag.Find("type") ||
        tag.Find("type")->value != "mesh" || !tag.Find("mesh")) {
      continue;
    }
    MeshObstacle m;
    if (const XmlText::Attribute* a = tag.Find("name")) m.name = a->value;
    const std::string what = path + ": geom '" + m.name + "'";
    if (const XmlText::Attribute* a = tag.Find("pos")) {
      const std::vector<double> v = ParseNumbers(a->value, what + ": pos");
      if (v.size() != 3) throw InputError(what + ": pos must hold 3 numbers");
      m.pos = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (const XmlText::Attribute* a = tag.Find("quat")) {
      const std::vector<double> v = ParseNumbers(a->value, what + ": quat");
      if (v.size() != 4) throw InputError(what + ": quat must hold 4 numbers");
      m.quat = Eigen::Vector4d(v[0], v[1], v[2], v[3]);
    }
    const auto asset = assets.find(tag.Find("mesh")->value);
    if (asset == assets.end()) continue;  // a mesh the file does not define itself (an include's)
    if (const XmlText::Attribute* a = asset->second->Find("file")) {
      const fs::path f = a->value;
      m.file = (f.is_absolute() ? f : mesh_folder / f).lexically_normal().string();
    } else if (const XmlText::Attribute* a = asset->second->Find("vertex")) {
      const std::vector<double> v = ParseNumbers(a->value, what + ": its mesh's vertex");
      for (std::size_t i = 0; i + 2 < v.size(); i += 3)
        m.vertices.emplace_back(v[i], v[i + 1], v[i + 2]);
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace urplan
