#include "src/model/model_cache.h"

#include <fcntl.h>
#include <mujoco/mujoco.h>
#include <pwd.h>
#include <sodium.h>
#include <strings.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include "src/core/types.h"
#include "src/model/mujoco_handlers.h"
#include "src/platform/atomic_file.h"
#include "src/platform/sha256.h"

namespace urplan {
namespace {

// What the key is made of begins with this: a change of the entry's layout or of how files are
// found changes it, so entries of an older urplan are never read as current.
constexpr char kKeyFormat[] = "urplan model cache 3";
// The entry's header: magic, format, key (64 hex digits), payload size, then a MAC (64 hex
// digits): keyed BLAKE2b-256 (libsodium's crypto_generichash) of everything before it and the
// payload, with the user's secret (CacheSecret). The key is the model's identity (which files);
// the MAC says that this user's urplan wrote the entry: a payload altered by anyone else, with
// any checksum recomputed, does not match it. BLAKE2b runs at ~1 GB/s: ~2 ms for a 2 MB scene.
constexpr char kMagic[8] = {'u', 'r', 'p', 'l', 'M', 'J', 'B', '\n'};
constexpr std::uint32_t kEntryFormat = 3;
constexpr std::size_t kHexDigits = 64;
constexpr std::size_t kMacBytes = 32;
constexpr std::size_t kMacDigits = 2 * kMacBytes;
constexpr std::size_t kHeaderBytes = sizeof kMagic + 4 + kHexDigits + 8 + kMacDigits;
constexpr std::size_t kMacCovers = sizeof kMagic + 4 + kHexDigits + 8;  // header bytes before it
constexpr std::size_t kSecretBytes = crypto_generichash_KEYBYTES;

std::string Hex(const unsigned char* bytes, std::size_t n) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    out += kHex[bytes[i] >> 4];
    out += kHex[bytes[i] & 15];
  }
  return out;
}

// The MAC of an entry: the header before it, then the payload.
std::string EntryMac(std::string_view head, std::string_view payload, const std::string& secret) {
  crypto_generichash_state state;
  crypto_generichash_init(&state, reinterpret_cast<const unsigned char*>(secret.data()),
                          secret.size(), kMacBytes);
  crypto_generichash_update(&state, reinterpret_cast<const unsigned char*>(head.data()),
                            head.size());
  crypto_generichash_update(&state, reinterpret_cast<const unsigned char*>(payload.data()),
                            payload.size());
  unsigned char mac[kMacBytes];
  crypto_generichash_final(&state, mac, kMacBytes);
  return Hex(mac, kMacBytes);
}
// The name of the entry's payload inside the in-memory VFS mj_loadModel reads.
constexpr char kVfsName[] = "model.mjb";
// Includes nested deeper than this are not followed (MuJoCo refuses a file included twice, so a
// cycle fails there; this only bounds the walk).
constexpr int kMaxIncludeDepth = 64;

std::atomic<bool> g_enabled{true};
std::atomic<long> g_compiles{0};

// A reason the model is compiled without the cache.
struct Uncacheable {
  std::string why;
};

