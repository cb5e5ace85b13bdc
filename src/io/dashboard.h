// The UR controller's dashboard server (TCP port 29999): one line per command, one line per
// reply, after a welcome line ("Connected: Universal Robots Dashboard Server"). urplan asks
// "is in remote control" (e-Series) before sending and says "stop" to halt a program that left
// its certified tube.
#pragma once

#include <memory>
#include <string>

#include "src/platform/socket.h"

namespace urplan::dashboard {

inline constexpr int kDefaultPort = 29999;

class Client {
 public:
  // Connects and reads the welcome line, within `timeout_s`.
  Client(const std::string& host, int port, double timeout_s);
  // Sends `command` and returns the reply line (without its newline), within the timeout.
  std::string Command(const std::string& command);
  const std::string& welcome() const { return welcome_; }

 private:
  std::string Line();
  double timeout_s_;
  std::unique_ptr<TcpConnection> conn_;
  std::string buffer_, welcome_;
};

}  // namespace urplan::dashboard
