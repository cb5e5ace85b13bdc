// The UR controller's dashboard server (TCP port 29999): one line per command, one line per
// reply, after a welcome line ("Connected: Universal Robots Dashboard Server"). urplan asks
// "is in remote control" (e-Series) before sending and says "stop" to halt a program that left
// its certified tube.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "src/platform/socket.h"

namespace urplan::dashboard {

inline constexpr int kDefaultPort = 29999;

class Client {
 public:
  // Connects and reads the welcome line, within `timeout_s`; each command then has its own
  // timeout_s.
  Client(const std::string& host, int port, double timeout_s);
  // The same with one deadline for everything: connecting, the welcome line and every command
  // (a stop that must be sent by a time).
  Client(const std::string& host, int port, TcpConnection::Deadline deadline);
  // Sends `command` and returns the reply line (without its newline), within the timeout.
  std::string Command(const std::string& command);
  const std::string& welcome() const { return welcome_; }

 private:
  std::string Line();
  TcpConnection::Deadline Until() const;
  double timeout_s_ = 0.0;
  std::optional<TcpConnection::Deadline> deadline_;
  std::unique_ptr<TcpConnection> conn_;
  std::string buffer_, welcome_;
};

}  // namespace urplan::dashboard