bool IsHexKey(std::string_view text) {
  if (text.size() != kHexDigits) return false;
  for (const char c : text) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

// MuJoCo 2.2.2's path rules (user_util.cc): a path is absolute when it starts with a slash or
// backslash or has ":/" or ":\" in it; a model's folder is its path up to the last separator.
bool IsAbsolutePath(const std::string& path) {
  if (path.empty()) return false;
  if (path[0] == '/' || path[0] == '\\') return true;
  return path.find(":/") != std::string::npos || path.find(":\\") != std::string::npos;
}

std::string FolderOf(const std::string& path) {
  const std::size_t last = path.find_last_of("/\\");
  return last == std::string::npos ? std::string() : path.substr(0, last + 1);
}

std::string StripFolder(const std::string& path) {
  const std::size_t last = path.find_last_of("/\\");
  return last == std::string::npos ? path : path.substr(last + 1);
}

// mjuu_makefullname: the file as given when absolute, else the asset folder and the file when
// the folder is absolute, else the model's folder, the asset folder and the file.
std::string FullName(const std::string& model_folder, const std::string& asset_folder,
                     const std::string& file) {
  if (IsAbsolutePath(file)) return file;
  if (IsAbsolutePath(asset_folder)) return asset_folder + file;
  return model_folder + asset_folder + file;
}

// The compiler's meshdir and texturedir get a separator when they lack one.
std::string AsFolder(const std::string& dir) {
  if (dir.empty() || dir.back() == '/' || dir.back() == '\\') return dir;
  return dir + "/";
}

std::string LengthPrefixed(std::string_view text) {
  return std::to_string(text.size()) + ":" + std::string(text);
}

// The files a model is made of, found as MuJoCo 2.2.2's mj_loadXML finds them:
// - <include file=F> (MJCF only): the model's folder + F, for includes inside included files too
//   (2.2.2 does not resolve an include relative to the file that has it); F as written, an
//   absolute F only works for a model given without a folder, as in MuJoCo.
// - mesh, hfield and skin files: <compiler meshdir>; texture files (file, fileright, ... of
//   <texture>): <compiler texturedir>. Each through FullName, after dropping the folder part of
//   the file when <compiler strippath="true"> (the default for URDF). For each of these
//   attributes the last <compiler> that sets it counts, in document order with the includes in
//   place (measured on 2.2.2: two meshdirs, the second one is where the mesh is looked for).
// - URDF (<robot>): <mesh filename=F> of every link, <mujoco><compiler> for meshdir and strippath.
// Every file is read once, here; the model is compiled from these bytes (CompileFromSource).
// A referenced file that cannot be read is recorded as missing (MuJoCo says what it makes of
// that). XML that is not well formed, an element with a file attribute this walk does not know:
// Uncacheable (mj_loadXML then says what MuJoCo makes of it).
class ModelFiles {
 public:
  explicit ModelFiles(const std::string& xml_path)
      : xml_path_(xml_path), model_folder_(FolderOf(xml_path)) {}

  ModelSource Source() {
    ModelSource out;
    std::string bytes;
    if (!ReadFile(xml_path_, &bytes)) throw Uncacheable{xml_path_ + ": cannot be read"};
    Add("model", StripFolder(xml_path_), xml_path_, bytes, false);
    tinyxml2::XMLDocument doc;
    const tinyxml2::XMLElement* root = Parse(doc, bytes, xml_path_);
    if (strcasecmp(root->Value(), "mujoco") == 0) {
      Walk(root, false, 0);
    } else if (strcasecmp(root->Value(), "robot") == 0) {
      strippath_default_ = true;
      Walk(root, true, 0);
    } else {
      throw Uncacheable{xml_path_ + ": neither an MJCF <mujoco> nor a URDF <robot> model"};
    }
    const std::string meshdir = AsFolder(Setting("meshdir").value_or(""));
    const std::string texturedir = AsFolder(Setting("texturedir").value_or(""));
    bool strip = strippath_default_;
    if (const auto value = Setting("strippath")) {
      if (*value == "true") {
        strip = true;
      } else if (*value == "false") {
        strip = false;
      } else {
        throw Uncacheable{"<compiler strippath=\"" + *value + "\">: neither true nor false"};
      }
    }
    for (const Reference& ref : references_) {
      const std::string file = strip ? StripFolder(ref.name) : ref.name;
      const std::string path = FullName(model_folder_, ref.textures ? texturedir : meshdir, file);
      std::string data;
      const bool ok = ReadFile(path, &data);
      Add(ref.role, ref.name, path, std::move(data), !ok);
    }
    out.files = std::move(files_);
    std::string text = "urplan model identity 1\n";
    for (const ModelSourceFile& f : out.files) {
      text +=
          LengthPrefixed(f.role) + LengthPrefixed(f.role == "model" ? "" : f.name) +
          (f.missing ? std::string("missing") : std::to_string(f.bytes.size()) + ":" + f.sha256) +
          "\n";
    }
    out.identity = Sha256Hex(text);
    return out;
  }

 private:
  struct Reference {
    std::string role;  // "mesh.file", "texture.fileright", ...
    std::string name;  // as written
    bool textures = false;
  };

  static bool ReadFile(const std::string& path, std::string* bytes) {
    try {
      *bytes = ReadFileBytes(path);
      return true;
    } catch (const InputError&) {
      return false;
    }
  }

  const tinyxml2::XMLElement* Parse(tinyxml2::XMLDocument& doc, const std::string& bytes,
                                    const std::string& path) {
    doc.Parse(bytes.data(), bytes.size());
    if (doc.Error()) throw Uncacheable{path + ": not well-formed XML"};
    const tinyxml2::XMLElement* root = doc.RootElement();
    if (!root) throw Uncacheable{path + ": no root element"};
    return root;
  }

  void Add(const std::string& role, const std::string& name, const std::string& path,
           std::string bytes, bool missing) {
    ModelSourceFile f;
    f.role = role;
    f.name = name;
    f.path = path;
    f.missing = missing;
    if (!missing) {
      f.sha256 = Sha256Hex(bytes);
      f.bytes = std::move(bytes);
    }
    files_.push_back(std::move(f));
  }

  std::optional<std::string> Setting(const std::string& attribute) const {
    const auto it = settings_.find(attribute);
    if (it == settings_.end()) return std::nullopt;
    return it->second;
  }

  void Walk(const tinyxml2::XMLElement* element, bool urdf, int depth) {
    const std::string name = element->Value();
    if (!urdf && strcasecmp(name.c_str(), "include") == 0) {
      Include(element, depth);
      return;
    }
    if (name == "compiler") {
      for (const char* attribute : {"meshdir", "texturedir", "strippath"}) {
        if (const char* value = element->Attribute(attribute)) settings_[attribute] = value;
      }
    }
    for (const tinyxml2::XMLAttribute* a = element->FirstAttribute(); a; a = a->Next()) {
      const std::string attribute = a->Name();
      if (urdf) {
        if (name == "mesh" && attribute == "filename") {
          references_.push_back({"mesh.filename", a->Value(), false});
        }
        continue;
      }
      if (attribute.rfind("file", 0) != 0) continue;
      if (name == "mesh" || name == "hfield" || name == "skin") {
        references_.push_back({name + "." + attribute, a->Value(), false});
      } else if (name == "texture") {
        references_.push_back({name + "." + attribute, a->Value(), true});
      } else {
        throw Uncacheable{"<" + name + " " + attribute + "=...>: a file attribute of an element " +
                          "urplan does not know"};
      }
    }
    for (const tinyxml2::XMLElement* child = element->FirstChildElement(); child;
         child = child->NextSiblingElement()) {
      Walk(child, urdf, depth);
    }
  }

  void Include(const tinyxml2::XMLElement* element, int depth) {
    const char* file = element->Attribute("file");
    if (!file) throw Uncacheable{"an <include> without a file attribute"};
    if (depth >= kMaxIncludeDepth) throw Uncacheable{"includes nested too deep"};
    if (!included_.insert(file).second) throw Uncacheable{std::string(file) + ": included twice"};
    const std::string path = model_folder_ + file;
    std::string bytes;
    if (!ReadFile(path, &bytes)) {
      Add("include", file, path, "", true);
      return;
    }
    Add("include", file, path, bytes, false);
    // MuJoCo keeps the included root's children, not the root.
    auto doc = std::make_unique<tinyxml2::XMLDocument>();
    const tinyxml2::XMLElement* root = Parse(*doc, bytes, path);
    for (const tinyxml2::XMLElement* child = root->FirstChildElement(); child;
         child = child->NextSiblingElement()) {
      Walk(child, false, depth + 1);
    }
  }

  std::string xml_path_;
  std::string model_folder_;
  bool strippath_default_ = false;
  std::vector<ModelSourceFile> files_;
  std::vector<Reference> references_;
  std::map<std::string, std::string> settings_;
  std::set<std::string> included_;
};

// MuJoCo 2.2.2 knows a file of its VFS by its name without folders, in lower case
// (engine_vfs.c; measured: a VFS of "main.xml", "inc.xml" and "box.stl" compiles a model whose
// files are sub/inc.xml and meshes/Box.stl with none of them on disk).
std::string VfsName(const std::string& path) {
  std::string name = StripFolder(path);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

// mj_loadXML of the model from the bytes read (no file is read again: MuJoCo looks in the VFS
// first, and every file that could be read is there). The VFS's entries point at the source's
// bytes (no copy); it is freed here, not by mj_deleteVFS. Null with *error from MuJoCo.
ModelPtr CompileFromSource(const std::string& xml_path, const ModelSource& source,
                           std::string* error) {
  const std::unique_ptr<mjVFS, void (*)(void*)> vfs(
      static_cast<mjVFS*>(std::calloc(1, sizeof(mjVFS))), std::free);
  if (!vfs) throw std::bad_alloc();
  std::map<std::string, const ModelSourceFile*> names;
  for (const ModelSourceFile& f : source.files) {
    if (f.missing) continue;
    const std::string name = VfsName(f.path);
    const auto [it, added] = names.emplace(name, &f);
    if (!added) {
      if (it->second->sha256 == f.sha256) continue;  // the same bytes serve both
      throw InputError(xml_path + ": two different files of the model, " + it->second->path +
                       " and " + f.path + ", have the name '" + name +
                       "': MuJoCo 2.2.2 compiles a model from memory knowing each file by its "
                       "name alone (in lower case), so urplan cannot compile exactly the files it "
                       "read; rename one of them");
    }
    if (name.size() >= mjMAXVFSNAME || vfs->nfile >= mjMAXVFS ||
        f.bytes.size() > static_cast<std::size_t>(INT32_MAX)) {
      throw InputError(xml_path + ": " + f.path +
                       ": a file name or size, or a count of files, beyond MuJoCo's memory "
                       "file system");
    }
    const int k = vfs->nfile++;
    std::memcpy(vfs->filename[k], name.c_str(), name.size() + 1);
    vfs->filesize[k] = static_cast<int>(f.bytes.size());
    vfs->filedata[k] = const_cast<char*>(f.bytes.data());
  }
  char text[1024] = "";
  ModelPtr model(mj_loadXML(xml_path.c_str(), vfs.get(), text, sizeof text));
  if (!model && error) *error = text;
  return model;
}

void PutU32(std::string& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}
void PutU64(std::string& out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}
std::uint64_t GetLittleEndian(std::string_view bytes, std::size_t at, int count) {
  std::uint64_t value = 0;
  for (int i = count - 1; i >= 0; --i) {
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  }
  return value;
}

// An entry's file mapped into memory, read only, its pages mapped at once (MAP_POPULATE): on a
// virtual machine each page fault costs microseconds.
class EntryMapping {
 public:
  EntryMapping(int fd, std::size_t size) : size_(size) {
    void* p = mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    data_ = p == MAP_FAILED ? nullptr : static_cast<const char*>(p);
  }
  ~EntryMapping() {
    if (data_) munmap(const_cast<char*>(data_), size_);
  }
  EntryMapping(const EntryMapping&) = delete;
  EntryMapping& operator=(const EntryMapping&) = delete;
  const char* data() const { return data_; }

 private:
  std::size_t size_;
  const char* data_ = nullptr;
};

// mj_loadModel of a payload in memory. The VFS (about 2 MB in MuJoCo 2.2.2: 2000 names of 1000
// bytes) is calloc'd, which is what mj_defaultVFS gives (2.2.2's is a memset to zero) without
// writing its pages, and its one file points at the payload: the public struct's nfile, filename,
// filesize and filedata, as mj_makeEmptyFileVFS would fill them, but without MuJoCo's copy of the
// payload (a malloc, a memset and a memcpy of 2 MB). The VFS is freed here, not by
// mj_deleteVFS, which would free the payload.
ModelPtr ModelFromPayload(const char* payload, std::size_t size) {
  if (size == 0 || size > static_cast<std::size_t>(INT32_MAX)) return nullptr;
  const std::unique_ptr<mjVFS, void (*)(void*)> vfs(
      static_cast<mjVFS*>(std::calloc(1, sizeof(mjVFS))), std::free);
  if (!vfs) return nullptr;
  std::memcpy(vfs->filename[0], kVfsName, sizeof kVfsName);
  vfs->filesize[0] = static_cast<int>(size);
  vfs->filedata[0] = const_cast<char*>(payload);
  vfs->nfile = 1;
  try {
    return ModelPtr(mj_loadModel(kVfsName, vfs.get()));
  } catch (const MujocoError&) {
    return nullptr;
  }
}

// The model in an entry, or null with *problem saying what is wrong with it (empty when there is
// no entry).
ModelPtr ReadEntry(const std::string& entry, const std::string& key, const std::string& secret,
                   std::string* problem) {
  const int fd = open(entry.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno != ENOENT) *problem = std::string("unreadable entry (") + std::strerror(errno) + ")";
    return nullptr;
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { close(fd); }
  } closer{fd};
  struct stat info;
  if (fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    *problem = "unreadable entry (not a regular file)";
    return nullptr;
  }
  const auto file_size = static_cast<std::uint64_t>(info.st_size);
  if (file_size < kHeaderBytes) {
    *problem = "truncated entry (" + std::to_string(file_size) + " bytes, less than its " +
               std::to_string(kHeaderBytes) + "-byte header)";
    return nullptr;
  }
  // The file mapped whole (read only, populated at once): the header and the payload are read
  // from it, with no copy of the 2 MB into our memory. Entries are only ever replaced by a
  // rename, never truncated in place, so the mapping keeps its bytes.
  const EntryMapping mapping(fd, file_size);
  if (!mapping.data()) {
    *problem = "unreadable entry (it cannot be mapped)";
    return nullptr;
  }
  const std::string_view header(mapping.data(), kHeaderBytes);
  std::size_t at = 0;
  if (header.substr(0, sizeof kMagic) != std::string_view(kMagic, sizeof kMagic)) {
    *problem = "not a urplan model cache entry (bad magic)";
    return nullptr;
  }
  at += sizeof kMagic;
  const std::uint64_t format = GetLittleEndian(header, at, 4);
  at += 4;
  if (format != kEntryFormat) {
    *problem =
        "entry of format " + std::to_string(format) + ", not " + std::to_string(kEntryFormat);
    return nullptr;
  }
  if (header.substr(at, kHexDigits) != key) {
    *problem = "corrupt entry (its header has another key)";
    return nullptr;
  }
  at += kHexDigits;
  const std::uint64_t size = GetLittleEndian(header, at, 8);
  at += 8;
  const std::string mac(header.substr(at, kMacDigits));
  const std::uint64_t have = file_size - kHeaderBytes;
  if (have != size) {
    *problem = (have < size ? "truncated entry (" : "corrupt entry (") + std::to_string(have) +
               " payload bytes, its header says " + std::to_string(size) + ")";
    return nullptr;
  }
  if (size == 0 || size > static_cast<std::uint64_t>(INT32_MAX)) {
    *problem = "corrupt entry (a payload of " + std::to_string(size) + " bytes)";
    return nullptr;
  }
  const char* payload = mapping.data() + kHeaderBytes;
  if (EntryMac(header.substr(0, kMacCovers), std::string_view(payload, size), secret) != mac) {
    *problem =
        "an entry this user's urplan did not write, or damaged (its MAC does not match the "
        "user's cache key)";
    return nullptr;
  }
  ModelPtr model = ModelFromPayload(payload, size);
  if (!model) *problem = "MuJoCo cannot load the entry's model";
  return model;
}

// Header and payload; the payload is written by mj_saveModel in place.
std::string EntryBytes(const mjModel* m, const std::string& key, const std::string& secret) {
  const int size = mj_sizeModel(m);
  std::string out(kMagic, sizeof kMagic);
  PutU32(out, kEntryFormat);
  out += key;
  PutU64(out, static_cast<std::uint64_t>(size));
  const std::size_t digest_at = out.size();
  out.resize(kHeaderBytes + static_cast<std::size_t>(size));
  mj_saveModel(m, nullptr, out.data() + kHeaderBytes, size);
  out.replace(digest_at, kMacDigits,
              EntryMac(std::string_view(out).substr(0, kMacCovers),
                       std::string_view(out).substr(kHeaderBytes), secret));
  return out;
}

// Prints a note about the cache folder once per folder and process (a benchmark loads many
// models).
void NoteFolderOnce(const std::string& folder, const std::string& text) {
  static std::mutex mutex;
  static std::set<std::string> noted;
  const std::lock_guard<std::mutex> lock(mutex);
  if (noted.insert(folder).second) std::fprintf(stderr, "%s\n", text.c_str());
}

const char* Environment(const char* name) {
  const char* value = std::getenv(name);
  return value && *value ? value : nullptr;
}

// Why `folder` (an existing folder) is not one only this user can write, or "": it and each
// folder above it must be owned by this user or root and not writable by group or others,
// unless sticky (as /tmp is: no one can rename or remove another's folder there). The rule
// ssh applies to its own folder.
std::string Untrusted(const std::string& folder) {
  std::error_code ec;
  std::filesystem::path path = std::filesystem::absolute(folder, ec);
  if (ec) return "its path cannot be made absolute";
  const uid_t me = geteuid();
  bool leaf = true;
  for (std::filesystem::path p = path.lexically_normal();; p = p.parent_path()) {
    if (p.filename().empty() && p != p.root_path()) p = p.parent_path();
    struct stat info;
    if (stat(p.c_str(), &info) != 0) return p.string() + " cannot be read";
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(info.st_mode & 07777));
    if (leaf) {
      if (!S_ISDIR(info.st_mode)) return "it is not a folder";
      if (info.st_uid != me) {
        return "it belongs to another user (uid " + std::to_string(info.st_uid) + ")";
      }
      if (info.st_mode & (S_IWGRP | S_IWOTH)) {
        return "group or others may write it (mode " + std::string(mode) + ")";
      }
    } else if (info.st_uid != me && info.st_uid != 0) {
      return p.string() + " above it belongs to another user (uid " + std::to_string(info.st_uid) +
             ")";
    } else if ((info.st_mode & (S_IWGRP | S_IWOTH)) && !(info.st_mode & S_ISVTX)) {
      return p.string() + " above it may be written by group or others (mode " + mode + ")";
    }
    leaf = false;
    if (p == p.root_path() || p.parent_path() == p) break;
  }
  return "";
}

