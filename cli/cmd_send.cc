// urplan send: sends an exported program to a UR controller's secondary interface (TCP, port
// 30002 by default), only when its verification stamp matches its text and the arm is at the
// program's start (src/app/send.h decides; this prints).
// urplan status: the arm's joints, TCP pose, runtime state and modes, read over RTDE.
#include <iostream>

#include "cli/cli.h"
#include "src/app/send.h"
#include "src/io/rtde.h"
#include "src/io/urscript.h"
#include "src/platform/atomic_file.h"

namespace urplan::cli {
namespace {

// The decisions are src/app/send's; this prints them.
int RunSend(const SendRequest& o) {
  if (!o.log.empty() && !o.wait) throw InputError("--log records a followed run: drop --no-wait");
  const SendOutcome r = SendProgram(o);
  for (const std::string& note : r.notes) std::cerr << "urplan send: " << note << "\n";
  if (!r.sent) {
    std::cerr << "urplan send: " << r.refusal << "\n";
    return kExitNo;
  }
  if (!o.log.empty()) WriteFileAtomically(o.log, RunLogJson(o, r).dump(1) + "\n");
  PrintJson(r.report);
  if (o.wait && !r.completed) {
    std::cerr << "urplan send: " << r.failure << "\n";
    if (r.StopUnconfirmed()) {
      std::cerr << "urplan send: WARNING: THE STOP WAS NOT CONFIRMED: the arm may still be "
                   "moving; stop it at the pendant\n";
      return kExitStopUnconfirmed;
    }
    return kExitNo;
  }
  return kExitOk;
}

int RunStatus(const StatusRequest& o) {
  const StatusOutcome r = ControllerStatus(o);
  if (!r.read) {
    std::cerr << "urplan status: " << r.error << "\n";
    return kExitNo;
  }
  PrintJson(r.report);
  return kExitOk;
}

}  // namespace

void RegisterSend(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<SendRequest>();
  CLI::App* app = root.add_subcommand(
      "send",
      "Send an exported program to a UR controller (only when its stamp matches and the arm is "
      "at its start)");
  app->add_option("program", o->program, "URScript file written by urplan export")->required();
  app->add_option("--host", o->host, "Controller address")->required();
  app->add_option("--port", o->port, "Secondary interface port")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app->add_option("--rtde-port", o->rtde_port, "RTDE port (the arm's pose is read there first)")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app->add_flag(
      "--no-wait", [o](std::int64_t) { o->wait = false; },
      "Send and return: do not follow what the controller does with the program");
  app->add_flag("--follow", o->follow,
                "Watch actual_q against the certified path at 125 Hz; stop the program (the "
                "dashboard's stop, else a stopj program) and confirm the stop over RTDE when it "
                "leaves the tube or sight is lost (RTDE silent or malformed, a fault, a safety "
                "stop, SIGINT or SIGTERM)");
  app->add_option("--follow-silence", o->follow_silence,
                  "With --follow: RTDE silent this long [s] is a lost sight, and a stop "
                  "(default: the program's certified follow tube's, at most it)")
      ->check(CLI::Range(0.008, 10.0));
  app->add_option("--stop-deadline", o->stop_deadline,
                  "With --follow: each stop command's deadline [s], the dashboard's stop, then "
                  "the stopj program (default: the program's certified, at most it)")
      ->check(CLI::Range(1e-3, 1.0));
  app->add_option("--log", o->log, "Write the run's log (JSON: states, messages, samples)");
  app->add_option("--tube", o->tube,
                  "The tube around the certified path [rad, every joint] (default: with "
                  "--follow the program's certified follow tube, at most it; else the start "
                  "tolerance)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--tcp-tolerance", o->tcp_tolerance,
                  "How far [m] the robot's TCP may be from the model's (with --scene)")
      ->capture_default_str();
  app->add_option("--tcp-tolerance-rad", o->tcp_tolerance_rad,
                  "How far [rad] the robot's TCP orientation may be from the model's")
      ->capture_default_str();
  app->add_flag("--replace", o->replace,
                "Send although a program is paused on the controller (it is replaced)");
  app->add_flag("--allow-old-controller", o->allow_old_controller,
                "Send a guarded program to controller software its guard is not confirmed on");
  app->add_option("--robot-api-port", o->robot_api_port,
                  "PolyScope X's Robot API port (HTTP; its remote control and stop)")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app->add_option("--dashboard-port", o->dashboard_port, "Dashboard server port")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app->add_option("--start-timeout", o->start_timeout,
                  "Controller seconds the program may take to start (default: --timeout)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--timeout", o->timeout, "Timeout of the pose read and of the send [s]")
      ->check(CLI::Range(0.001, 600.0))
      ->capture_default_str();
  app->add_option("--tolerance", o->tolerance,
                  "How far [rad] any joint may be from the program's start (default: its start "
                  "guard's tolerance, else 0.01)")
      ->check(CLI::Range(1e-9, kMaxStartTolerance));
  app->add_flag("--no-pose-check", o->no_pose_check,
                "Send without reading the arm's pose first (said on stderr)");
  app->add_option("--scene", o->scene,
                  "Also require this scene file to be the one the program was verified in, and "
                  "compare the robot's TCP with its TCP");
  app->footer(
      "Before sending, reads the arm's joints, modes and TCP over RTDE (port 30004) and sends\n"
      "nothing unless every joint is within the tolerance of the program's first movej target,\n"
      "the robot is not stopped or running a program, its software runs the start guard, its\n"
      "TCP is the model's (with --scene) and an e-Series is in remote control (port 29999).\n"
      "Then follows the run (RTDE and port 30002) until it ends. Exit status 0 only when the\n"
      "program ran to its end; 1 when nothing was sent (the reason is printed) or the controller\n"
      "did not run it to its end (compile error, runtime exception, stop, never started, left\n"
      "the tube or lost sight with --follow, and a stop it sent was confirmed); 2 for bad\n"
      "input (--follow of a program exported without --follow-tube, or a tube, silence or\n"
      "stop deadline beyond what it certified); 4 when --follow sent a stop that RTDE did not\n"
      "confirm (the arm may still move).\n"
      "Details: docs/MANUAL.md.\n"
      "Example:\n"
      "  urplan status --host 192.168.1.10\n"
      "  urplan send out/seed.script --host 192.168.1.10\n"
      "  urplan send out/seed.script --host 192.168.1.10 --scene mjcf/scenes/seed_workspace.xml "
      "\\\n"
      "      --follow --log run.json   (exported with --follow-tube 0.01)\n"
      "  urplan send p.script --host 192.168.1.10 --follow --follow-silence 0.05");
  commands.push_back({app, [o] { return RunSend(*o); }});
}

void RegisterStatus(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<StatusRequest>();
  CLI::App* app = root.add_subcommand(
      "status", "Read the arm's joint positions and TCP pose from a UR controller (RTDE)");
  app->add_option("--host", o->host, "Controller address")->required();
  app->add_option("--port", o->port, "RTDE port")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app->add_option("--timeout", o->timeout, "Timeout of the whole read [s]")
      ->check(CLI::Range(0.001, 600.0))
      ->capture_default_str();
  app->add_option("--scene", o->scene, "Compare the robot's TCP with this scene's TCP");
  app->add_option("--tcp-tolerance", o->tcp_tolerance, "TCP position tolerance [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--tcp-tolerance-rad", o->tcp_tolerance_rad, "TCP orientation tolerance [rad]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->footer(
      "Prints actual_q (rad), actual_q_deg, actual_TCP_pose (x, y, z in m, rotation vector\n"
      "in rad, in the controller's base frame), runtime_state, robot_mode, safety_mode and\n"
      "program_running as JSON, with --scene the TCP check (tcp_check). Exit status 1 when the\n"
      "controller cannot be reached or answers outside the RTDE protocol (versions 2 and 1).\n"
      "Example:\n"
      "  urplan status --host 192.168.1.10\n"
      "  urplan status --host 192.168.1.10 --scene mjcf/scenes/seed_workspace.xml");
  commands.push_back({app, [o] { return RunStatus(*o); }});
}

}  // namespace urplan::cli
