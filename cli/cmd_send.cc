// urplan send: sends an exported program to a UR controller's secondary interface (TCP, port
// 30002 by default), only when its verification stamp matches its text (src/io/script_stamp.h).
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "src/io/atomic_file.h"
#include "src/io/script_stamp.h"
#include "src/io/sha256.h"
#include "src/io/urscript.h"
#include "cli/cli.h"

namespace urplan::cli {
namespace {

struct SendOptions {
  std::string program, host, scene;
  int port = 30002;
  double timeout = 5.0;
};

// A connection or transfer failure: the program was not (completely) sent.
class SendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Socket {
 public:
  explicit Socket(int fd) : fd_(fd) {}
  ~Socket() {
    if (fd_ >= 0) close(fd_);
  }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_;
};

// Waits until fd is ready for `events` or the timeout passes.
void Wait(int fd, short events, int timeout_ms, const std::string& what) {
  pollfd p{fd, events, 0};
  int n;
  do {
    n = poll(&p, 1, timeout_ms);
  } while (n < 0 && errno == EINTR);
  if (n == 0) throw SendError(what + ": timed out after " + std::to_string(timeout_ms) + " ms");
  if (n < 0) throw SendError(what + ": " + std::strerror(errno));
}

void SendAll(const SendOptions& o, const std::string& bytes) {
  const std::string where = o.host + ":" + std::to_string(o.port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = getaddrinfo(o.host.c_str(), std::to_string(o.port).c_str(), &hints, &found)) {
    throw SendError("cannot resolve host '" + o.host + "': " + gai_strerror(rc));
  }
  const int timeout_ms = static_cast<int>(o.timeout * 1000);
  std::string last_error = "no address";
  for (addrinfo* a = found; a; a = a->ai_next) {
    Socket s(socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol));
    if (s.fd() < 0) continue;
    if (connect(s.fd(), a->ai_addr, a->ai_addrlen) < 0) {
      if (errno != EINPROGRESS) {
        last_error = std::strerror(errno);
        continue;
      }
      try {
        Wait(s.fd(), POLLOUT, timeout_ms, "cannot connect to " + where);
      } catch (const SendError&) {
        freeaddrinfo(found);
        throw;
      }
      int error = 0;
      socklen_t len = sizeof error;
      getsockopt(s.fd(), SOL_SOCKET, SO_ERROR, &error, &len);
      if (error != 0) {
        last_error = std::strerror(error);
        continue;
      }
    }
    freeaddrinfo(found);
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      Wait(s.fd(), POLLOUT, timeout_ms, "sending to " + where);
      const ssize_t n = ::send(s.fd(), bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      if (n < 0) {
        throw SendError("sending to " + where + " failed after " + std::to_string(sent) + " of " +
                        std::to_string(bytes.size()) + " bytes: " + std::strerror(errno));
      }
      sent += static_cast<std::size_t>(n);
    }
    shutdown(s.fd(), SHUT_WR);
    return;
  }
  freeaddrinfo(found);
  throw SendError("cannot connect to " + where + ": " + last_error);
}

int RunSend(const SendOptions& o) {
  const std::string text = ReadFileBytes(o.program);
  const UrProgram program = ParseUrScript(text, o.program);  // the subset urplan verifies
  if (program.name.empty()) {
    throw InputError(o.program +
                     ": not a def ... end program (a --bare export carries no stamp and the "
                     "controller runs each line of it on its own)");
  }
  const StampCheck stamp = CheckStamp(text);
  if (stamp.status != StampCheck::Status::kValid) {
    std::cerr << "urplan send: " << o.program
              << (stamp.status == StampCheck::Status::kAbsent
                      ? ": has no verification stamp (export it with urplan export)"
                      : ": its verification stamp does not match its text: it was edited "
                        "after urplan export verified it; export it again")
              << "; nothing sent\n";
    return kExitNo;
  }
  if (!o.scene.empty()) {
    const std::string sha = Sha256OfFile(o.scene);
    if (sha != stamp.scene_sha256) {
      std::cerr << "urplan send: " << o.program << " was verified in a scene with SHA-256 "
                << stamp.scene_sha256 << "; " << o.scene << " has " << sha
                << " (the scene changed); nothing sent\n";
      return kExitNo;
    }
  }
  try {
    SendAll(o, text);
  } catch (const SendError& e) {
    std::cerr << "urplan send: " << e.what() << "\n";
    return kExitNo;
  }
  PrintJson({{"sent", o.program},
             {"bytes", text.size()},
             {"host", o.host},
             {"port", o.port},
             {"program", program.name},
             {"stamp", stamp.stamp}});
  return kExitOk;
}

}  // namespace

void RegisterSend(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<SendOptions>();
  CLI::App* app = root.add_subcommand(
      "send", "Send an exported program to a UR controller (only when its stamp matches)");
  app->add_option("program", o->program, "URScript file written by urplan export")->required();
  app->add_option("--host", o->host, "Controller address")->required();
  app->add_option("--port", o->port, "Secondary interface port")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app->add_option("--timeout", o->timeout, "Connect and send timeout [s]")
      ->check(CLI::Range(0.001, 600.0))
      ->capture_default_str();
  app->add_option("--scene", o->scene,
                  "Also require this scene file to be the one the program was verified in");
  app->footer(
      "Exit status 1 when the stamp does not match (an edited program), the scene differs, or\n"
      "the controller cannot be reached; nothing is sent then.\n"
      "Example:\n"
      "  urplan send out/seed.script --host 192.168.1.10");
  commands.push_back({app, [o] { return RunSend(*o); }});
}

}  // namespace urplan::cli