// Makes `folder` and the folders above it that are missing, the last one private (0700).
void MakePrivateFolder(const std::string& folder) {
  std::error_code ec;
  if (std::filesystem::is_directory(folder, ec)) return;
  const std::filesystem::path parent = std::filesystem::path(folder).parent_path();
  if (!parent.empty()) CreateFolder(parent.string());
  if (mkdir(folder.c_str(), 0700) != 0 && errno != EEXIST) {
    throw InputError(folder + ": cannot be made: " + std::strerror(errno));
  }
}

// Where the user's cache key lives: $XDG_CONFIG_HOME/urplan/cache.key (when absolute), else
// $HOME/.config/urplan/cache.key; empty when neither is set.
std::string SecretPath() {
  if (const char* xdg = Environment("XDG_CONFIG_HOME"); xdg && xdg[0] == '/') {
    return (std::filesystem::path(xdg) / "urplan" / "cache.key").string();
  }
  if (const char* home = Environment("HOME")) {
    return (std::filesystem::path(home) / ".config" / "urplan" / "cache.key").string();
  }
  return "";
}

// The user's secret for the entries' MAC: 32 random bytes in a file of their own (0600, in a
// folder only they can write), made on first use. Empty, with *why, when there is none to
// trust.
std::string CacheSecret(std::string* why) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string path = SecretPath();
  if (path.empty()) {
    *why = "no place for the cache key (neither XDG_CONFIG_HOME nor HOME is set)";
    return "";
  }
  const std::string folder = std::filesystem::path(path).parent_path().string();
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd >= 0) {
      struct stat info;
      std::string secret(kSecretBytes, '\0');
      const bool read_ok = fstat(fd, &info) == 0 && read(fd, secret.data(), kSecretBytes) ==
                                                        static_cast<ssize_t>(kSecretBytes);
      close(fd);
      if (!read_ok || info.st_size != static_cast<off_t>(kSecretBytes)) {
        *why = "the cache key " + path + " is not a " + std::to_string(kSecretBytes) +
               "-byte key (remove it: urplan makes a new one)";
        return "";
      }
      if (info.st_uid != geteuid() || (info.st_mode & 077)) {
        *why = "the cache key " + path + " may be read or written by others (chmod 600 it)";
        return "";
      }
      if (const std::string bad = Untrusted(folder); !bad.empty()) {
        *why = "the cache key's folder " + folder + ": " + bad;
        return "";
      }
      return secret;
    }
    if (errno != ENOENT) {
      *why = "the cache key " + path + " cannot be read (" + std::strerror(errno) + ")";
      return "";
    }
    // Made once: written to a private temporary, then linked into place (another process that
    // made one first wins, and both read that one).
    try {
      MakePrivateFolder(folder);
    } catch (const InputError& e) {
      *why = e.what();
      return "";
    }
    unsigned char bytes[kSecretBytes];
    randombytes_buf(bytes, sizeof bytes);
    std::string temporary = path + ".XXXXXX";
    const int out = mkstemp(temporary.data());
    if (out < 0) {
      *why = "the cache key " + path + " cannot be made (" + std::strerror(errno) + ")";
      return "";
    }
    const bool written = fchmod(out, 0600) == 0 &&
                         write(out, bytes, sizeof bytes) == static_cast<ssize_t>(sizeof bytes);
    close(out);
    if (!written || (link(temporary.c_str(), path.c_str()) != 0 && errno != EEXIST)) {
      unlink(temporary.c_str());
      *why = "the cache key " + path + " cannot be made (" + std::strerror(errno) + ")";
      return "";
    }
    unlink(temporary.c_str());
  }
  *why = "the cache key " + path + " cannot be made";
  return "";
}

