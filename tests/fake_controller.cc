#include "tests/fake_controller.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <regex>
#include <sstream>

namespace urplan::testing {
void Be(std::string* out, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void BeDouble(std::string* out, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  Be(out, bits, 8);
}
// RTDE (UR's "Real-Time Data Exchange (RTDE) Guide", and its Python client rtde.py's
// serialize.py): a package is uint16 size (header included), uint8 type, payload; big-endian
// throughout. 'V' request protocol version: uint16 version -> uint8 accepted; 'v' get URControl
// version -> uint32 major, minor, bugfix, build; 'O' setup outputs: double frequency, the
// variable names comma-separated -> uint8 output recipe id, the types comma-separated
// ("NOT_FOUND" for an unknown name); 'S' start -> uint8 accepted; 'P' pause -> uint8 accepted;
// 'U' data package: uint8 recipe id, then each output in order (DOUBLE 8 bytes, VECTOR6D 6
// doubles, UINT32 and INT32 4 bytes).
std::string RtdePackage(char type, const std::string& payload) {
  std::string out;
  Be(&out, payload.size() + 3, 2);
  out.push_back(type);
  return out + payload;
}
// The secondary interface (UR's "Client Interfaces" document, its primary/secondary message
// tables, and URCL's primary_interface parsers): a package is int32 size (header included),
// uint8 package type, payload. Robot messages are type 20: uint64 timestamp, int8 source,
// uint8 robot message type, then by type (Message below): 3 version: uint8 project name length,
// the name, uint8 major, uint8 minor, int32 bugfix, int32 build, the build date; 6 error code:
// int32 code, int32 argument, int32 report level, uint32 data type, uint32 data, the text;
// 10 runtime exception: int32 line, int32 column, the text. Type 16 is a robot state package
// (its sub-packages; the fake sends an empty body of 40 bytes a client must skip).
std::string SecondaryPackage(std::uint8_t type, const std::string& payload) {
  std::string out;
  Be(&out, payload.size() + 5, 4);
  out.push_back(static_cast<char>(type));
  return out + payload;
}

namespace {

double ReadBeDouble(const std::string& s, std::size_t at) {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits = (bits << 8) | static_cast<unsigned char>(s[at + i]);
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}
bool SendAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}
bool Readable(int fd, int wait_ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, wait_ms) > 0;
}
JointVector ParseJoints(const std::string& list) {
  JointVector q = JointVector::Zero();
  std::stringstream in(list);
  std::string item;
  for (int i = 0; i < 6 && std::getline(in, item, ','); ++i) q[i] = std::stod(item);
  return q;
}

// The movej timing model: the leading axis accelerates at a to v, cruises, decelerates.
double Duration(double distance, double a, double v) {
  if (distance <= 0) return 0.0;
  if (v * v / a >= distance) return 2 * std::sqrt(distance / a);
  return distance / v + v / a;
}
double Covered(double distance, double a, double v, double tau) {
  const double total = Duration(distance, a, v);
  if (tau >= total) return distance;
  if (v * v / a >= distance) {
    const double half = total / 2;
    return tau <= half ? 0.5 * a * tau * tau : distance - 0.5 * a * (total - tau) * (total - tau);
  }
  const double ta = v / a;
  if (tau <= ta) return 0.5 * a * tau * tau;
  if (tau >= total - ta) return distance - 0.5 * a * (total - tau) * (total - tau);
  return 0.5 * a * ta * ta + v * (tau - ta);
}

}  // namespace

FakeController::FakeController(FakeControllerOptions options) : o_(std::move(options)) {
  actual_ = target_ = o_.q;
  rtde_thread_ = std::thread([this] { ServeRtde(); });
  secondary_thread_ = std::thread([this] { ServeSecondary(); });
  dashboard_ = std::make_unique<LoopbackListener>();
  dashboard_port_ = dashboard_->port();
  if (o_.dashboard && !o_.robot_api) {
    dashboard_thread_ = std::thread([this] { ServeDashboard(); });
  } else {
    dashboard_.reset();  // the port was free a moment ago; now nobody listens on it
  }
  if (o_.robot_api) {
    robot_api_ = std::make_unique<LoopbackListener>();
    robot_api_thread_ = std::thread([this] { ServeRobotApi(); });
  }
}

