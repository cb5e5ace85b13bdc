// Sending an exported program to a UR controller: the decisions of `urplan send`, as data. A
// program is sent to the secondary interface (TCP, port 30002) only when it is a def program
// whose verification stamp matches its text (src/io/script_stamp.h), the scene (when given) is
// the one it was verified in, and the arm, read over RTDE (src/io/rtde.h), is within the
// tolerance of the program's start. The front ends print what comes back.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/io/rtde.h"

namespace urplan {

struct SendRequest {
  std::string program;  // the file
  std::string host;
  std::string scene;  // empty: the scene is not compared
  int port = 30002;
  int rtde_port = rtde::kDefaultPort;
  double timeout = 2.0;
  double tolerance = 0.0;  // 0: the program's start guard's, else kDefaultStartTolerance
  bool no_pose_check = false;
};

struct SendOutcome {
  bool sent = false;
  // Why nothing was sent (empty when sent): the program, the stamp, the scene, the arm's pose,
  // the connection.
  std::string refusal;
  // What a user should know either way (the controller's messages, a missing start guard, a
  // tolerance wider than the guard's), one line each.
  std::vector<std::string> notes;
  // When sent: {"sent", "bytes", "host", "port", "program", "stamp", "start_guard",
  // "pose_check"} as `urplan send` prints it.
  nlohmann::ordered_json report;
};

// Throws InputError for a file that cannot be read or is not a program urplan reads; everything
// else (an edited program, another scene, the arm elsewhere, no controller) is a refusal.
SendOutcome SendProgram(const SendRequest& request);

}  // namespace urplan
