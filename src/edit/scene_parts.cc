#include "src/edit/scene_parts.h"

#include <filesystem>
#include <set>

#include "src/core/types.h"
#include "src/edit/mjcf_file.h"
#include "src/platform/atomic_file.h"

namespace urplan {
namespace {

namespace fs = std::filesystem;

const char kObstacleColour[] = "0.8 0.35 0.3 0.9";
const char kPlaneColour[] = "0.6 0.6 0.55 0.4";

std::string Attr(const std::string& name, const std::string& value) {
  return " " + name + "=\"" + XmlText::Escape(value) + "\"";
}

std::string GeomLine(const PartGeom& g) {
  if (g.kind == PartGeom::Kind::kPrimitive) {
    const Obstacle& o = g.primitive;
    CheckObstacle(o, "obstacle '" + o.name + "'");
    return "<geom" + Attr("name", o.name) + Attr("type", TypeName(o.type)) + " " +
           ObstacleGeometry(o) + Attr("rgba", kObstacleColour) + "/>";
  }
  const std::string frame = Attr("pos", Numbers({g.pos[0], g.pos[1], g.pos[2]})) +
                            Attr("quat", Numbers({g.quat[0], g.quat[1], g.quat[2], g.quat[3]}));
  if (g.kind == PartGeom::Kind::kMesh) {
    return "<geom" + Attr("name", g.name) + " type=\"mesh\"" + Attr("mesh", g.mesh) + frame +
           Attr("rgba", kObstacleColour) + "/>";
  }
  // A plane's size only draws it (half sizes 0: drawn infinite); MuJoCo collides all of it.
  return "<geom" + Attr("name", g.name) + " type=\"plane\"" + frame + " size=\"0 0 0.1\"" +
         Attr("rgba", kPlaneColour) + "/>";
}

std::string JoinedNumbers(const std::vector<double>& v) {
  std::string out;
  for (const double x : v) out += (out.empty() ? "" : " ") + Number(x);
  return out;
}

// The folder MuJoCo reads mesh files from for a scene written at `out`.
fs::path MeshFolder(const XmlText& text, const std::string& out) {
  fs::path folder = FolderOf(out);
  for (const auto& t : text.tags()) {
    if (t.name == "compiler" && t.Find("meshdir")) {
      const fs::path dir = t.Find("meshdir")->value;
      folder = dir.is_absolute() ? dir : folder / dir;
    }
  }
  return folder;
}

std::string MeshLine(const PartMesh& mesh, const fs::path& mesh_folder) {
  std::string line = "<mesh" + Attr("name", mesh.name);
  if (!mesh.file.empty()) {
    line += Attr(
        "file",
        fs::relative(fs::weakly_canonical(mesh.file), fs::weakly_canonical(mesh_folder)).string());
  } else {
    std::vector<double> v;
    for (const Eigen::Vector3d& p : mesh.vertices) v.insert(v.end(), {p[0], p[1], p[2]});
    line += Attr("vertex", JoinedNumbers(v));
    if (!mesh.faces.empty()) {
      std::string f;
      for (const auto& t : mesh.faces) {
        for (const int i : t) f += (f.empty() ? "" : " ") + std::to_string(i);
      }
      line += Attr("face", f);
    }
  }
  if (mesh.scale != Eigen::Vector3d::Ones()) {
    line += Attr("scale", Numbers({mesh.scale[0], mesh.scale[1], mesh.scale[2]}));
  }
  return line + "/>";
}

const XmlText::Tag* FindBody(const XmlText& text, const std::string& name) {
  for (const auto& t : text.tags()) {
    if (t.name == "body" && t.Find("name") && t.Find("name")->value == name) return &t;
  }
  return nullptr;
}

// Replaces the first <include> inside <worldbody> by the included file's content; false when
// there is none.
bool InlineOneInclude(std::string& text, const std::string& out, std::vector<std::string>* files) {
  const XmlText scanned = ReadMjcf(text, out);
  const auto& tags = scanned.tags();
  for (std::size_t i = 0; i < tags.size(); ++i) {
    if (tags[i].depth != 1 || tags[i].name != "worldbody") continue;
    for (std::size_t j = i + 1; j < tags.size() && tags[j].begin < tags[i].element_end; ++j) {
      if (tags[j].name != "include" || !tags[j].Find("file")) continue;
      const std::string name = tags[j].Find("file")->value;
      const fs::path path = fs::path(name).is_absolute() ? fs::path(name) : FolderOf(out) / name;
      const std::string included = ReadFileBytes(path.string());
      const XmlText inc = ReadMjcf(included, path.string());
      const XmlText::Tag& root = inc.tags().at(0);
      std::string content;
      if (!root.self_closing) {
        const std::size_t end_tag = included.rfind('<', root.element_end - 1);
        content = included.substr(root.end, end_tag - root.end);
      }
      text = text.substr(0, tags[j].begin) + "<!-- " + name +
             ", inlined by urplan (a body in it holds parts) -->" + content +
             text.substr(tags[j].element_end);
      if (files) files->push_back(name);
      return true;
    }
  }
  return false;
}

}  // namespace

std::string AddSceneParts(const std::string& input, const std::string& out, const SceneParts& parts,
                          std::vector<std::string>* inlined) {
  if (parts.empty()) return input;
  std::string text = input;
  std::set<std::string> parents;
  for (const PartBody& b : parts.bodies) {
    if (!b.parent.empty()) parents.insert(b.parent);
  }
  for (const std::string& parent : parents) {
    while (!FindBody(ReadMjcf(text, out), parent)) {
      if (!InlineOneInclude(text, out, inlined)) {
        throw InputError(out + ": no body named '" + parent + "' in the scene's text");
      }
    }
  }
  XmlText x = ReadMjcf(text, out);
  const XmlText::Tag* worldbody = nullptr;
  for (const auto& t : x.tags()) {
    if (t.depth == 1 && t.name == "worldbody") worldbody = &t;
  }
  if (!worldbody) throw InputError(out + ": no <worldbody>");
  const XmlText::Tag& root = x.tags().at(0);
  bool defaults = false;
  for (const auto& t : x.tags()) defaults = defaults || t.name == "default";
  if (!parts.meshes.empty()) {
    const fs::path folder = MeshFolder(x, out);
    std::string section = "<asset>\n";
    for (const PartMesh& m : parts.meshes) section += "    " + MeshLine(m, folder) + "\n";
    x.InsertChildLine(root, section + "  </asset>");
  }
  for (const PartGeom& g : parts.world_geoms) x.InsertChildLine(*worldbody, GeomLine(g));
  for (const PartBody& b : parts.bodies) {
    const XmlText::Tag* parent = b.parent.empty() ? worldbody : FindBody(x, b.parent);
    const std::string indent(2 * (parent->depth + 2), ' ');
    // childclass="main": a parent's childclass (a robot's) must not restyle the parts. MuJoCo
    // 2.2.2 knows the class "main" only in a model with a <default> (measured).
    std::string body =
        "<body" + Attr("name", b.name) + (defaults ? " childclass=\"main\"" : "") + ">\n";
    if (!b.comment.empty()) body += indent + "<!-- " + b.comment + " -->\n";
    for (const PartGeom& g : b.geoms) body += indent + GeomLine(g) + "\n";
    x.InsertChildLine(*parent, body + std::string(2 * (parent->depth + 1), ' ') + "</body>");
  }
  if (!parts.excludes.empty()) {
    std::string section = "<contact>\n";
    for (const PartExclude& e : parts.excludes) {
      if (!e.reason.empty()) section += "    <!-- " + e.reason + " -->\n";
      section += "    <exclude" + Attr("body1", e.body1) + Attr("body2", e.body2) + "/>\n";
    }
    x.InsertChildLine(root, section + "  </contact>");
  }
  const std::string result = x.Edited();
  CompileAt(result, out);
  return result;
}

}  // namespace urplan