FakeController::~FakeController() {
  stop_ = true;
  for (std::thread* t :
       {&rtde_thread_, &secondary_thread_, &dashboard_thread_, &robot_api_thread_}) {
    if (t->joinable()) t->join();
  }
  if (secondary_fd_ >= 0) close(secondary_fd_);
}

std::vector<std::string> FakeController::programs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return programs_;
}
std::vector<std::string> FakeController::dashboard_commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}

std::string FakeController::Message(std::uint8_t type, const std::string& body) const {
  std::string p;
  Be(&p, static_cast<std::uint64_t>(clock_ * 1000), 8);
  p.push_back(static_cast<char>(-2));  // source
  p.push_back(static_cast<char>(type));
  return SecondaryPackage(20, p + body);
}

void FakeController::ServeRtde() {
  while (!stop_) {
    const int fd = AcceptWithin(rtde_.fd(), 100);
    if (fd < 0) continue;
    ++sessions_;
    timeval tv{30, 0};  // only so that a client that stops reading cannot hang the fake
    setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    Session(fd);
    close(fd);
  }
}

void FakeController::Session(int fd) {
  std::string in;
  std::vector<std::string> names;
  double frequency = 125.0;
  bool started = false;
  std::optional<std::chrono::steady_clock::time_point> paced_from;
  auto payload = [&] {
    std::string u(1, 1);  // recipe 1
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::string& n : names) {
      if (n == "timestamp") BeDouble(&u, clock_);
      if (n == "actual_q" || n == "target_q") {
        const JointVector& q = n == "actual_q" ? actual_ : target_;
        for (int i = 0; i < 6; ++i) BeDouble(&u, q[i]);
      }
      if (n == "actual_TCP_pose") {
        for (const double x : o_.tcp) BeDouble(&u, x);
      }
      if (n == "runtime_state") Be(&u, static_cast<std::uint32_t>(runtime_state_), 4);
      if (n == "robot_mode") Be(&u, static_cast<std::uint32_t>(robot_mode_), 4);
      if (n == "safety_mode") Be(&u, static_cast<std::uint32_t>(safety_mode_), 4);
    }
    return u;
  };
  auto data = [&] { return RtdePackage('U', payload()); };
  while (!stop_) {
    bool streaming;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      streaming = started && program_ && !silent_;
    }
    if (Readable(fd, streaming ? 0 : 20)) {
      char buf[4096];
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) return;
      in.append(buf, static_cast<std::size_t>(n));
    }
    while (in.size() >= 3) {
      const std::size_t size =
          (static_cast<unsigned char>(in[0]) << 8) | static_cast<unsigned char>(in[1]);
      if (size < 3 || in.size() < size) break;
      const char type = in[2];
      const std::string payload = in.substr(3, size - 3);
      in.erase(0, size);
      if (type == 'V') {
        SendAll(fd, RtdePackage('V', std::string(1, payload == std::string("\0\2", 2) ? 1 : 0)));
      } else if (type == 'v') {
        std::string p;
        for (const std::uint32_t x : o_.version) Be(&p, x, 4);
        SendAll(fd, RtdePackage('v', p));
      } else if (type == 'O') {
        frequency = ReadBeDouble(payload, 0);
        names.clear();
        std::stringstream list(payload.substr(8));
        std::string name, types;
        while (std::getline(list, name, ',')) {
          names.push_back(name);
          const std::string t =
              name == "timestamp"                                                     ? "DOUBLE"
              : name == "actual_q" || name == "target_q" || name == "actual_TCP_pose" ? "VECTOR6D"
              : name == "runtime_state"                                               ? "UINT32"
              : name == "robot_mode" || name == "safety_mode"                         ? "INT32"
                                                                                      : "NOT_FOUND";
          types += (types.empty() ? "" : ",") + t;
        }
        SendAll(fd, RtdePackage('O', std::string(1, 1) + types));
      } else if (type == 'S') {
        // The stream's first package is the state at the start, composed before the reply: a
        // client that sends a program as soon as it reads the reply must not find it playing
        // already in that package (a race seen as a missing first "stopped").
        const std::string first = data();
        SendAll(fd, RtdePackage('S', std::string(1, 1)));
        started = true;
        SendAll(fd, first);
      } else if (type == 'P') {
        started = false;
        SendAll(fd, RtdePackage('P', std::string(1, 1)));
      }
    }
    if (started && streaming) {
      if (o_.paced) {
        // One package every sample period of wall time, from the first.
        if (!paced_from) paced_from = std::chrono::steady_clock::now();
        *paced_from += std::chrono::microseconds(static_cast<long>(1e6 / frequency));
        std::this_thread::sleep_until(*paced_from);
      }
      Advance(1.0 / frequency);
      using F = FakeControllerOptions::Fault;
      bool malformed = false, report = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        const bool due = played_ >= o_.at && program_ && runtime_state_ == 2;
        if (o_.fault == F::kSilent && due) silent_ = true;
        malformed = o_.fault == F::kMalformed && due && !malformed_sent_;
        malformed_sent_ = malformed_sent_ || malformed;
        report = o_.fault == F::kFaultReport && due && !report_sent_;
        report_sent_ = report_sent_ || report;
      }
      if (silent_) continue;
      if (malformed) {
        std::string u = payload();
        u.pop_back();
        if (!SendAll(fd, RtdePackage('U', u))) return;
        continue;
      }
      if (!SendAll(fd, data())) return;
      std::lock_guard<std::mutex> lock(mutex_);
      if (report && secondary_fd_ >= 0) {
        std::string b;
        Be(&b, 209u, 4);  // code
        Be(&b, 0u, 4);    // argument
        Be(&b, static_cast<std::uint32_t>(o_.level), 4);
        Be(&b, 0u, 4);  // data type (uint32)
        Be(&b, 0u, 4);  // data
        SendAll(secondary_fd_, Message(6, b + "a reported condition"));
      }
      if (late_countdown_ > 0 && --late_countdown_ == 0 && secondary_fd_ >= 0) {
        SendAll(secondary_fd_, late_message_);
      }
    }
  }
}

