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
    rest.append(text.substr(begin, next - begin));
  });
  if (check.stamp_lines == 0) return check;
  check.expected = ProgramStamp(rest);
  check.status = check.stamp_lines == 1 && check.stamp == check.expected
                     ? StampCheck::Status::kValid
                     : StampCheck::Status::kInvalid;
  return check;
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
