// A fake UR controller on 127.0.0.1 for the send tests, written independently of urplan's client
// code (its own encodings of RTDE, the secondary interface and the dashboard server): it takes a
// program on the secondary port, reads its movej and sleep lines and its start guard with its own
// parser, and plays the motion on RTDE with the movej timing model (trapezoid of the leading
// axis), streaming timestamp, actual_q, target_q, runtime_state, robot_mode and safety_mode in
// its own simulated time (one sample period per package, so no verdict depends on a wall clock).
// On request it refuses to compile the program, raises a runtime exception at a line, enters a
// protective stop, is not in remote control, never starts the program, drifts a joint off the
// path, reports old software or a TCP other than the model's.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "src/core/types.h"
#include "tests/test_util.h"

namespace urplan::testing {

// The controllers' encodings, written here independently of urplan's client (src/io) from UR's
// documented layouts (cited in fake_controller.cc beside each; tests/secondary_test.cc decodes
// byte strings typed from those layouts, not from this encoder): big-endian
// fields, an RTDE package (uint16 size, type, payload), a secondary-interface package (int32
// size, uint8 type, payload). The test fakes and tests share them.
void Be(std::string* out, std::uint64_t v, int bytes);
void BeDouble(std::string* out, double v);
std::string RtdePackage(char type, const std::string& payload);
std::string SecondaryPackage(std::uint8_t type, const std::string& payload);

struct FakeControllerOptions {
  JointVector q = JointVector::Zero();                    // where the arm is
  std::array<double, 6> tcp{0.1, -0.2, 0.3, 0, 3.14, 0};  // actual_TCP_pose it reports
  std::array<std::uint32_t, 4> version{5, 11, 3, 1234};
  bool remote_control = true;
  // Not empty: the dashboard's answer to "is in remote control" (as 5.4 answers: "could not
  // understand: 'is in remote control'").
  std::string remote_reply;
  bool dashboard = true;  // a dashboard server listens
  enum class Fault {
    kNone,
    kCompileError,      // the program is refused: a compile error at line 3, column 5
    kRuntimeException,  // a runtime exception when the movej at `line` begins
    // The same, its message on the secondary port only after three more RTDE packages report
    // the program stopped (the order a controller may deliver them in).
    kLateException,
    kProtectiveStop,  // at `at` s of the run
    kNeverStarts,     // the program is taken and never runs
    kDrift,           // from `at` s, `joint` drifts off at `rate` rad/s
    kSilent,          // from `at` s RTDE sends nothing (the socket stays open)
    kMalformed,       // at `at` s one RTDE data package is a byte short (its size agrees)
    kFaultReport,     // at `at` s an error code of level `level` on the secondary port
  };
  Fault fault = Fault::kNone;
  int line = 0;
  double at = 0.0;
  int joint = 1;
  double rate = 0.2;
  int level = 4;  // kFaultReport's report level (4 fault; 130 developer warning)
  // The dashboard answers "Stopped" to stop and the program plays on, never ending.
  bool ignore_stop = false;
  // A stop decelerates every joint to rest, the leading axis at this (rad/s^2): the dashboard's
  // stop at dashboard_decel (UR does not document it), a stopj(a) program at its a.
  double dashboard_decel = 4.0;
  // Sent no faster than the controller's own clock (one package every sample period of wall
  // time), so that a client's reaction is what a real controller would see; otherwise it
  // streams as fast as the client reads (simulated time, no verdict on a wall clock).
  bool paced = false;
  // PolyScope X (set `version` to 10.x too): no dashboard server; the Robot API over HTTP
  // answers GET .../system/v1/controlmode with {"mode": control_mode} (chunked) and takes PUT
  // .../program/v1/state {"action": "stop"} (URCL's DashboardClientImplX's two calls).
  bool robot_api = false;
  std::string control_mode = "REMOTE";
};

// A stop as the fake carried it out: the joints' speeds when it came (the leading axis'), how
// far (max norm) and how long the arm went from there until it stood still.
struct FakeStop {
  std::string by;  // "dashboard" or "stopj"
  double speed = 0.0, decel = 0.0, travel = 0.0, duration = 0.0;
};

class FakeController {
 public:
  explicit FakeController(FakeControllerOptions options);
  ~FakeController();
  FakeController(const FakeController&) = delete;
  FakeController& operator=(const FakeController&) = delete;

  int rtde_port() const { return rtde_.port(); }
  int secondary_port() const { return secondary_.port(); }
  // Without a dashboard server: a port that nobody listens on.
  int dashboard_port() const { return dashboard_port_; }
  int robot_api_port() const { return robot_api_ ? robot_api_->port() : 0; }

  // Every program received on the secondary port, in order; every dashboard command.
  std::vector<std::string> programs() const;
  std::vector<std::string> dashboard_commands() const;
  int rtde_sessions() const { return sessions_; }
  std::vector<FakeStop> stops() const;

 private:
  struct Move {
    JointVector q;
    double a = 1, v = 1;
    double hold = 0;  // sleep after it
    int line = 0;
  };
  void ServeRtde();
  void ServeSecondary();
  void ServeDashboard();
  void ServeRobotApi();
  void Session(int fd);
  void Take(const std::string& program, int fd);
  // The program's state at simulated time t (seconds since it started playing).
  void Advance(double dt);
  std::string Message(std::uint8_t type, const std::string& body) const;

  FakeControllerOptions o_;
  LoopbackListener rtde_, secondary_;
  std::unique_ptr<LoopbackListener> dashboard_, robot_api_;
  int dashboard_port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> sessions_{0};
  mutable std::mutex mutex_;
  // Simulated controller state (under mutex_).
  double clock_ = 1000.0;  // the RTDE timestamp
  JointVector actual_ = JointVector::Zero(), target_ = JointVector::Zero();
  int runtime_state_ = 1, robot_mode_ = 7, safety_mode_ = 1;
  std::vector<Move> moves_;
  bool program_ = false;                            // one has come (playing or not)
  double played_ = 0.0;                             // seconds of the run so far
  JointVector start_of_run_ = JointVector::Zero();  // where the arm was when it began
  int secondary_fd_ = -1;
  std::string late_message_;  // kLateException: sent when late_countdown_ reaches 0
  int late_countdown_ = -1;
  bool silent_ = false, malformed_sent_ = false, report_sent_ = false;
  // The arm's velocity over the last sample, and a stop in progress (under mutex_).
  JointVector velocity_ = JointVector::Zero();
  bool stopping_ = false;
  double stop_left_ = 0.0;  // seconds until it stands still
  JointVector stop_from_ = JointVector::Zero();
  std::vector<FakeStop> stops_;
  void BeginStop(const std::string& by, double decel);
  std::vector<std::string> programs_, commands_;
  std::thread rtde_thread_, secondary_thread_, dashboard_thread_, robot_api_thread_;
};

}  // namespace urplan::testing
