#include "src/edit/decompose_model.h"

#include <cstdio>
#include <map>
#include <mutex>
#include <set>

#include "src/core/types.h"
#include "src/edit/mjcf_file.h"
#include "src/model/mujoco_ptr.h"

namespace urplan {
namespace {

// The compiled model of `text` as the file `at`.
ModelPtr CompileText(const std::string& text, const std::string& at) {
  std::string error;
  ModelPtr m = CompiledAt(text, at, &error);
  if (!m) throw InputError(at + ": does not compile, MuJoCo says: " + error);
  return m;
}

std::string Name(const mjModel* m, int type, int id) {
  const char* name = mj_id2name(m, type, id);
  return name ? name : "";
}

// A volume ratio as the notes print it ("1.31x").
std::string Times(double ratio) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2fx", ratio);
  return buf;
}

TriangleMesh MeshOf(const mjModel* m, int mesh);

// The decomposition of a mesh, made once per process for the same vertices, faces and options
// (a benchmark imports the same robot for every scene).
Decomposition Decomposed(const mjModel* m, int mesh, const DecomposeOptions& options) {
  static std::mutex mutex;
  static std::map<std::string, Decomposition> done;
  std::string key = std::to_string(options.max_pieces) + " " + Number(options.min_gain) + " " +
                    std::to_string(options.cuts_per_axis) + "|";
  key.append(reinterpret_cast<const char*>(m->mesh_vert + 3 * m->mesh_vertadr[mesh]),
             sizeof(float) * 3 * m->mesh_vertnum[mesh]);
  key.append(reinterpret_cast<const char*>(m->mesh_face + 3 * m->mesh_faceadr[mesh]),
             sizeof(int) * 3 * m->mesh_facenum[mesh]);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = done.find(key); it != done.end()) return it->second;
  }
  Decomposition d = DecomposeMesh(MeshOf(m, mesh), options);
  const std::lock_guard<std::mutex> lock(mutex);
  return done.emplace(std::move(key), std::move(d)).first->second;
}

TriangleMesh MeshOf(const mjModel* m, int mesh) {
  TriangleMesh out;
  const int v0 = m->mesh_vertadr[mesh], nv = m->mesh_vertnum[mesh];
  for (int i = 0; i < nv; ++i) {
    const float* p = m->mesh_vert + 3 * (v0 + i);
    out.vertices.emplace_back(p[0], p[1], p[2]);
  }
  const int f0 = m->mesh_faceadr[mesh], nf = m->mesh_facenum[mesh];
  for (int i = 0; i < nf; ++i) {
    const int* f = m->mesh_face + 3 * (f0 + i);
    out.faces.push_back({f[0], f[1], f[2]});
  }
  return out;
}

// Attributes a piece does not copy from its geom: where it is, what it is, and its mass.
const std::set<std::string> kNotCopied = {"name",  "mesh",      "type",   "pos",   "quat",
                                          "euler", "axisangle", "xyaxes", "zaxis", "fromto",
                                          "mass",  "density",   "group",  "size",  "fitscale"};

}  // namespace