// The cache's part of LoadModelCached: the entry of n.key when this user's, else `compile` and a
// new entry.
template <typename Compile>
ModelPtr LoadThroughCache(const std::string& xml_path, CacheNote& n, Compile compile) {
  n.outcome = CacheOutcome::kUncached;
  const std::string folder = ModelCacheFolder();
  if (folder.empty()) {
    n.message =
        "urplan: model cache: no folder for it (none of URPLAN_CACHE_DIR, XDG_CACHE_HOME, HOME is "
        "set); going on without the cache";
    NoteFolderOnce("", n.message);
    return compile();
  }
  const auto without = [&](const std::string& reason) {
    const std::string text = "urplan: model cache: " + reason +
                             "; going on without the cache (--no-cache or URPLAN_NO_CACHE=1 "
                             "turns it off, URPLAN_CACHE_DIR moves it)";
    NoteFolderOnce(folder, text);
    n.message = n.message.empty() ? text : n.message + "\n" + text;
    n.outcome = CacheOutcome::kUncached;
  };
  std::string why;
  const std::string secret = CacheSecret(&why);
  if (secret.empty()) {
    without(why);
    return compile();
  }
  std::error_code ec;
  const bool exists = std::filesystem::exists(folder, ec);
  if (exists) {
    if (const std::string bad = Untrusted(folder); !bad.empty()) {
      without(folder + ": " + bad + ": another user could write its entries");
      return compile();
    }
  }
  n.entry = (std::filesystem::path(folder) / (n.key + ".mjb")).string();
  std::string problem;
  if (exists) {
    if (ModelPtr cached = ReadEntry(n.entry, n.key, secret, &problem)) {
      n.outcome = CacheOutcome::kHit;
      return cached;
    }
  }
  if (!problem.empty()) {
    n.message = "urplan: model cache: " + n.entry + ": " + problem + "; compiling " + xml_path;
    std::fprintf(stderr, "%s\n", n.message.c_str());
    unlink(n.entry.c_str());
  }
  ModelPtr model = compile();
  if (!model) return model;
  try {
    MakePrivateFolder(folder);
    if (const std::string bad = Untrusted(folder); !bad.empty()) {
      without(folder + ": " + bad + ": another user could write its entries");
      return model;
    }
    // No fsync: a crash may lose an entry, never leave a partial one under its name, and a load
    // checks the payload's MAC anyway.
    WriteFrameAtomically(n.entry, EntryBytes(model.get(), n.key, secret));
    n.outcome = problem.empty() ? CacheOutcome::kMiss : CacheOutcome::kRebuilt;
  } catch (const InputError& e) {
    without(e.what());
  }
  return model;
}

}  // namespace

