// PolyScope X's Robot API (from software 10.11): the REST interface on the controller's HTTP port
// (80) under /universal-robots/robot-api that takes the place of the dashboard server, which
// PolyScope X does not have. urplan uses two of its calls, as UR's client library does: whether
// the robot is in remote control (GET /system/v1/controlmode, {"mode": "REMOTE" | "LOCAL"};
// from 10.12) and stopping the program (PUT /program/v1/state, {"action": "stop"}; from 10.11).
// Plain HTTP/1.1, one request per connection (Connection: close), a body of Content-Length
// bytes or chunked.
#pragma once

#include <string>

#include "src/platform/socket.h"

namespace urplan::robot_api {

inline constexpr int kDefaultPort = 80;
inline constexpr const char* kBase = "/universal-robots/robot-api";

struct Reply {
  int status = 0;    // the HTTP status
  std::string body;  // decoded (chunks joined)
  bool ok() const { return status >= 200 && status < 300; }
};

// One request to kBase + path; NetworkError when no reply came within timeout_s (or it was not
// HTTP).
Reply Request(const std::string& host, int port, const std::string& method, const std::string& path,
              const std::string& json_body, double timeout_s);

// "REMOTE", "LOCAL", ... as the controller says; NetworkError when it cannot say.
std::string ControlMode(const std::string& host, int port, double timeout_s);
// Stops the running program; empty when the controller accepted, else why not.
std::string StopProgram(const std::string& host, int port, double timeout_s);

// Whether software (major, minor) has the call: the stop from 10.11, the control mode from 10.12.
bool HasStop(unsigned major, unsigned minor);
bool HasControlMode(unsigned major, unsigned minor);

}  // namespace urplan::robot_api
