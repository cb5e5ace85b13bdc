// A cache of compiled models: MuJoCo's binary model (MJB) of each MJCF or URDF file urplan has
// compiled, so that the next command loads the model in a fraction of a millisecond instead of
// running MuJoCo's XML compiler (tens of milliseconds for a scene).
//
// An entry's key is the SHA-256 of the cache's format, MuJoCo's version and every file the model
// is made of: the model file's bytes, and the name (as written) and bytes of each file it includes
// or references (<include file>, mesh, hfield, skin and texture files, a URDF's mesh filenames),
// found as MuJoCo 2.2.2 finds them (model_cache.cc says how). A changed file gives a new key.
// Entries live in ModelCacheFolder(), one file <key>.mjb each: a header (magic, format, key,
// payload size, the payload's SHA-256) and the bytes of mj_saveModel. A load checks all of the
// header before MuJoCo sees the bytes; an entry that fails a check is compiled again and
// rewritten, with a note on stderr. The cache never fails a load: a folder that cannot be written
// gives a note and the compiled model.
#pragma once

#include <string>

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

// The key of a model file; empty, with *why set, when a file it is made of cannot be read or the
// model's references cannot be placed as MuJoCo would (the model is then compiled uncached).
std::string ModelCacheKey(const std::string& xml_path, std::string* why = nullptr);

// The compiled model of an MJCF or URDF file, from the cache when it has it, else from
// mj_loadXML (and then stored). Null when MuJoCo cannot compile it: *error is MuJoCo's message.
ModelPtr LoadModelCached(const std::string& xml_path, std::string* error,
                         CacheNote* note = nullptr);

// How many times LoadModelCached has run MuJoCo's XML compiler in this process.
long ModelCacheCompileCount();

// Removes the entries of `folder` (and temporaries left by writers that were killed); returns how
// many entries it removed (0 when the folder does not exist). Throws InputError naming the folder
// or an entry when one cannot be removed.
int ClearModelCache(const std::string& folder);

}  // namespace urplan