const char* CacheOutcomeName(CacheOutcome outcome) {
  switch (outcome) {
    case CacheOutcome::kOff:
      return "off";
    case CacheOutcome::kHit:
      return "hit";
    case CacheOutcome::kMiss:
      return "miss";
    case CacheOutcome::kRebuilt:
      return "rebuilt";
    case CacheOutcome::kUncached:
      return "uncached";
    case CacheOutcome::kFailed:
      return "failed";
  }
  return "?";
}

void SetModelCacheEnabled(bool enabled) { g_enabled = enabled; }

bool ModelCacheEnabled() {
  if (!g_enabled) return false;
  const char* off = Environment("URPLAN_NO_CACHE");
  return !off || std::string_view(off) == "0";
}

std::string ModelCacheFolder() {
  if (const char* dir = Environment("URPLAN_CACHE_DIR")) return dir;
  if (const char* xdg = Environment("XDG_CACHE_HOME"); xdg && xdg[0] == '/') {
    return (std::filesystem::path(xdg) / "urplan" / "models").string();
  }
  if (const char* home = Environment("HOME")) {
    return (std::filesystem::path(home) / ".cache" / "urplan" / "models").string();
  }
  return "";
}

ModelPtr CompileModelSource(const std::string& xml_path, const ModelSource& source,
                            std::string* error) {
  InstallMujocoHandlers();
  return CompileFromSource(xml_path, source, error);
}

