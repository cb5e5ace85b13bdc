// The UR controller's secondary interface (TCP port 30002): what it says back while urplan's
// program runs. Every package is int32 size (the whole package, header included), uint8 type,
// payload, big-endian. Robot messages (type 20) carry uint64 timestamp, uint8 source, uint8
// message type, then the message: text (0), version (3), safety mode (5), error code (6: int32
// code, int32 argument, int32 report level, uint32 data type, uint32 data, text), key (7),
// runtime exception (10: int32 line, int32 column, text). Robot state (16) and the other
// packages are skipped. The layouts are those of UR's client library
// (Universal_Robots_Client_Library, include/ur_client_library/primary/); the code is urplan's.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "src/platform/socket.h"

namespace urplan::secondary {

inline constexpr int kDefaultPort = 30002;
// Larger than any package a controller sends (robot state is ~1.3 kB): a size beyond it is a
// stream out of step, not a package to wait for.
inline constexpr std::int64_t kMaxPackageSize = 1 << 20;

enum PackageType : std::uint8_t {
  kRobotState = 16,
  kRobotMessage = 20,
  kProgramState = 25,
};

enum MessageType : std::uint8_t {
  kText = 0,
  kProgramLabel = 1,
  kVersion = 3,
  kSafetyMode = 5,
  kErrorCode = 6,
  kKey = 7,
  kRequestValue = 9,
  kRuntimeException = 10,
};

class SecondaryError : public NetworkError {
 public:
  using NetworkError::NetworkError;
};

struct Package {
  std::uint8_t type = 0;
  std::string payload;
};

// The first complete package at the front of `buffer`, removed from it; nullopt while the buffer
// holds only part of one. SecondaryError for a size below the 5-byte header or above
// kMaxPackageSize.
std::optional<Package> TakePackage(std::string* buffer);

struct RobotMessage {
  std::uint64_t timestamp = 0;
  int source = 0;
  int type = 0;      // MessageType
  std::string text;  // every kind's text (printable characters only)
  int line = 0;      // runtime exception
  int column = 0;    // runtime exception
  int code = 0;      // error code, key, safety mode
  int argument = 0;  // error code, key, safety mode
  // Error code: 0 debug, 1 info, 2 warning, 3 violation, 4 fault; 128-132 the same at UR's
  // developer level (URCL's ReportLevel DEVL_*), which are not faults.
  int level = 0;
  std::uint32_t data_type = 0, data = 0;            // error code
  int safety_mode = 0;                              // safety mode message
  std::string title;                                // key message
  int major = 0, minor = 0, bugfix = 0, build = 0;  // version message
  std::string project;                              // version message

  bool IsRuntimeException() const { return type == kRuntimeException; }
  // A runtime exception that reports a program the controller could not compile (its text says
  // "syntax_error..." or "compile_error...").
  bool IsCompileError() const;
  // An error code of level violation or fault (not the developer levels above them).
  bool IsFault() const { return type == kErrorCode && (level == 3 || level == 4); }
  // One line: "runtime exception at line 5, column 3: ...", "error C153A0 (fault): ...".
  std::string Describe() const;
};

// The robot message a package holds; nullopt for a package of another type. SecondaryError for a
// robot message shorter than its layout.
std::optional<RobotMessage> ParseRobotMessage(const Package& package);

}  // namespace urplan::secondary
