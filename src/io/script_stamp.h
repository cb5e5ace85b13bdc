// The verification stamp of an exported program: a header comment
//   # urplan-stamp: <SHA-256 of the program text without this line>
// The text it covers includes the header's "scene_sha256:" line, so the stamp binds the
// program's body to the scene it was verified in. Any edit (a joint value, a parameter, a line
// added or removed, the recorded scene) breaks it. It guards against edits and accidents, not
// against someone who recomputes it: it is a checksum, not a signature.
#pragma once

#include <string>
#include <string_view>

namespace urplan {

inline constexpr std::string_view kStampComment = "# urplan-stamp: ";
inline constexpr std::string_view kSceneShaComment = "# scene_sha256: ";

// The stamp of a text that has no stamp line.
std::string ProgramStamp(std::string_view text_without_stamp);

// Inserts the stamp line for `text` (which has none) after the line that starts with
// `after_prefix` (trimmed of indentation), with that line's indentation.
std::string InsertStamp(const std::string& text, std::string_view after_prefix);

struct StampCheck {
  enum class Status { kValid, kInvalid, kAbsent } status = Status::kAbsent;
  std::string stamp;         // as written in the file
  std::string expected;      // as computed from the text
  std::string scene_sha256;  // from the header's scene_sha256 line ("" when none)
  int stamp_lines = 0;       // how many stamp lines the text has (more than one: invalid)
};

StampCheck CheckStamp(std::string_view text);
const char* StampStatusName(StampCheck::Status status);

}  // namespace urplan
