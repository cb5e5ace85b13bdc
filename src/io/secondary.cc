#include "src/io/secondary.h"

#include <cstring>

namespace urplan::secondary {
namespace {

// Big-endian fields of a payload, each taken or a SecondaryError naming the message.
class Reader {
 public:
  Reader(const std::string& p, std::string what) : p_(p), what_(std::move(what)) {}
  std::string Take(std::size_t n) {
    if (p_.size() - pos_ < n) {
      throw SecondaryError("malformed " + what_ + ": it ends " +
                           std::to_string(n - (p_.size() - pos_)) + " bytes short");
    }
    std::string out = p_.substr(pos_, n);
    pos_ += n;
    return out;
  }
  std::uint64_t Unsigned(int bytes) {
    const std::string b = Take(static_cast<std::size_t>(bytes));
    std::uint64_t v = 0;
    for (const char c : b) v = (v << 8) | static_cast<unsigned char>(c);
    return v;
  }
  std::int32_t I32() { return static_cast<std::int32_t>(static_cast<std::uint32_t>(Unsigned(4))); }
  std::string Rest() { return Take(p_.size() - pos_); }

 private:
  const std::string& p_;
  std::string what_;
  std::size_t pos_ = 0;
};

std::string Printable(const std::string& s) {
  std::string out;
  for (const char c : s) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return out;
}

}  // namespace

std::optional<Package> TakePackage(std::string* buffer) {
  if (buffer->size() < 5) return std::nullopt;
  std::int64_t size = 0;
  for (int i = 0; i < 4; ++i) size = (size << 8) | static_cast<unsigned char>((*buffer)[i]);
  if (size >= (std::int64_t{1} << 31)) size -= std::int64_t{1} << 32;  // int32
  if (size < 5 || size > kMaxPackageSize) {
    throw SecondaryError("malformed secondary-interface package: its size field says " +
                         std::to_string(size) + " bytes (a package has 5 to " +
                         std::to_string(kMaxPackageSize) + ")");
  }
  if (buffer->size() < static_cast<std::size_t>(size)) return std::nullopt;
  Package p;
  p.type = static_cast<std::uint8_t>((*buffer)[4]);
  p.payload = buffer->substr(5, static_cast<std::size_t>(size) - 5);
  buffer->erase(0, static_cast<std::size_t>(size));
  return p;
}

std::optional<RobotMessage> ParseRobotMessage(const Package& package) {
  if (package.type != kRobotMessage) return std::nullopt;
  Reader r(package.payload, "robot message");
  RobotMessage m;
  m.timestamp = r.Unsigned(8);
  m.source = static_cast<std::int8_t>(r.Unsigned(1));
  m.type = static_cast<int>(r.Unsigned(1));
  switch (m.type) {
    case kRuntimeException:
      m.line = r.I32();
      m.column = r.I32();
      m.text = Printable(r.Rest());
      break;
    case kErrorCode:
      m.code = r.I32();
      m.argument = r.I32();
      m.level = r.I32();
      // uint32 data type, uint32 data (UR's client library, ErrorCodeMessage: data_type_ was a
      // uint8 in its 2020 layout and is a uint32 since; controllers write 4 bytes).
      m.data_type = static_cast<std::uint32_t>(r.Unsigned(4));
      m.data = static_cast<std::uint32_t>(r.Unsigned(4));
      m.text = Printable(r.Rest());
      break;
    case kKey:
      m.code = r.I32();
      m.argument = r.I32();
      m.title = Printable(r.Take(r.Unsigned(1)));
      m.text = Printable(r.Rest());
      break;
    case kSafetyMode:
      m.code = r.I32();
      m.argument = r.I32();
      m.safety_mode = static_cast<int>(r.Unsigned(1));
      r.Unsigned(4);  // report data type
      r.Unsigned(4);  // report data
      break;
    case kVersion:
      m.project = Printable(r.Take(r.Unsigned(1)));
      m.major = static_cast<int>(r.Unsigned(1));
      m.minor = static_cast<int>(r.Unsigned(1));
      m.bugfix = r.I32();
      m.build = r.I32();
      m.text = Printable(r.Rest());  // the build date
      break;
    default:
      m.text = Printable(r.Rest());
  }
  return m;
}

bool RobotMessage::IsCompileError() const {
  if (type != kRuntimeException) return false;
  return text.rfind("syntax_error", 0) == 0 || text.rfind("compile_error", 0) == 0;
}

std::string RobotMessage::Describe() const {
  switch (type) {
    case kRuntimeException:
      return std::string(IsCompileError() ? "compile error" : "runtime exception") + " at line " +
             std::to_string(line) + ", column " + std::to_string(column) + ": " + text;
    case kErrorCode: {
      static const char* const kLevels[] = {"debug", "info", "warning", "violation", "fault"};
      // UR's developer levels (128 + a level) are not reports of the robot's state.
      const std::string lv = level >= 0 && level <= 4 ? kLevels[level]
                             : level >= 128 && level <= 132
                                 ? std::string("developer ") + kLevels[level - 128]
                                 : "level " + std::to_string(level);
      return "error C" + std::to_string(code) + "A" + std::to_string(argument) + " (" + lv + ")" +
             (text.empty() ? "" : ": " + text);
    }
    case kKey:
      return "key message C" + std::to_string(code) + "A" + std::to_string(argument) + " " + title +
             (text.empty() ? "" : ": " + text);
    case kSafetyMode:
      return "safety mode message C" + std::to_string(code) + "A" + std::to_string(argument) +
             ", safety mode " + std::to_string(safety_mode);
    case kVersion:
      return "version " + project + " " + std::to_string(major) + "." + std::to_string(minor) +
             "." + std::to_string(bugfix) + "." + std::to_string(build);
    default:
      return "message (type " + std::to_string(type) + "): " + text;
  }
}

}  // namespace urplan::secondary