ModelSource ReadModelSource(const std::string& xml_path, std::string* why) {
  try {
    return ModelFiles(xml_path).Source();
  } catch (const Uncacheable& e) {
    if (why) *why = e.why;
    return ModelSource();
  }
}

std::string ModelCacheKey(const ModelSource& source) {
  if (source.identity.empty()) return "";
  return Sha256Hex(std::string(kKeyFormat) + "\nmujoco " + std::to_string(mj_version()) +
                   " mjtNum " + std::to_string(sizeof(mjtNum)) + "\n" + source.identity + "\n");
}

std::string ModelCacheKey(const std::string& xml_path, std::string* why) {
  return ModelCacheKey(ReadModelSource(xml_path, why));
}

ModelIdentity IdentityOf(const ModelSource& source) {
  ModelIdentity out;
  out.sha256 = source.identity;
  for (const ModelSourceFile& f : source.files) {
    out.files.push_back({f.role, f.role == "model" ? "" : f.name, f.missing ? "" : f.sha256});
  }
  return out;
}

long ModelCacheCompileCount() { return g_compiles.load(); }

ModelPtr LoadModelCached(const std::string& xml_path, std::string* error, CacheNote* note,
                         ModelIdentity* identity) {
  InstallMujocoHandlers();
  CacheNote local;
  CacheNote& n = note ? *note : local;
  n = CacheNote();
  for (int attempt = 0;; ++attempt) {
    std::string why;
    const ModelSource source = ReadModelSource(xml_path, &why);
    if (source.identity.empty()) {
      // Not a model urplan can read as MuJoCo would: MuJoCo says why (it refuses every such
      // model measured). Should it compile one, its files are unknown, and nothing is bound to it.
      ++g_compiles;
      char text[1024] = "";
      ModelPtr model(mj_loadXML(xml_path.c_str(), nullptr, text, sizeof text));
      n.outcome = CacheOutcome::kFailed;
      if (!model) {
        if (error) *error = text;
        return nullptr;
      }
      throw InputError(xml_path +
                       ": urplan cannot tell exactly which files this model is made "
                       "of (" +
                       why + "), so no certificate could be bound to them");
    }
    if (identity) *identity = IdentityOf(source);
    n.key = ModelCacheKey(source);
    const auto compile = [&]() {
      ++g_compiles;
      ModelPtr model = CompileFromSource(xml_path, source, error);
      if (!model) n.outcome = CacheOutcome::kFailed;
      return model;
    };
    // A file that could not be read and can now: MuJoCo may have read it from disk, and the
    // identity says it was missing. Read everything again.
    const auto appeared = [&]() {
      for (const ModelSourceFile& f : source.files) {
        if (f.missing && access(f.path.c_str(), F_OK) == 0) return true;
      }
      return false;
    };
    ModelPtr model;
    if (!ModelCacheEnabled()) {
      n.outcome = CacheOutcome::kOff;
      model = compile();
    } else {
      model = LoadThroughCache(xml_path, n, compile);
    }
    if (model && appeared()) {
      if (attempt < 2) continue;
      throw InputError(xml_path + ": files of the model keep appearing while it is compiled");
    }
    return model;
  }
}

