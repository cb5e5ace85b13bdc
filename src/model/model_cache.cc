#include "src/model/model_cache.h"

#include <fcntl.h>
#include <mujoco/mujoco.h>
#include <strings.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <atomic>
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

// xxHash (libxxhash-dev) as a header: no library to load.
#define XXH_INLINE_ALL
#include <xxhash.h>

namespace urplan {
namespace {

// What the key is made of begins with this: a change of the entry's layout or of how files are
// found changes it, so entries of an older urplan are never read as current.
constexpr char kKeyFormat[] = "urplan model cache 2";
// The entry's header: magic, format, key (64 hex digits), payload size, the payload's XXH3-128
// checksum (32 hex digits). The key is a SHA-256 of the model's files (what decides which model
// this is); the checksum only catches a damaged or truncated payload, at some 20 GB/s where a
// SHA-256 of the 2 MB payload was a quarter of a warm command (libmd, ~330 MB/s).
constexpr char kMagic[8] = {'u', 'r', 'p', 'l', 'M', 'J', 'B', '\n'};
constexpr std::uint32_t kEntryFormat = 2;
constexpr std::size_t kHexDigits = 64;
constexpr std::size_t kChecksumDigits = 32;
constexpr std::size_t kHeaderBytes = sizeof kMagic + 4 + kHexDigits + 8 + kChecksumDigits;

// The payload's checksum, as hex.
std::string PayloadChecksum(std::string_view bytes) {
  const XXH128_hash_t h = XXH3_128bits(bytes.data(), bytes.size());
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (const std::uint64_t word : {h.high64, h.low64}) {
    for (int shift = 60; shift >= 0; shift -= 4) out += kHex[(word >> shift) & 15];
  }
  return out;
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
//   the file when <compiler strippath="true"> (the default for URDF). The <compiler> that counts
//   is the last one in the model with its includes; two that disagree on one of these attributes
//   make the model uncached (a rule this walk would need to get exactly right).
// - URDF (<robot>): <mesh filename=F> of every link, <mujoco><compiler> for meshdir and strippath.
// A file that cannot be read, an element with a file attribute this walk does not know, XML that
// is not well formed: Uncacheable (mj_loadXML then says what MuJoCo makes of it).
class ModelFiles {
 public:
  explicit ModelFiles(const std::string& xml_path)
      : xml_path_(xml_path), model_folder_(FolderOf(xml_path)) {}

  // The key: kKeyFormat, MuJoCo's version, then each file's role, name as written, size and
  // SHA-256, the model file first.
  std::string Key() {
    const std::string bytes = Read(xml_path_);
    Add("model", "", bytes);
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
      Add(ref.role, ref.name, Read(path));
    }
    std::string text = std::string(kKeyFormat) + "\nmujoco " + std::to_string(mj_version()) +
                       " mjtNum " + std::to_string(sizeof(mjtNum)) + "\n";
    for (const std::string& part : parts_) text += part;
    return Sha256Hex(text);
  }

 private:
  struct Reference {
    std::string role;  // "mesh.file", "texture.fileright", ...
    std::string name;  // as written
    bool textures = false;
  };

  std::string Read(const std::string& path) {
    try {
      return ReadFileBytes(path);
    } catch (const InputError& e) {
      throw Uncacheable{e.what()};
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

  void Add(const std::string& role, const std::string& name, const std::string& bytes) {
    parts_.push_back(LengthPrefixed(role) + LengthPrefixed(name) + std::to_string(bytes.size()) +
                     ":" + Sha256Hex(bytes) + "\n");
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
        const char* value = element->Attribute(attribute);
        if (!value) continue;
        const auto [it, added] = settings_.emplace(attribute, value);
        if (!added && it->second != value) {
          throw Uncacheable{std::string("two <compiler> elements with different ") + attribute +
                            " (\"" + it->second + "\", \"" + value + "\")"};
        }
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
                          "the model cache does not know"};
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
    const std::string bytes = Read(path);
    Add("include", file, bytes);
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
  std::vector<std::string> parts_;
  std::vector<Reference> references_;
  std::map<std::string, std::string> settings_;
  std::set<std::string> included_;
};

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
ModelPtr ReadEntry(const std::string& entry, const std::string& key, std::string* problem) {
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
  const std::string digest(header.substr(at, kChecksumDigits));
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
  if (PayloadChecksum(std::string_view(payload, size)) != digest) {
    *problem = "corrupt entry (payload checksum mismatch)";
    return nullptr;
  }
  ModelPtr model = ModelFromPayload(payload, size);
  if (!model) *problem = "MuJoCo cannot load the entry's model";
  return model;
}

// Header and payload; the payload is written by mj_saveModel in place.
std::string EntryBytes(const mjModel* m, const std::string& key) {
  const int size = mj_sizeModel(m);
  std::string out(kMagic, sizeof kMagic);
  PutU32(out, kEntryFormat);
  out += key;
  PutU64(out, static_cast<std::uint64_t>(size));
  const std::size_t digest_at = out.size();
  out.resize(kHeaderBytes + static_cast<std::size_t>(size));
  mj_saveModel(m, nullptr, out.data() + kHeaderBytes, size);
  out.replace(digest_at, kChecksumDigits,
              PayloadChecksum(std::string_view(out).substr(kHeaderBytes)));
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

std::string ModelCacheKey(const std::string& xml_path, std::string* why) {
  try {
    return ModelFiles(xml_path).Key();
  } catch (const Uncacheable& e) {
    if (why) *why = e.why;
    return "";
  }
}

long ModelCacheCompileCount() { return g_compiles.load(); }

ModelPtr LoadModelCached(const std::string& xml_path, std::string* error, CacheNote* note) {
  InstallMujocoHandlers();
  CacheNote local;
  CacheNote& n = note ? *note : local;
  n = CacheNote();
  const auto compile = [&]() {
    ++g_compiles;
    char text[1024] = "";
    ModelPtr model(mj_loadXML(xml_path.c_str(), nullptr, text, sizeof text));
    if (!model) {
      if (error) *error = text;
      n.outcome = CacheOutcome::kFailed;
    }
    return model;
  };
  if (!ModelCacheEnabled()) {
    n.outcome = CacheOutcome::kOff;
    return compile();
  }
  n.outcome = CacheOutcome::kUncached;
  n.key = ModelCacheKey(xml_path, &n.message);
  if (n.key.empty()) return compile();
  const std::string folder = ModelCacheFolder();
  if (folder.empty()) {
    n.message =
        "urplan: model cache: no folder for it (none of URPLAN_CACHE_DIR, XDG_CACHE_HOME, HOME is "
        "set); going on without the cache";
    NoteFolderOnce("", n.message);
    return compile();
  }
  n.entry = (std::filesystem::path(folder) / (n.key + ".mjb")).string();

  std::string problem;
  if (ModelPtr cached = ReadEntry(n.entry, n.key, &problem)) {
    n.outcome = CacheOutcome::kHit;
    return cached;
  }
  if (!problem.empty()) {
    n.message = "urplan: model cache: " + n.entry + ": " + problem + "; compiling " + xml_path;
    std::fprintf(stderr, "%s\n", n.message.c_str());
    unlink(n.entry.c_str());
  }
  ModelPtr model = compile();
  if (!model) return model;
  try {
    CreateFolder(folder);
    // No fsync: a crash may lose an entry, never leave a partial one under its name, and a load
    // checks the payload's hash anyway.
    WriteFrameAtomically(n.entry, EntryBytes(model.get(), n.key));
    n.outcome = problem.empty() ? CacheOutcome::kMiss : CacheOutcome::kRebuilt;
  } catch (const InputError& e) {
    const std::string text = "urplan: model cache: " + std::string(e.what()) +
                             "; going on without the cache (--no-cache or URPLAN_NO_CACHE=1 "
                             "turns it off, URPLAN_CACHE_DIR moves it)";
    NoteFolderOnce(folder, text);
    n.message = n.message.empty() ? text : n.message + "\n" + text;
    n.outcome = CacheOutcome::kUncached;
  }
  return model;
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
