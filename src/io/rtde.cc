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
  Session(Stream& stream, ArmState* state) : stream_(stream), state_(state) {}

  void Send(std::uint8_t type, std::string_view payload = {}) {
    stream_.Write(Encode(type, payload));
  }

  Package Next(const std::string& waiting) {
    while (true) {
      if (std::optional<Package> p = TakePackage(&buffer_)) {
        if (p->type == kTextMessage) {
          state_->messages.push_back(DescribeTextMessage(p->payload));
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
  ArmState* state_;
  std::string buffer_;
};

void ExpectSize(const Package& p, std::size_t size, const std::string& what) {
  if (p.payload.size() != size) {
    throw RtdeError("malformed " + what + ": " + std::to_string(p.payload.size()) +
                    " bytes of payload, expected " + std::to_string(size));
  }
}

class TcpStream : public Stream {
 public:
  TcpStream(const std::string& host, int port, double timeout_s)
      : deadline_(DeadlineIn(timeout_s)), timeout_s_(timeout_s), conn_(host, port, deadline_) {}
  void Write(std::string_view bytes) override { conn_.SendAll(bytes, deadline_); }
  bool Read(std::string* out) override {
    try {
      return conn_.Receive(out, deadline_);
    } catch (const TimeoutError&) {
      char s[32];
      std::snprintf(s, sizeof s, "%g", timeout_s_);
      throw NetworkError("no reply from " + conn_.peer() + " within " + s + " s (--timeout)");
    }
  }

 private:
  TcpConnection::Deadline deadline_;
  double timeout_s_;
  TcpConnection conn_;
};

}  // namespace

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

ArmState ReadArmState(Stream& stream) {
  ArmState state;
  Session session(stream, &state);

  std::string version;
  PutU16(&version, kProtocolVersion);
  session.Send(kRequestProtocolVersion, version);
  const std::string v_what = "the reply to the protocol version request (V)";
  const Package v = session.Expect(kRequestProtocolVersion, v_what);
  ExpectSize(v, 1, v_what);
  if (v.payload[0] != 1) {
    throw RtdeError("the controller refused RTDE protocol version " +
                    std::to_string(kProtocolVersion) +
                    " (urplan needs a controller with RTDE version 2: CB3 3.4 or later, "
                    "e-Series)");
  }

  session.Send(kGetControllerVersion);
  const std::string cv_what = "the reply to the controller version request (v)";
  const Package cv = session.Expect(kGetControllerVersion, cv_what);
  ExpectSize(cv, 16, cv_what);
  PayloadReader cvr(cv.payload, cv_what);
  for (std::uint32_t& x : state.controller_version) x = cvr.U32();

  std::string setup;
  PutF64(&setup, kOutputFrequency);
  setup += kOutputs;
  session.Send(kSetupOutputs, setup);
  const std::string o_what = "the reply to the output setup (O)";
  const Package o = session.Expect(kSetupOutputs, o_what);
  PayloadReader orr(o.payload, o_what);
  const std::uint8_t recipe = orr.U8();
  const std::string types(orr.Rest());
  const std::string names = kOutputs;
  std::size_t tb = 0, nb = 0;
  for (int i = 0; i < 2; ++i) {
    const std::size_t te = std::min(types.find(',', tb), types.size());
    const std::size_t ne = std::min(names.find(',', nb), names.size());
    const std::string type = tb <= types.size() ? types.substr(tb, te - tb) : "";
    const std::string name = names.substr(nb, ne - nb);
    if (type == "NOT_FOUND") {
      throw RtdeError("the controller has no output '" + name + "' (NOT_FOUND)");
    }
    if (type != "VECTOR6D") {
      throw RtdeError("the controller gives output '" + name + "' as '" + type +
                      "', not VECTOR6D (its reply to the output setup: '" + types + "')");
    }
    tb = te + 1;
    nb = ne + 1;
  }
  if (tb <= types.size()) {
    throw RtdeError(
        "the controller's reply to the output setup names more types than the 2 "
        "outputs asked for: '" +
        types + "'");
  }

  session.Send(kStart);
  const std::string s_what = "the reply to start (S)";
  const Package s = session.Expect(kStart, s_what);
  ExpectSize(s, 1, s_what);
  if (s.payload[0] != 1) throw RtdeError("the controller refused to start the data stream");

  const std::string u_what = "a data package (U)";
  const Package u = session.Expect(kDataPackage, u_what);
  ExpectSize(u, 1 + 12 * 8, u_what);
  PayloadReader ur(u.payload, u_what);
  const std::uint8_t id = ur.U8();
  if (id != recipe) {
    throw RtdeError("a data package of recipe " + std::to_string(id) + ", not the " +
                    std::to_string(recipe) + " the output setup gave");
  }
  for (int i = 0; i < 6; ++i) state.actual_q[i] = ur.F64();
  for (double& x : state.actual_tcp_pose) x = ur.F64();
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(state.actual_q[i]) || !std::isfinite(state.actual_tcp_pose[i])) {
      throw RtdeError("the data package holds a value that is not a finite number");
    }
  }

  session.Send(kPause);
  const std::string p_what = "the reply to pause (P)";
  const Package p = session.Expect(kPause, p_what, /*skip_data=*/true);
  ExpectSize(p, 1, p_what);
  if (p.payload[0] != 1) throw RtdeError("the controller refused to pause the data stream");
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
          {"messages", s.messages}};
}

ArmState ReadArmState(const std::string& host, int port, double timeout_s) {
  TcpStream stream(host, port, timeout_s);
  return ReadArmState(stream);
}

}  // namespace urplan::rtde
