#include "src/io/rtde.h"

#include <cmath>
#include <cstring>

namespace urplan::rtde {
namespace {

std::string Name(std::uint8_t type) {
  const bool printable = type >= 0x20 && type < 0x7f;
  return (printable ? "'" + std::string(1, static_cast<char>(type)) + "' " : std::string()) +
         "(type " + std::to_string(type) + ")";
}

// The session's packages in order, text messages set aside.
class Session {
 public:
  Session(Stream& stream, std::vector<std::string>* messages, std::string buffer = {})
      : stream_(stream), messages_(messages), buffer_(std::move(buffer)) {}
  std::string TakeBuffer() { return std::move(buffer_); }

  void Send(std::uint8_t type, std::string_view payload = {}) {
    stream_.Write(Encode(type, payload));
  }

  Package Next(const std::string& waiting) {
    while (true) {
      if (std::optional<Package> p = TakePackage(&buffer_)) {
        if (p->type == kTextMessage) {
          messages_->push_back(DescribeTextMessage(p->payload));
          continue;
        }
        return std::move(*p);
      }
      bool open;
      try {
        open = stream_.Read(&buffer_);
      } catch (const RtdeError&) {
        throw;
      } catch (const NetworkError& e) {
        throw RtdeError(std::string(e.what()) + ", waiting for " + waiting);
      }
      if (!open) {
        if (buffer_.empty()) {
          throw RtdeError("the controller closed the connection, waiting for " + waiting);
        }
        throw RtdeError("the controller closed the connection inside a package (truncated: " +
                        std::to_string(buffer_.size()) + " bytes of it arrived), waiting for " +
                        waiting);
      }
    }
  }

  // The next package, which must be of `type` (a data package of another kind is skipped when
  // `skip_data`).
  Package Expect(std::uint8_t type, const std::string& waiting, bool skip_data = false) {
    while (true) {
      Package p = Next(waiting);
      if (p.type == type) return p;
      if (skip_data && p.type == kDataPackage) continue;
      throw RtdeError("unexpected package " + Name(p.type) + ", waiting for " + waiting);
    }
  }

