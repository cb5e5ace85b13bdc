#include "src/io/script_stamp.h"

#include <stdexcept>

#include "src/platform/sha256.h"

namespace urplan {
namespace {

constexpr std::string_view kStampDomain = "urplan-stamp-v1\n";

std::string_view Trimmed(std::string_view line) {
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  return line;
}

// Calls f(line_without_newline, begin, end_including_newline) for every line.
template <typename F>
void ForEachLine(std::string_view text, F f) {
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    const std::size_t next = end == std::string_view::npos ? text.size() : end + 1;
    if (end == std::string_view::npos) end = text.size();
    f(text.substr(begin, end - begin), begin, next);
    begin = next;
  }
}

}  // namespace

std::string ProgramStamp(std::string_view text_without_stamp) {
  std::string bytes(kStampDomain);
  bytes += text_without_stamp;
  return Sha256Hex(bytes);
}

std::string InsertStamp(const std::string& text, std::string_view after_prefix) {
  const std::string stamp = ProgramStamp(text);
  std::string out;
  bool inserted = false;
  ForEachLine(text, [&](std::string_view line, std::size_t begin, std::size_t next) {
    out.append(text, begin, next - begin);
    if (!inserted && Trimmed(line).substr(0, after_prefix.size()) == after_prefix) {
      const std::size_t indent = line.find_first_not_of(" \t");
      out += std::string(line.substr(0, indent == std::string_view::npos ? 0 : indent)) +
             std::string(kStampComment) + stamp + "\n";
      inserted = true;
    }
  });
  if (!inserted) throw std::logic_error("InsertStamp: no line starts with the given prefix");
  return out;
}

StampCheck CheckStamp(std::string_view text) {
  StampCheck check;
  std::string rest;
  ForEachLine(text, [&](std::string_view line, std::size_t begin, std::size_t next) {
    const std::string_view t = Trimmed(line);
    if (t.substr(0, kStampComment.size()) == kStampComment) {
      ++check.stamp_lines;
      check.stamp = std::string(t.substr(kStampComment.size()));
      return;  // the stamp line is not part of what it covers
    }
    if (t.substr(0, kSceneShaComment.size()) == kSceneShaComment && check.scene_sha256.empty()) {
      check.scene_sha256 = std::string(t.substr(kSceneShaComment.size()));
    }
    if (t.substr(0, kSceneIdentityComment.size()) == kSceneIdentityComment &&
        check.scene.sha256.empty()) {
      check.scene.sha256 = std::string(t.substr(kSceneIdentityComment.size()));
    }
    if (t.substr(0, kSceneFileComment.size()) == kSceneFileComment) {
      const std::string_view rest = t.substr(kSceneFileComment.size());
      const std::size_t a = rest.find(' ');
      const std::size_t b = a == std::string_view::npos ? a : rest.find(' ', a + 1);
      if (b != std::string_view::npos) {
        ModelIdentity::File f;
        const std::string_view sha = rest.substr(0, a);
        f.sha256 = sha == "missing" ? "" : std::string(sha);
        f.role = std::string(rest.substr(a + 1, b - a - 1));
        const std::string_view name = rest.substr(b + 1);
        f.name = name == "(model)" ? "" : std::string(name);
        check.scene.files.push_back(f);
      }
    }
    rest.append(text.substr(begin, next - begin));
  });
  if (check.stamp_lines == 0) return check;
  check.expected = ProgramStamp(rest);
  check.status = check.stamp_lines == 1 && check.stamp == check.expected
                     ? StampCheck::Status::kValid
                     : StampCheck::Status::kInvalid;
  return check;
}

std::vector<std::string> IdentityComments(const ModelIdentity& identity) {
  std::vector<std::string> out = {std::string(kSceneIdentityComment.substr(2)) + identity.sha256};
  for (const ModelIdentity::File& f : identity.files) {
    out.push_back(std::string(kSceneFileComment.substr(2)) +
                  (f.sha256.empty() ? "missing" : f.sha256) + " " + f.role + " " +
                  (f.name.empty() ? "(model)" : f.name));
  }
  return out;
}

std::string SceneMismatch(const StampCheck& stamp, const ModelIdentity& scene,
                          const std::string& scene_path) {
  if (stamp.scene.sha256.empty()) {
    if (!stamp.scene_sha256.empty()) {
      return "it was exported by an older urplan, whose stamp (scene_sha256) covers the scene's "
             "top file only, not its includes and meshes: export it again";
    }
    return "it records no scene it was verified in (export it with urplan)";
  }
  if (stamp.scene.sha256 == scene.sha256) return "";
  auto label = [&](const ModelIdentity::File& f) {
    return f.name.empty() ? scene_path + " (the model file)" : f.role + " '" + f.name + "'";
  };
  auto find = [](const std::vector<ModelIdentity::File>& files, const ModelIdentity::File& f) {
    for (const ModelIdentity::File& g : files) {
      if (g.role == f.role && g.name == f.name) return &g;
    }
    return static_cast<const ModelIdentity::File*>(nullptr);
  };
  std::vector<std::string> diffs;
  for (const ModelIdentity::File& f : scene.files) {
    const ModelIdentity::File* was = find(stamp.scene.files, f);
    if (!was) {
      diffs.push_back(label(f) + " is new");
    } else if (was->sha256 != f.sha256) {
      diffs.push_back(label(f) + (f.sha256.empty() ? " is missing now" : " differs"));
    }
  }
  for (const ModelIdentity::File& f : stamp.scene.files) {
    if (!find(scene.files, f)) diffs.push_back(label(f) + " is no longer part of it");
  }
  std::string text = "it was verified in another scene (identity " + stamp.scene.sha256 +
                     ", this one's is " + scene.sha256 + ")";
  if (!diffs.empty()) {
    text += ": ";
    for (std::size_t i = 0; i < diffs.size(); ++i) text += (i ? "; " : "") + diffs[i];
  }
  return text;
}

const char* StampStatusName(StampCheck::Status status) {
  switch (status) {
    case StampCheck::Status::kValid:
      return "valid";
    case StampCheck::Status::kInvalid:
      return "invalid";
    case StampCheck::Status::kAbsent:
      break;
  }
  return "absent";
}

}  // namespace urplan
