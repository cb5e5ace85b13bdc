// A model's identity and a cache of compiled models.
//
// Identity: every file a model is made of (the model file, each <include>, mesh, hfield, skin and
// texture file, a URDF's mesh filenames), found as MuJoCo 2.2.2 finds them (model_cache.cc says
// how), is read once; the SHA-256 over their roles, names as written and contents is the
// model's identity, and the model is compiled from exactly those bytes (MuJoCo's VFS), so no
// file is read twice. The identity is what a certificate is bound to: the cache's key, the
// `verify` report's scene, the exported program's stamp, what `send --scene` and `task verify`
// compare.
//
// Cache: entries live in ModelCacheFolder(), one file <key>.mjb each: a header (magic, format,
// key, payload size, a MAC) and the bytes of mj_saveModel. The key is a SHA-256 of the cache's
// format, MuJoCo's version and the identity. The MAC is a keyed BLAKE2b of the header and payload
// with the user's secret ($XDG_CONFIG_HOME/urplan/cache.key or ~/.config/urplan/cache.key, 32
// random bytes made 0600 on first use): an entry someone else wrote does not match it and is
// compiled again, with a note. A folder that group or others may write (or one of another
// user, or under such a folder without the sticky bit) is not used at all, with a note, as ssh
// treats its own folder. The cache never fails a load: a folder that cannot be written gives a
// note and the compiled model.
#pragma once

#include <string>
#include <vector>

#include "src/model/mujoco_ptr.h"

namespace urplan {

// What LoadModelCached did.
enum class CacheOutcome {
  kOff,       // the cache is off (SetModelCacheEnabled(false) or URPLAN_NO_CACHE): compiled
  kHit,       // loaded from the entry; MuJoCo's XML compiler did not run
  kMiss,      // no entry: compiled, and the entry written
  kRebuilt,   // an entry that failed a check (a note says which): compiled and rewritten
  kUncached,  // compiled without the cache: a referenced file that cannot be read or placed,
              // or a cache folder that cannot be made or written (a note says so)
  kFailed,    // MuJoCo cannot compile the model (the error says why)
};

// "off", "hit", "miss", "rebuilt", "uncached", "failed".
const char* CacheOutcomeName(CacheOutcome outcome);

struct CacheNote {
  CacheOutcome outcome = CacheOutcome::kOff;
  std::string key;    // the model's key (hex), empty when none was made
  std::string entry;  // the entry's path, empty when there is none
  // Why the cache was not used (a missing referenced file, conflicting <compiler> directories), or
  // the note printed on stderr; empty for a hit or a plain miss.
  std::string message;
};

// Process-wide switch (on by default); URPLAN_NO_CACHE set to anything but "" or "0" turns the
// cache off whatever this says.
void SetModelCacheEnabled(bool enabled);
bool ModelCacheEnabled();

// The folder of entries: $URPLAN_CACHE_DIR when set, else $XDG_CACHE_HOME/urplan/models (when that
// is an absolute path), else $HOME/.cache/urplan/models; empty when none of them is set.
std::string ModelCacheFolder();

// One file of a model, as read.
struct ModelSourceFile {
  std::string role;      // "model", "include", "mesh.file", "texture.fileright", "mesh.filename"...
  std::string name;      // as written in the model (the model file's own name for "model")
  std::string path;      // where it was read
  std::string bytes;     // its contents (empty when missing)
  std::string sha256;    // hex; empty when missing
  bool missing = false;  // it could not be read (MuJoCo's compile says what that means)
};

// Every file of a model, read once, and the identity over them.
struct ModelSource {
  std::string identity;  // hex SHA-256; empty when the files cannot be found as MuJoCo would
  std::vector<ModelSourceFile> files;  // the model file first
};

// A model's identity without the bytes: what a stamp records and a mismatch names.
struct ModelIdentity {
  struct File {
    std::string role;
    std::string name;    // as written ("" for the model file: moving a folder keeps the identity)
    std::string sha256;  // "" when the file was missing
  };
  std::string sha256;
  std::vector<File> files;
};

// Reads every file of the model. Empty identity, with *why, for a model whose files cannot be
// found as MuJoCo would (XML that is not well formed, an unknown file attribute).
ModelSource ReadModelSource(const std::string& xml_path, std::string* why = nullptr);
ModelIdentity IdentityOf(const ModelSource& source);

// The model compiled from exactly `source`'s bytes (MuJoCo's VFS; nothing is read from disk
// that `source` has). Null with *error from MuJoCo. Throws InputError for two different files
// that the VFS would know by one name.
ModelPtr CompileModelSource(const std::string& xml_path, const ModelSource& source,
                            std::string* error);

// The cache key of a model; empty, with *why set, when its files cannot be found.
std::string ModelCacheKey(const std::string& xml_path, std::string* why = nullptr);
std::string ModelCacheKey(const ModelSource& source);

// The compiled model of an MJCF or URDF file, from exactly the bytes of its identity: from the
// cache when it has this user's entry, else compiled from the bytes (and then stored). Null when
// MuJoCo cannot compile it: *error is MuJoCo's message. *identity receives the model's identity.
// Throws InputError for a model MuJoCo compiles but whose files urplan cannot find, and for
// two different files that MuJoCo's memory file system would know by one name.
ModelPtr LoadModelCached(const std::string& xml_path, std::string* error, CacheNote* note = nullptr,
                         ModelIdentity* identity = nullptr);

// How many times LoadModelCached has run MuJoCo's XML compiler in this process.
long ModelCacheCompileCount();

// Removes the entries of `folder` (and temporaries left by writers that were killed); returns how
// many entries it removed (0 when the folder does not exist). Throws InputError naming the folder
// or an entry when one cannot be removed.
int ClearModelCache(const std::string& folder);

}  // namespace urplan