 private:
  Stream& stream_;
  std::vector<std::string>* messages_;
  std::string buffer_;
};

void ExpectSize(const Package& p, std::size_t size, const std::string& what) {
  if (p.payload.size() != size) {
    throw RtdeError("malformed " + what + ": " + std::to_string(p.payload.size()) +
                    " bytes of payload, expected " + std::to_string(size));
  }
}

}  // namespace

TcpStream::TcpStream(const std::string& host, int port, double timeout_s)
    : deadline_(DeadlineIn(timeout_s)), timeout_s_(timeout_s), conn_(host, port, deadline_) {}

void TcpStream::Write(std::string_view bytes) { conn_.SendAll(bytes, deadline_); }

bool TcpStream::Read(std::string* out) {
  try {
    return conn_.Receive(out, deadline_);
  } catch (const TimeoutError&) {
    char s[32];
    std::snprintf(s, sizeof s, "%g", timeout_s_);
    throw NetworkError("no reply from " + conn_.peer() + " within " + s + " s (" + option_ + ")");
  }
}

void TcpStream::Renew(double timeout_s, const char* option) {
  timeout_s_ = timeout_s;
  option_ = option;
  deadline_ = DeadlineIn(timeout_s);
}

std::string Encode(std::uint8_t type, std::string_view payload) {
  if (payload.size() + 3 > 0xffff)
    throw std::length_error("an RTDE package holds at most 65532 bytes");
  std::string out;
  PutU16(&out, static_cast<std::uint16_t>(payload.size() + 3));
  out.push_back(static_cast<char>(type));
  out.append(payload);
  return out;
}

std::optional<Package> TakePackage(std::string* buffer) {
  if (buffer->size() < 3) return std::nullopt;
  const std::size_t size =
      (static_cast<unsigned char>((*buffer)[0]) << 8) | static_cast<unsigned char>((*buffer)[1]);
  if (size < 3) {
    throw RtdeError("malformed package: its size field says " + std::to_string(size) +
                    " bytes, less than its own 3-byte header");
  }
  if (buffer->size() < size) return std::nullopt;
  Package p;
  p.type = static_cast<std::uint8_t>((*buffer)[2]);
  p.payload = buffer->substr(3, size - 3);
  buffer->erase(0, size);
  return p;
}

void PutU16(std::string* out, std::uint16_t v) {
  out->push_back(static_cast<char>(v >> 8));
  out->push_back(static_cast<char>(v & 0xff));
}
void PutU32(std::string* out, std::uint32_t v) {
  PutU16(out, static_cast<std::uint16_t>(v >> 16));
  PutU16(out, static_cast<std::uint16_t>(v & 0xffff));
}
void PutF64(std::string* out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  PutU32(out, static_cast<std::uint32_t>(bits >> 32));
  PutU32(out, static_cast<std::uint32_t>(bits & 0xffffffffu));
}

std::string_view PayloadReader::Take(std::size_t n) {
  if (left() < n) {
    throw RtdeError("malformed " + what_ + ": it ends " + std::to_string(n - left()) +
                    " bytes short");
  }
  const std::string_view out = p_.substr(pos_, n);
  pos_ += n;
  return out;
}
std::uint8_t PayloadReader::U8() { return static_cast<std::uint8_t>(Take(1)[0]); }
std::uint16_t PayloadReader::U16() {
  const std::string_view b = Take(2);
  return static_cast<std::uint16_t>((static_cast<unsigned char>(b[0]) << 8) |
                                    static_cast<unsigned char>(b[1]));
}
std::uint32_t PayloadReader::U32() {
  const std::uint32_t hi = U16();
  return (hi << 16) | U16();
}
double PayloadReader::F64() {
  const std::uint64_t hi = U32();
  const std::uint64_t bits = (hi << 32) | U32();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}
std::string_view PayloadReader::Rest() { return Take(left()); }

std::string DescribeTextMessage(std::string_view payload) {
  auto printable = [](std::string_view s) {
    std::string out;
    for (const char c : s) out += (c >= 0x20 && c < 0x7f) ? c : '?';
    return out;
  };
  try {
    PayloadReader r(payload, "text message");
    const std::string text = printable(r.Take(r.U8()));
    const std::string source = printable(r.Take(r.U8()));
    const int level = r.U8();
    if (r.left() == 0) return "[" + source + ", level " + std::to_string(level) + "] " + text;
  } catch (const RtdeError&) {
  }
  return "(a text message of another layout) " + printable(payload);
}

Client::Client(Stream& stream) : stream_(stream) {
  Session session(stream_, &messages_);
  // Version 2 first; UR's own clients fall back to version 1 where a controller refuses 2.
  for (const std::uint16_t version : {kProtocolVersion, std::uint16_t{1}}) {
    std::string payload;
    PutU16(&payload, version);
    session.Send(kRequestProtocolVersion, payload);
    const std::string v_what = "the reply to the protocol version request (V)";
    const Package v = session.Expect(kRequestProtocolVersion, v_what);
    ExpectSize(v, 1, v_what);
    if (v.payload[0] == 1) {
      protocol_ = version;
      break;
    }
  }
  if (protocol_ == 0) {
    throw RtdeError(
        "the controller refused RTDE protocol versions 2 and 1 (urplan needs a controller "
        "with RTDE: CB3 3.3 or later, e-Series)");
  }
  session.Send(kGetControllerVersion);
  const std::string cv_what = "the reply to the controller version request (v)";
  const Package cv = session.Expect(kGetControllerVersion, cv_what);
  ExpectSize(cv, 16, cv_what);
  PayloadReader cvr(cv.payload, cv_what);
  for (std::uint32_t& x : version_) x = cvr.U32();
  buffer_ = session.TakeBuffer();
}

void Client::SetupOutputs(const std::vector<std::string>& names, double frequency) {
  Session session(stream_, &messages_, std::move(buffer_));
  std::string setup, joined;
  for (const std::string& n : names) joined += (joined.empty() ? "" : ",") + n;
  if (protocol_ >= 2) PutF64(&setup, frequency);
  setup += joined;
  session.Send(kSetupOutputs, setup);
  const std::string o_what = "the reply to the output setup (O)";
  const Package o = session.Expect(kSetupOutputs, o_what);
  PayloadReader orr(o.payload, o_what);
  recipe_ = protocol_ >= 2 ? orr.U8() : 0;
  const std::string types(orr.Rest());
  types_.clear();
  std::size_t tb = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::size_t te = std::min(types.find(',', tb), types.size());
    const std::string type = tb <= types.size() ? types.substr(tb, te - tb) : "";
    if (type == "NOT_FOUND") {
      throw RtdeError("the controller has no output '" + names[i] + "' (NOT_FOUND)");
    }
    const int width = FieldWidth(type);
    if (width == 0) {
      throw RtdeError("the controller gives output '" + names[i] + "' as '" + type +
                      "', a type urplan does not read (its reply to the output setup: '" + types +
                      "')");
    }
    types_.push_back(type);
    tb = te + 1;
  }
  if (tb <= types.size()) {
    throw RtdeError("the controller's reply to the output setup names more types than the " +
                    std::to_string(names.size()) + " outputs asked for: '" + types + "'");
  }
  names_ = names;
  buffer_ = session.TakeBuffer();
}