DecomposedModel DecomposeMjcf(const std::string& text, const std::string& at,
                              const DecomposeOptions& options) {
  const ModelPtr m = CompileText(text, at);
  XmlText xml = ReadMjcf(text, at);
  const auto& tags = xml.tags();
  // Bodies by name (the world as ""), each with its child geoms in order; names in <pair>s.
  std::map<std::string, std::size_t> body_tag;
  std::set<std::string> paired, mesh_names;
  const XmlText::Tag* asset = nullptr;
  const XmlText::Tag* root = tags.empty() ? nullptr : &tags[0];
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const auto& t = tags[i];
    if (t.name == "worldbody") body_tag[""] = i;
    if (t.name == "body" && t.Find("name")) body_tag[t.Find("name")->value] = i;
    if (t.name == "pair") {
      for (const char* a : {"geom1", "geom2"}) {
        if (t.Find(a)) paired.insert(t.Find(a)->value);
      }
    }
    if (t.name == "asset" && t.depth == 1 && !asset) asset = &t;
  }
  for (int i = 0; i < m->nmesh; ++i) mesh_names.insert(Name(m.get(), mjOBJ_MESH, i));
  auto child_geoms = [&](std::size_t parent) {
    std::vector<const XmlText::Tag*> out;
    for (std::size_t j = parent + 1; j < tags.size() && tags[j].begin < tags[parent].element_end;
         ++j) {
      if (tags[j].depth == tags[parent].depth + 1 && tags[j].name == "geom")
        out.push_back(&tags[j]);
    }
    return out;
  };

  DecomposedModel out;
  std::map<int, Decomposition> by_mesh;            // each mesh decomposed once
  std::map<int, std::vector<std::string>> assets;  // its pieces' asset names, once written
  std::string asset_lines;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] != mjGEOM_MESH) continue;
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    const int mesh = m->geom_dataid[g], body = m->geom_bodyid[g];
    MeshPieces report;
    report.mesh = Name(m.get(), mjOBJ_MESH, mesh);
    const std::string body_name = body == 0 ? "" : Name(m.get(), mjOBJ_BODY, body);
    report.body = body == 0 ? "world" : body_name;
    const std::string label = "mesh '" + report.mesh + "' of body '" + report.body + "'";
    auto keep = [&](const std::string& why) {
      report.problem = why;
      out.notes.push_back(label + " kept as its convex hull: " + why);
      out.meshes.push_back(report);
    };
    // Its element: the body's k-th child geom, k its place among the body's compiled geoms.
    const auto bt = body_tag.find(body_name);
    if (body != 0 && body_name.empty()) {
      keep("its body has no name to find it by in the file");
      continue;
    }
    if (bt == body_tag.end()) {
      keep("its body is not in this file (an included file?)");
      continue;
    }
    const auto geoms = child_geoms(bt->second);
    if (static_cast<int>(geoms.size()) != m->body_geomnum[body]) {
      keep("its body's geoms are not all in this file (an include?)");
      continue;
    }
    const XmlText::Tag& tag = *geoms[g - m->body_geomadr[body]];
    const std::string geom_name = Name(m.get(), mjOBJ_GEOM, g);
    if (!geom_name.empty() && paired.count(geom_name)) {
      keep("geom '" + geom_name + "' is named in a <pair>");
      continue;
    }
    auto found = by_mesh.find(mesh);
    if (found == by_mesh.end()) {
      found = by_mesh.emplace(mesh, Decomposed(m.get(), mesh, options)).first;
    }
    const Decomposition& d = found->second;
    report.mesh_volume = d.mesh_volume;
    report.hull_volume = d.hull_volume;
    if (!d.problem.empty()) {
      keep(d.problem);
      continue;
    }
    report.pieces = static_cast<int>(d.pieces.size());
    for (const ConvexHull& piece : d.pieces) report.pieces_volume += piece.volume;
    // Volumes over the mesh's, or over its hull's where its faces disagree on which side is out.
    auto fit = [&](double volume) {
      return d.mesh_volume > 0 ? Times(volume / d.mesh_volume) + " its volume"
                               : Times(volume / d.hull_volume) + " its hull's volume";
    };
    const std::string limit = d.at_limit ? " (the limit of " + std::to_string(options.max_pieces) +
                                               (options.max_pieces == 1 ? " piece" : " pieces") +
                                               ": more would fit it more tightly)"
                                         : "";
    if (d.pieces.size() == 1) {
      out.notes.push_back(label + ": its hull is " + fit(d.hull_volume) +
                          (d.at_limit ? "; kept as its hull" + limit
                                      : " and no cut gains enough; kept as its hull"));
      out.meshes.push_back(report);
      continue;
    }
    std::vector<std::string>& names = assets[mesh];
    if (names.empty()) {
      for (std::size_t k = 0; k < d.pieces.size(); ++k) {
        std::string name = report.mesh + "_piece" + std::to_string(k);
        for (int n = 1; mesh_names.count(name); ++n) {
          name = report.mesh + "_piece" + std::to_string(k) + "_" + std::to_string(n);
        }
        mesh_names.insert(name);
        names.push_back(name);
        std::string vertex;
        for (const Eigen::Vector3d& v : d.pieces[k].vertices) {
          vertex += (vertex.empty() ? "" : "  ") + Numbers({v.x(), v.y(), v.z()});
        }
        asset_lines += "<mesh name=\"" + XmlText::Escape(name) + "\" vertex=\"" + vertex + "\"/>";
        asset_lines += "\n";
      }
    }
    // The pieces: the geom's contact attributes, at its compiled pose (the mesh's frame).
    std::string copied;
    for (const auto& a : tag.attributes) {
      if (!kNotCopied.count(a.name)) copied += " " + a.name + "=\"" + a.value + "\"";
    }
    const double* p = m->geom_pos + 3 * g;
    const double* q = m->geom_quat + 4 * g;
    const XmlText::Tag& parent = tags[bt->second];
    for (std::size_t k = 0; k < names.size(); ++k) {
      std::string line = "<geom";
      if (!geom_name.empty()) {
        line += " name=\"" + XmlText::Escape(geom_name + "_piece" + std::to_string(k)) + "\"";
      }
      line += " type=\"mesh\" mesh=\"" + XmlText::Escape(names[k]) + "\" pos=\"" +
              Numbers({p[0], p[1], p[2]}) + "\" quat=\"" + Numbers({q[0], q[1], q[2], q[3]}) +
              "\"" + copied + " mass=\"0\" group=\"3\"/>";
      xml.InsertChildLine(parent, line);
    }
    xml.SetAttribute(tag, "contype", "0");
    xml.SetAttribute(tag, "conaffinity", "0");
    out.notes.push_back(label + ": " + std::to_string(d.pieces.size()) + " convex pieces" + limit +
                        ", " + fit(report.pieces_volume) +
                        (d.mesh_volume > 0
                             ? " (its hull: " + Times(d.hull_volume / d.mesh_volume) + ")"
                             : " (its faces disagree on outside)"));
    out.meshes.push_back(report);
  }
  if (!asset_lines.empty()) {
    if (asset) {
      std::size_t begin = 0;
      while (begin < asset_lines.size()) {
        const std::size_t end = asset_lines.find('\n', begin);
        xml.InsertChildLine(*asset, asset_lines.substr(begin, end - begin));
        begin = end + 1;
      }
    } else if (root) {
      std::string block = "<asset>\n" + asset_lines + "</asset>";
      xml.InsertChildLine(*root, block);
    }
  }
  out.mjcf = xml.Edited();
  CompileText(out.mjcf, at);
  return out;
}

}  // namespace urplan
