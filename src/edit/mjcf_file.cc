#include "src/edit/mjcf_file.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "src/core/types.h"
#include "src/model/mujoco_ptr.h"

namespace urplan {

namespace fs = std::filesystem;

std::string Number(double x) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  if (ec != std::errc()) throw std::runtime_error("number formatting failed");
  return std::string(buf, end);
}

std::string Numbers(std::initializer_list<double> values) {
  std::string out;
  for (const double v : values) out += (out.empty() ? "" : " ") + Number(v);
  return out;
}

XmlText ReadMjcf(const std::string& text, const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(path + ": not XML: line " + std::to_string(doc.ErrorLineNum()) + ": " +
                     doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "mujoco") {
    throw InputError(path + ": not an MJCF file (root element <" +
                     std::string(root ? root->Name() : "none") + ">, expected <mujoco>)");
  }
  if (const tinyxml2::XMLElement* next = root->NextSiblingElement()) {
    throw InputError(path + ": line " + std::to_string(next->GetLineNum()) + ": <" + next->Name() +
                     "> after </mujoco>; an MJCF file has one top-level element");
  }
  XmlText scanned(text, path);
  std::vector<std::string> names;
  std::vector<const tinyxml2::XMLElement*> stack = {root};
  while (!stack.empty()) {
    const tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    names.push_back(e->Name());
    std::vector<const tinyxml2::XMLElement*> children;
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) children.push_back(c);
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  std::size_t i = 0;
  while (i < names.size() && i < scanned.tags().size() && names[i] == scanned.tags()[i].name) ++i;
  if (i != names.size() || i != scanned.tags().size()) {
    // Markup urplan's text scan reads differently from tinyxml2: editing it as text is unsafe.
    throw InputError(path + ": urplan cannot edit this file as text: element " +
                     std::to_string(i + 1) + " (<" + (i < names.size() ? names[i] : "none") +
                     ">) reads differently to its text scan and to tinyxml2; simplify the markup "
                     "there (comments, CDATA or declarations inside elements)");
  }
  return scanned;
}

void RewritePaths(XmlText& text, const fs::path& from_dir, const fs::path& to_dir) {
  if (fs::weakly_canonical(from_dir) == fs::weakly_canonical(to_dir)) return;
  bool meshdir = false, texturedir = false;
  for (const auto& t : text.tags()) {
    if (t.name == "compiler") {
      meshdir = meshdir || t.Find("meshdir");
      texturedir = texturedir || t.Find("texturedir");
    }
  }
  auto rewrite = [&](const XmlText::Tag& t, const char* attribute) {
    const XmlText::Attribute* a = t.Find(attribute);
    if (!a || a->value.empty() || fs::path(a->value).is_absolute()) return;
    const fs::path target = fs::weakly_canonical(from_dir / a->value);
    text.SetAttribute(t, attribute, fs::relative(target, fs::weakly_canonical(to_dir)).string());
  };
  for (const auto& t : text.tags()) {
    if (t.name == "include" || t.name == "skin") rewrite(t, "file");
    if (t.name == "compiler") {
      rewrite(t, "meshdir");
      rewrite(t, "texturedir");
    }
    if (t.name == "mesh" && !meshdir) rewrite(t, "file");
    if ((t.name == "texture" || t.name == "hfield") && !texturedir) rewrite(t, "file");
  }
}

fs::path FolderOf(const std::string& path) {
  const fs::path p = fs::absolute(path).parent_path();
  return p.empty() ? fs::current_path() : p;
}

std::string TemporaryBeside(const std::string& out, const std::string& tag,
                            const std::string& text) {
  const fs::path folder = FolderOf(out);
  if (!fs::is_directory(folder)) {
    throw InputError("cannot write '" + out + "': the folder " + folder.string() +
                     " does not exist");
  }
  std::string temp =
      (folder / ("." + fs::path(out).filename().string() + "." + tag + ".XXXXXX.xml")).string();
  const int fd = mkstemps(temp.data(), 4);
  if (fd < 0) throw InputError("cannot write in " + folder.string() + ": " + std::strerror(errno));
  const bool ok = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  close(fd);
  if (!ok) {
    unlink(temp.c_str());
    throw InputError("cannot write in " + folder.string());
  }
  return temp;
}

ModelPtr CompiledAt(const std::string& text, const std::string& out, std::string* error) {
  const std::string temp = TemporaryBeside(out, "check", text);
  char buffer[1024] = "";
  ModelPtr m(mj_loadXML(temp.c_str(), nullptr, buffer, sizeof buffer));
  unlink(temp.c_str());
  if (!m && error) *error = buffer;
  return m;
}

void CompileAt(const std::string& text, const std::string& out) {
  std::string error;
  if (!CompiledAt(text, out, &error)) {
    throw InputError("the edited scene does not compile, MuJoCo says: " + error);
  }
}

}  // namespace urplan