std::vector<FakeStop> FakeController::stops() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stops_;
}

// Under mutex_: the program stops; a moving arm decelerates (its leading axis at `decel`, the
// other joints in proportion, as stopj does) in Advance.
void FakeController::BeginStop(const std::string& by, double decel) {
  FakeStop stop;
  stop.by = by;
  stop.decel = decel;
  stop.speed = runtime_state_ == 2 ? velocity_.cwiseAbs().maxCoeff() : 0.0;
  stops_.push_back(stop);
  if (stop.speed <= 0) {
    velocity_.setZero();
    runtime_state_ = 1;
    return;
  }
  stopping_ = true;
  stop_left_ = stop.speed / decel;
  stop_from_ = actual_;
  runtime_state_ = 0;  // stopping
}

void FakeController::Advance(double dt) {
  std::lock_guard<std::mutex> lock(mutex_);
  clock_ += dt;
  if (stopping_) {
    // Linear deceleration to rest: the speed falls by dt / stop_left_ of itself each step.
    const double step = std::min(dt, stop_left_);
    const JointVector next = velocity_ * (1.0 - step / stop_left_);
    actual_ += 0.5 * (velocity_ + next) * step;
    target_ = actual_;
    velocity_ = next;
    stop_left_ -= step;
    FakeStop& stop = stops_.back();
    stop.duration += step;
    stop.travel = (actual_ - stop_from_).cwiseAbs().maxCoeff();
    if (stop_left_ <= 0) {
      stopping_ = false;
      velocity_.setZero();
      runtime_state_ = 1;
    }
    return;
  }
  if (runtime_state_ != 2) {
    velocity_.setZero();
    return;
  }
  const JointVector was = actual_;
  if (o_.fault == FakeControllerOptions::Fault::kProtectiveStop && played_ >= o_.at) {
    safety_mode_ = 3;
    runtime_state_ = 4;  // paused
    return;
  }
  played_ += dt;
  // Where the program is at played_: each move after the one before, then its sleep.
  double t = played_;
  JointVector from = start_of_run_;
  JointVector at = moves_.front().q;
  bool done = true;
  for (const Move& m : moves_) {
    const double distance = (m.q - from).cwiseAbs().maxCoeff();
    const double d = Duration(distance, m.a, m.v);
    if (t < d) {
      const bool late = o_.fault == FakeControllerOptions::Fault::kLateException;
      if ((o_.fault == FakeControllerOptions::Fault::kRuntimeException || late) &&
          m.line == o_.line) {
        const std::string body = [&] {
          std::string b;
          Be(&b, static_cast<std::uint32_t>(m.line), 4);
          Be(&b, 3u, 4);
          return b + "socket_read_binary_integer: timeout";
        }();
        if (late) {
          late_message_ = Message(10, body);
          late_countdown_ = 3;
        } else if (secondary_fd_ >= 0) {
          SendAll(secondary_fd_, Message(10, body));
        }
        runtime_state_ = 1;
        return;
      }
      const double s = distance > 0 ? Covered(distance, m.a, m.v, t) / distance : 1.0;
      at = from + s * (m.q - from);
      done = false;
      break;
    }
    t -= d;
    at = m.q;
    if (t < m.hold) {
      done = false;
      break;
    }
    t -= m.hold;
    from = m.q;
  }
  target_ = at;
  actual_ = at;
  if (o_.fault == FakeControllerOptions::Fault::kDrift && played_ > o_.at) {
    actual_[o_.joint] += o_.rate * (played_ - o_.at);
  }
  velocity_ = (actual_ - was) / dt;
  // A controller that ignores stops plays on for good (its program never ends).
  if (done && !o_.ignore_stop) runtime_state_ = 1;
}

