// The verification stamp of an exported program: a header comment
//   # urplan-stamp: <SHA-256 of the program text without this line>
// The text it covers includes the header's "scene_identity:" line and one "scene_file:" line per
// file of the model (src/model/model_cache.h), so the stamp binds the program's body to the
// exact files it was verified in. Any edit (a joint value, a parameter, a line
// added or removed, the recorded scene) breaks it. It guards against edits and accidents, not
// against someone who recomputes it: it is a checksum, not a signature.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "src/model/model_cache.h"

namespace urplan {

inline constexpr std::string_view kStampComment = "# urplan-stamp: ";
// Before the model identity, programs named the top file's SHA-256 alone: refused as stale.
inline constexpr std::string_view kSceneShaComment = "# scene_sha256: ";
inline constexpr std::string_view kSceneIdentityComment = "# scene_identity: ";
// "# scene_file: <sha256 or missing> <role> <name as written>" ("(model)" for the model file).
inline constexpr std::string_view kSceneFileComment = "# scene_file: ";

// The header comments (without "# ") that record a model's identity.
std::vector<std::string> IdentityComments(const ModelIdentity& identity);

// The stamp of a text that has no stamp line.
std::string ProgramStamp(std::string_view text_without_stamp);

// Inserts the stamp line for `text` (which has none) after the line that starts with
// `after_prefix` (trimmed of indentation), with that line's indentation.
std::string InsertStamp(const std::string& text, std::string_view after_prefix);

struct StampCheck {
  enum class Status { kValid, kInvalid, kAbsent } status = Status::kAbsent;
  std::string stamp;         // as written in the file
  std::string expected;      // as computed from the text
  std::string scene_sha256;  // a stale program's scene_sha256 line ("" when none)
  ModelIdentity scene;       // from the scene_identity and scene_file lines (sha256 "" if none)
  int stamp_lines = 0;       // how many stamp lines the text has (more than one: invalid)
};

StampCheck CheckStamp(std::string_view text);

// "" when the program's recorded scene is `scene`; otherwise why not, naming each file that
// differs (`scene_path` names the model file), or that the program is stale (stamped with the
// top file's SHA-256 only) or records no scene.
std::string SceneMismatch(const StampCheck& stamp, const ModelIdentity& scene,
                          const std::string& scene_path);
const char* StampStatusName(StampCheck::Status status);

}  // namespace urplan