int Client::FieldWidth(const std::string& type) {
  if (type == "VECTOR6D") return 48;
  if (type == "VECTOR3D") return 24;
  if (type == "DOUBLE" || type == "UINT64") return 8;
  if (type == "UINT32" || type == "INT32") return 4;
  if (type == "UINT8" || type == "BOOL") return 1;
  return 0;
}

void Client::Start() {
  Session session(stream_, &messages_, std::move(buffer_));
  session.Send(kStart);
  const std::string s_what = "the reply to start (S)";
  // A data package may come before the reply (UR's C++ client says so and accepts it): keep it.
  Package s;
  while (true) {
    s = session.Next(s_what);
    if (s.type == kDataPackage) {
      early_.push_back(std::move(s.payload));
      continue;
    }
    if (s.type != kStart) {
      throw RtdeError("unexpected package " + Name(s.type) + ", waiting for " + s_what);
    }
    break;
  }
  ExpectSize(s, 1, s_what);
  if (s.payload[0] != 1) throw RtdeError("the controller refused to start the data stream");
  buffer_ = session.TakeBuffer();
}

std::vector<std::vector<double>> Client::Next() {
  std::string payload;
  if (!early_.empty()) {
    payload = std::move(early_.front());
    early_.erase(early_.begin());
  } else {
    Session session(stream_, &messages_, std::move(buffer_));
    payload = session.Expect(kDataPackage, "a data package (U)").payload;
    buffer_ = session.TakeBuffer();
  }
  const std::string u_what = "a data package (U)";
  std::size_t size = protocol_ >= 2 ? 1 : 0;
  for (const std::string& t : types_) size += FieldWidth(t);
  if (payload.size() != size) {
    throw RtdeError("malformed " + u_what + ": " + std::to_string(payload.size()) +
                    " bytes of payload, expected " + std::to_string(size));
  }
  PayloadReader ur(payload, u_what);
  if (protocol_ >= 2) {
    const std::uint8_t id = ur.U8();
    if (id != recipe_) {
      throw RtdeError("a data package of recipe " + std::to_string(id) + ", not the " +
                      std::to_string(recipe_) + " the output setup gave");
    }
  }
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < types_.size(); ++i) {
    const std::string& t = types_[i];
    std::vector<double> v;
    if (t == "VECTOR6D" || t == "VECTOR3D") {
      for (int k = 0; k < (t == "VECTOR6D" ? 6 : 3); ++k) v.push_back(ur.F64());
    } else if (t == "DOUBLE") {
      v.push_back(ur.F64());
    } else if (t == "UINT64") {
      const std::uint64_t hi = ur.U32();
      v.push_back(static_cast<double>((hi << 32) | ur.U32()));
    } else if (t == "UINT32") {
      v.push_back(ur.U32());
    } else if (t == "INT32") {
      v.push_back(static_cast<std::int32_t>(ur.U32()));
    } else {
      v.push_back(ur.U8());
    }
    for (const double x : v) {
      if (!std::isfinite(x)) {
        throw RtdeError("the data package holds a value of '" + names_[i] +
                        "' that is not a finite number");
      }
    }
    out.push_back(std::move(v));
  }
  return out;
}