void FakeController::Take(const std::string& program, int fd) {
  std::lock_guard<std::mutex> lock(mutex_);
  programs_.push_back(program);
  if (secondary_fd_ >= 0) close(secondary_fd_);
  secondary_fd_ = fd;
  if (program.find("def urplan_stop():") != std::string::npos) {
    static const std::regex stopj(R"(stopj\(([0-9.eE+-]+)\))");
    std::smatch m;
    const double a = std::regex_search(program, m, stopj) ? std::stod(m[1]) : 4.0;
    if (!stopping_) BeginStop("stopj", a);
    return;
  }
  if (o_.fault == FakeControllerOptions::Fault::kCompileError) {
    std::string b;
    Be(&b, 3u, 4);
    Be(&b, 5u, 4);
    SendAll(fd, Message(10, b + "compile_error_name_not_found:movej"));
    program_ = true;
    return;
  }
  program_ = true;
  if (o_.fault == FakeControllerOptions::Fault::kNeverStarts) return;
  // The fake's own reading of the program: movej and sleep lines, the start guard.
  static const std::regex movej(
      R"(movej\(\[([^\]]*)\], a=([0-9.eE+-]+), v=([0-9.eE+-]+), t=[0-9.eE+-]+, r=[0-9.eE+-]+\))");
  static const std::regex sleep(R"(sleep\(([0-9.eE+-]+)\))");
  static const std::regex start(R"(urplan_start = \[([^\]]*)\])");
  static const std::regex tolerance(R"(urplan_tolerance = ([0-9.eE+-]+))");
  moves_.clear();
  std::stringstream lines(program);
  std::string line;
  int number = 0;
  std::optional<JointVector> guard_start;
  double guard_tolerance = 0;
  std::smatch m;
  while (std::getline(lines, line)) {
    ++number;
    if (std::regex_search(line, m, movej)) {
      moves_.push_back({ParseJoints(m[1]), std::stod(m[2]), std::stod(m[3]), 0.0, number});
    } else if (std::regex_search(line, m, sleep) && !moves_.empty()) {
      moves_.back().hold += std::stod(m[1]);
    } else if (std::regex_search(line, m, start)) {
      guard_start = ParseJoints(m[1]);
    } else if (std::regex_search(line, m, tolerance)) {
      guard_tolerance = std::stod(m[1]);
    }
  }
  if (moves_.empty()) return;
  if (guard_start && (actual_ - *guard_start).cwiseAbs().maxCoeff() > guard_tolerance) {
    return;  // the guard's popup and halt: the program never moves
  }
  start_of_run_ = actual_;
  played_ = 0;
  runtime_state_ = 2;
}

void FakeController::ServeSecondary() {
  while (!stop_) {
    const int fd = AcceptWithin(secondary_.fd(), 100);
    if (fd < 0) continue;
    // What a controller sends first: its version and a robot state package.
    {
      std::string v;
      v.push_back(9);
      v += "URControl";
      v.push_back(static_cast<char>(o_.version[0]));
      v.push_back(static_cast<char>(o_.version[1]));
      Be(&v, o_.version[2], 4);
      Be(&v, o_.version[3], 4);
      v += "01-01-2026";
      std::lock_guard<std::mutex> lock(mutex_);
      SendAll(fd, Message(3, v) + SecondaryPackage(16, std::string(40, '\0')));
    }
    // A program ends at its top-level `end` line (a client may keep the socket open) or when
    // the client closes.
    std::string program;
    char buf[4096];
    auto complete = [&] {
      return program.rfind("def ", 0) == 0 && program.find("\nend\n") != std::string::npos;
    };
    while (!stop_ && !complete()) {
      if (!Readable(fd, 50)) continue;
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) break;
      program.append(buf, static_cast<std::size_t>(n));
    }
    Take(program, fd);
  }
}