int ClearModelCache(const std::string& folder) {
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec)) return 0;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError(folder + ": not a folder (the model cache's folder)");
  }
  std::filesystem::directory_iterator it(folder, ec);
  if (ec) throw InputError(folder + ": cannot be read: " + ec.message());
  int removed = 0;
  std::vector<std::filesystem::path> doomed;
  for (; it != std::filesystem::directory_iterator(); it.increment(ec)) {
    if (ec) throw InputError(folder + ": cannot be read: " + ec.message());
    const std::string name = it->path().filename().string();
    // Only what the cache writes: <key>.mjb, and WriteFrameAtomically's .<key>.mjb.tmp.XXXXXX.
    const bool entry = name.size() == kHexDigits + 4 && name.substr(kHexDigits) == ".mjb" &&
                       IsHexKey(name.substr(0, kHexDigits));
    const bool temporary = name.size() > kHexDigits + 10 && name[0] == '.' &&
                           IsHexKey(name.substr(1, kHexDigits)) &&
                           name.compare(kHexDigits + 1, 9, ".mjb.tmp.") == 0;
    if (!entry && !temporary) continue;
    doomed.push_back(it->path());
    if (entry) ++removed;
  }
  for (const auto& path : doomed) {
    if (unlink(path.c_str()) != 0 && errno != ENOENT) {
      throw InputError(path.string() + ": cannot be removed: " + std::strerror(errno));
    }
  }
  return removed;
}

}  // namespace urplan
