// A client of the UR controller's Real-Time Data Exchange (RTDE, TCP port 30004, protocol
// version 2) that reads the arm's state once: request the protocol version, read the controller
// version, set up the outputs actual_q and actual_TCP_pose, start, take one data package, pause.
// Every package is uint16 size (the whole package), uint8 type, payload; every field big-endian.
// Text messages (M) may come at any time and are kept. Whatever else the controller says that is
// not that session (a malformed or truncated package, a refused version, an unknown output, a
// non-finite value, an early close, silence past the deadline) is an RtdeError.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "src/core/types.h"
#include "src/platform/socket.h"

namespace urplan::rtde {

inline constexpr int kDefaultPort = 30004;
inline constexpr std::uint16_t kProtocolVersion = 2;
inline constexpr double kOutputFrequency = 10.0;  // Hz: one package is all we need
inline constexpr const char* kOutputs =
    "actual_q,actual_TCP_pose,runtime_state,robot_mode,safety_mode";

enum Type : std::uint8_t {
  kRequestProtocolVersion = 'V',  // 86
  kGetControllerVersion = 'v',    // 118
  kTextMessage = 'M',             // 77
  kDataPackage = 'U',             // 85
  kSetupOutputs = 'O',            // 79
  kStart = 'S',                   // 83
  kPause = 'P',                   // 80
};

class RtdeError : public NetworkError {
 public:
  using NetworkError::NetworkError;
};

struct Package {
  std::uint8_t type = 0;
  std::string payload;
};

// A package's bytes: size, type, payload.
std::string Encode(std::uint8_t type, std::string_view payload = {});
// The first complete package at the front of `buffer`, removed from it; nullopt while the buffer
// holds only part of one. Throws RtdeError for a size below the header's 3 bytes.
std::optional<Package> TakePackage(std::string* buffer);

// Big-endian fields of a payload.
void PutU16(std::string* out, std::uint16_t v);
void PutU32(std::string* out, std::uint32_t v);
void PutF64(std::string* out, double v);
class PayloadReader {
 public:
  PayloadReader(std::string_view payload, std::string what) : p_(payload), what_(std::move(what)) {}
  std::uint8_t U8();
  std::uint16_t U16();
  std::uint32_t U32();
  double F64();
  std::string_view Rest();
  std::string_view Take(std::size_t n);
  std::size_t left() const { return p_.size() - pos_; }

 private:
  std::string_view p_;
  std::string what_;
  std::size_t pos_ = 0;
};

// A text message (M) as one line: "[source, level] text".
std::string DescribeTextMessage(std::string_view payload);

struct ArmState {
  std::array<std::uint32_t, 4> controller_version{};  // major, minor, bugfix, build
  std::uint16_t protocol = kProtocolVersion;          // the RTDE protocol version agreed
  JointVector actual_q = JointVector::Zero();         // rad
  std::array<double, 6> actual_tcp_pose{};            // x, y, z (m), rotation vector (rad)
  int runtime_state = 1;                              // RuntimeStateName
  int robot_mode = 7;                                 // RobotModeName
  int safety_mode = 1;                                // SafetyModeName
  std::vector<std::string> messages;                  // the controller's text messages
};

// RTDE's codes, named: runtime_state (0 stopping, 1 stopped, 2 playing, 3 pausing, 4 paused,
// 5 resuming), robot_mode (-1 no controller ... 7 running), safety_mode (1 normal ... 13).
std::string RuntimeStateName(int state);
std::string RobotModeName(int mode);
std::string SafetyModeName(int mode);
// A safety mode that stops a program (protective, safeguard, emergency stops, violation, fault).
bool SafetyModeStops(int mode);

// controller_version "major.minor.bugfix.build", actual_q (rad), actual_q_deg, actual_TCP_pose,
// runtime_state, robot_mode, safety_mode (named), program_running, messages: what `urplan status`
// prints (and Python's arm_status returns) after host and port.
nlohmann::ordered_json ToJson(const ArmState& state);
std::string VersionString(const ArmState& state);

// The byte stream to and from the controller: a TCP connection, or memory in tests.
class Stream {
 public:
  virtual ~Stream() = default;
  virtual void Write(std::string_view bytes) = 0;
  // Appends what arrives; false when the peer closed. Throws NetworkError on a timeout.
  virtual bool Read(std::string* out) = 0;
};

// A TCP connection as a Stream: every read and write within a deadline, `timeout_s` from the
// connection or the last Renew.
class TcpStream : public Stream {
 public:
  TcpStream(const std::string& host, int port, double timeout_s);
  void Write(std::string_view bytes) override;
  bool Read(std::string* out) override;
  // A new deadline; a timeout's message names `option` as the setting that chose it.
  void Renew(double timeout_s, const char* option = "--timeout");

 private:
  TcpConnection::Deadline deadline_;
  double timeout_s_;
  const char* option_ = "--timeout";
  TcpConnection conn_;
};

// An RTDE session: the protocol version agreed (2, else 1, as UR's own clients fall back), the
// controller's version, then outputs set up, started, read and paused. Text messages (M) are kept
// whenever they come; a data package that arrives before the reply to start is kept, not an
// error (UR's C++ client accepts it too).
class Client {
 public:
  // Agrees the protocol version and reads the controller version.
  explicit Client(Stream& stream);
  std::uint16_t protocol() const { return protocol_; }
  const std::array<std::uint32_t, 4>& controller_version() const { return version_; }
  // Sets up the outputs by name at `frequency` Hz (protocol 2; protocol 1 takes no frequency).
  // RtdeError for an output the controller does not have or gives in a type urplan does not read.
  void SetupOutputs(const std::vector<std::string>& names, double frequency);
  const std::vector<std::string>& types() const { return types_; }
  void Start();
  // The next data package: one vector per output in the setup's order (VECTOR6D 6 values, DOUBLE,
  // UINT32, INT32, ... one).
  std::vector<std::vector<double>> Next();
  void Pause();
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  static int FieldWidth(const std::string& type);  // bytes; 0 for a type urplan does not read
  Stream& stream_;
  std::uint16_t protocol_ = 0;
  std::array<std::uint32_t, 4> version_{};
  std::uint8_t recipe_ = 0;
  std::vector<std::string> names_, types_;
  std::vector<std::string> messages_;
  std::vector<std::string> early_;  // data packages that came before the reply to start
  std::string buffer_;              // bytes read past the last package
};

// The session on a stream.
ArmState ReadArmState(Stream& stream);
// The session with host:port, all of it within `timeout_s` seconds.
ArmState ReadArmState(const std::string& host, int port, double timeout_s);

}  // namespace urplan::rtde