// The dashboard server (UR's "Dashboard Server" manuals for CB3 and e-Series): a welcome line
// "Connected: Universal Robots Dashboard Server", then one command line, one reply line ("stop"
// -> "Stopped", "is in remote control" -> "true"/"false" from 5.6; an unknown command ->
// "could not understand: '...'").
void FakeController::ServeDashboard() {
  while (!stop_) {
    const int fd = AcceptWithin(dashboard_->fd(), 100);
    if (fd < 0) continue;
    SendAll(fd, "Connected: Universal Robots Dashboard Server\n");
    std::string in;
    char buf[1024];
    while (!stop_) {
      if (!Readable(fd, 50)) continue;
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) break;
      in.append(buf, static_cast<std::size_t>(n));
      std::size_t end;
      while ((end = in.find('\n')) != std::string::npos) {
        const std::string command = in.substr(0, end);
        in.erase(0, end + 1);
        std::string reply;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          commands_.push_back(command);
          if (command == "is in remote control") {
            reply = !o_.remote_reply.empty() ? o_.remote_reply
                    : o_.remote_control      ? "true"
                                             : "false";
          } else if (command == "stop") {
            if (!o_.ignore_stop && !stopping_) BeginStop("dashboard", o_.dashboard_decel);
            reply = "Stopped";
          } else {
            reply = "could not understand: '" + command + "'";
          }
        }
        SendAll(fd, reply + "\n");
      }
    }
    close(fd);
  }
}

// HTTP/1.1 as RFC 9112 writes it: a request line, header fields, a blank line, a body of
// Content-Length bytes; the reply's status line, fields and body (or chunks: a hex size line, the
// chunk, CRLF; a zero size last). The Robot API's paths and bodies as UR's client library calls
// them (DashboardClientImplX: GET /system/v1/controlmode -> {"mode": ...}, PUT
// /program/v1/state {"action": "stop"}), under /universal-robots/robot-api.
void FakeController::ServeRobotApi() {
  const std::string base = "/universal-robots/robot-api";
  while (!stop_) {
    const int fd = AcceptWithin(robot_api_->fd(), 100);
    if (fd < 0) continue;
    std::string in;
    char buf[2048];
    std::size_t head_end = std::string::npos;
    std::size_t length = 0;
    while (!stop_) {
      if (!Readable(fd, 50)) continue;
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n <= 0) break;
      in.append(buf, static_cast<std::size_t>(n));
      if (head_end == std::string::npos && (head_end = in.find("\r\n\r\n")) != std::string::npos) {
        const std::size_t at = in.find("Content-Length: ");
        if (at != std::string::npos && at < head_end) length = std::stoul(in.substr(at + 16));
      }
      if (head_end != std::string::npos && in.size() >= head_end + 4 + length) break;
    }
    if (head_end == std::string::npos) {
      close(fd);
      continue;
    }
    const std::string line = in.substr(0, in.find("\r\n"));
    const std::string body = in.substr(head_end + 4, length);
    std::string reply;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::string method = line.substr(0, line.find(' '));
      const std::string path =
          line.substr(line.find(' ') + 1, line.rfind(' ') - line.find(' ') - 1);
      commands_.push_back(method + " " + path.substr(path.rfind(base, 0) == 0 ? base.size() : 0) +
                          (body.empty() ? "" : " " + body));
      if (method == "GET" && path == base + "/system/v1/controlmode") {
        const std::string json = "{\"mode\": \"" + o_.control_mode + "\"}";
        char size[16];
        std::snprintf(size, sizeof size, "%zx", json.size());
        reply =
            "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nTransfer-Encoding: "
            "chunked\r\n\r\n" +
            std::string(size) + "\r\n" + json + "\r\n0\r\n\r\n";
      } else if (method == "PUT" && path == base + "/program/v1/state" &&
                 body.find("\"stop\"") != std::string::npos) {
        if (!o_.ignore_stop && !stopping_) BeginStop("robot api", o_.dashboard_decel);
        reply = "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: 2\r\n\r\n{}";
      } else {
        reply = "HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\n\r\n";
      }
    }
    SendAll(fd, reply);
    close(fd);
  }
}

}  // namespace urplan::testing