void Client::Pause() {
  Session session(stream_, &messages_, std::move(buffer_));
  session.Send(kPause);
  const std::string p_what = "the reply to pause (P)";
  const Package p = session.Expect(kPause, p_what, /*skip_data=*/true);
  ExpectSize(p, 1, p_what);
  if (p.payload[0] != 1) throw RtdeError("the controller refused to pause the data stream");
  buffer_ = session.TakeBuffer();
}

ArmState ReadArmState(Stream& stream) {
  Client client(stream);
  ArmState state;
  state.controller_version = client.controller_version();
  state.protocol = client.protocol();
  const std::vector<std::string> names = {"actual_q", "actual_TCP_pose", "runtime_state",
                                          "robot_mode", "safety_mode"};
  client.SetupOutputs(names, kOutputFrequency);
  const char* const expected[] = {"VECTOR6D", "VECTOR6D", "UINT32", "INT32", "INT32"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& t = client.types()[i];
    if (t != expected[i]) {
      throw RtdeError("the controller gives output '" + names[i] + "' as '" + t + "', not " +
                      expected[i]);
    }
  }
  client.Start();
  const auto values = client.Next();
  for (int i = 0; i < 6; ++i) state.actual_q[i] = values[0][i];
  for (int i = 0; i < 6; ++i) state.actual_tcp_pose[i] = values[1][i];
  state.runtime_state = static_cast<int>(values[2][0]);
  state.robot_mode = static_cast<int>(values[3][0]);
  state.safety_mode = static_cast<int>(values[4][0]);
  client.Pause();
  state.messages = client.messages();
  return state;
}

std::string VersionString(const ArmState& s) {
  const auto& v = s.controller_version;
  return std::to_string(v[0]) + "." + std::to_string(v[1]) + "." + std::to_string(v[2]) + "." +
         std::to_string(v[3]);
}

nlohmann::ordered_json ToJson(const ArmState& s) {
  nlohmann::ordered_json q = nlohmann::ordered_json::array(), deg = q, tcp = q;
  for (int i = 0; i < 6; ++i) {
    q.push_back(s.actual_q[i]);
    deg.push_back(s.actual_q[i] * 180 / kPi);
    tcp.push_back(s.actual_tcp_pose[i]);
  }
  return {{"controller_version", VersionString(s)},
          {"actual_q", q},
          {"actual_q_deg", deg},
          {"actual_TCP_pose", tcp},
          {"runtime_state", RuntimeStateName(s.runtime_state)},
          {"robot_mode", RobotModeName(s.robot_mode)},
          {"safety_mode", SafetyModeName(s.safety_mode)},
          {"program_running", s.runtime_state == 2},
          {"messages", s.messages}};
}

std::string RuntimeStateName(int s) {
  static const char* const kNames[] = {"stopping", "stopped", "playing",
                                       "pausing",  "paused",  "resuming"};
  return s >= 0 && s <= 5 ? kNames[s] : "runtime state " + std::to_string(s);
}

std::string RobotModeName(int m) {
  static const char* const kNames[] = {
      "no controller", "disconnected", "confirm safety", "booting", "power off",
      "power on",      "idle",         "backdrive",      "running", "updating firmware"};
  return m >= -1 && m <= 8 ? kNames[m + 1] : "robot mode " + std::to_string(m);
}

std::string SafetyModeName(int m) {
  static const char* const kNames[] = {"normal",
                                       "reduced",
                                       "protective stop",
                                       "recovery",
                                       "safeguard stop",
                                       "system emergency stop",
                                       "robot emergency stop",
                                       "violation",
                                       "fault",
                                       "validate joint id",
                                       "undefined safety mode",
                                       "automatic mode safeguard stop",
                                       "system three position enabling stop"};
  return m >= 1 && m <= 13 ? kNames[m - 1] : "safety mode " + std::to_string(m);
}

bool SafetyModeStops(int m) { return m == 3 || (m >= 5 && m <= 9) || m == 12 || m == 13; }

ArmState ReadArmState(const std::string& host, int port, double timeout_s) {
  TcpStream stream(host, port, timeout_s);
  return ReadArmState(stream);
}

}  // namespace urplan::rtde
