// Verification and export of a motion (a trajectory or a program file), and the controller:
// arm_status and send.
#include <string>
#include <vector>

#include "python/module/bindings.h"
#include "src/app/export.h"
#include "src/app/send.h"
#include "src/app/verify.h"
#include "src/certify/verifier.h"
#include "src/io/rtde.h"
#include "src/model/problem.h"
#include "src/platform/socket.h"

namespace urplan::python {
namespace {

// ---- verification and export ------------------------------------------------------------------

// The command line's --clearance --a --v --t --r --max-speed --max-accel, and --problem (or
// start and goal directly) whose start and goal the motion must match.
void AddVerifySetters(const Scene& scene, VerifyOptions& v, OptionSetters* setters) {
  setters->insert(
      setters->end(),
      {{"a", [&](py::handle x) { v.move.a = RangeArg(x, "a", 0.0, 1e6, true); }},
       {"v", [&](py::handle x) { v.move.v = RangeArg(x, "v", 0.0, 1e6, true); }},
       {"t", [&](py::handle x) { v.move.t = RangeArg(x, "t", 0.0, 1e6); }},
       {"r", [&](py::handle x) { v.move.r = RangeArg(x, "r", 0.0, 2.0); }},
       {"max_speed", [&](py::handle x) { v.max_speed = RangeArg(x, "max_speed", 0.0, 1e6, true); }},
       {"max_accel", [&](py::handle x) { v.max_accel = RangeArg(x, "max_accel", 0.0, 1e6, true); }},
       {"problem",
        [&](py::handle x) { ApplyProblem(LoadProblem(FileArg(x, "problem")), scene, &v); }},
       {"start", [&](py::handle x) { v.start = JointsArg(x, "start"); }},
       {"goal", [&](py::handle x) { v.goal = JointsArg(x, "goal"); }}});
}

py::dict VerifyArg(py::handle scene_arg, py::handle trajectory, py::handle clearance,
                   const py::kwargs& kwargs) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  const std::shared_ptr<const Scene>& scene = py_scene->scene();
  VerifyOptions base;
  base.clearance = RangeArg(clearance, "clearance", 0.0, 1.0);
  OptionSetters setters;
  AddVerifySetters(*scene, base, &setters);
  ApplyOptions(kwargs, setters, "verify option");
  // A program is verified with its own movej parameters, blends and sleeps (ReadMotionToVerify).
  MotionToVerify motion;
  if (py::isinstance<PyTrajectory>(trajectory)) {
    motion.motion =
        ProgramMotion::Uniform(TrajectoryArg(trajectory, py_scene).file.path, base.move);
    motion.options = base;
  } else if (py::isinstance<py::str>(trajectory) || py::hasattr(trajectory, "__fspath__")) {
    const std::string file = FileArg(trajectory, "trajectory");
    py::gil_scoped_release release;
    motion = ReadMotionToVerify(file, *scene, base);
  } else {
    throw InputError(
        "trajectory must be a Trajectory, or a trajectory JSON or program file's "
        "path, got " +
        TypeName(trajectory));
  }
  for (const std::string& note : motion.notes) {
    if (PyErr_WarnEx(PyExc_UserWarning, ("urplan.verify: " + note).c_str(), 1) < 0) {
      throw py::error_already_set();
    }
  }
  nlohmann::ordered_json doc;
  {
    py::gil_scoped_release release;
    const VerifyReport report = Verify(scene, motion.motion, motion.options);
    doc = VerifyReportJson(*scene, report, motion.options, motion.program);
  }
  return ToPython(doc);
}

std::string ExportArg(py::handle scene_arg, py::handle trajectory, const py::kwargs& kwargs) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  const std::shared_ptr<const Scene>& scene = py_scene->scene();
  ProgramOptions o;
  OptionSetters setters = {
      {"clearance", [&](py::handle x) { o.verify.clearance = RangeArg(x, "clearance", 0.0, 1.0); }},
      {"sleep", [&](py::handle x) { o.sleep_s = RangeArg(x, "sleep", 0.0, 3600.0); }},
      {"one_way", [&](py::handle x) { o.one_way = BoolArg(x, "one_way"); }},
      {"bare", [&](py::handle x) { o.bare = BoolArg(x, "bare"); }},
      {"start_guard", [&](py::handle x) { o.start_guard = BoolArg(x, "start_guard"); }},
      {"start_tolerance",
       [&](py::handle x) {
         o.start_tolerance = RangeArg(x, "start_tolerance", 1e-9, kMaxStartTolerance);
       }},
      {"name", [&](py::handle x) { o.name = StringArg(x, "name"); }}};
  // follow_tube (rad) and the stop it certifies (src/certify/follow_tube.h).
  FollowTube follow;
  double follow_tube = 0.0;
  setters.push_back({"follow_tube", [&](py::handle x) {
                       follow_tube = RangeArg(x, "follow_tube", kMinFollowTube, kMaxStartTolerance);
                     }});
  setters.push_back({"follow_silence", [&](py::handle x) {
                       follow.silence = RangeArg(x, "follow_silence", 0.008, 10.0);
                     }});
  setters.push_back({"stop_deadline", [&](py::handle x) {
                       follow.stop_deadline = RangeArg(x, "stop_deadline", 1e-3, 1.0);
                     }});
  setters.push_back(
      {"stop_decel", [&](py::handle x) { follow.decel = RangeArg(x, "stop_decel", 0.1, 40.0); }});
  AddVerifySetters(*scene, o.verify, &setters);
  ApplyOptions(kwargs, setters, "export option");
  if (follow_tube > 0) {
    follow.tube = follow_tube;
    o.verify.follow_tube = follow;
  } else if (kwargs.contains("follow_silence") || kwargs.contains("stop_deadline") ||
             kwargs.contains("stop_decel")) {
    throw InputError("follow_silence, stop_deadline and stop_decel go with follow_tube");
  }
  if (kwargs.contains("start_tolerance") && (o.bare || !o.start_guard)) {
    throw InputError(std::string("start_tolerance with ") +
                     (o.bare ? "bare=True: a bare program" : "start_guard=False: the program") +
                     " has no start guard");
  }
  const PyTrajectory t = TrajectoryArg(trajectory, py_scene);
  ExportedProgram exported;
  {
    py::gil_scoped_release release;
    exported = ExportProgram(scene, t.file, o);
  }
  if (!exported.verified) {
    std::string message = "not verified";
    for (std::size_t i = 0; i < exported.report.violations.size(); ++i) {
      message += (i ? "; " : ": ") + exported.report.violations[i].message;
    }
    throw NotVerifiedError(message, VerifyReportJson(*scene, exported.report, o.verify));
  }
  return exported.text;
}

}  // namespace

void BindVerifyExport(py::module_& m) {
  m.def("verify", &VerifyArg, py::arg("scene"), py::arg("trajectory"), py::arg("clearance") = 0.0,
        "verify(scene, trajectory, clearance=0.0, **options)\n--\n\n"
        "verify(scene, trajectory, clearance=0.0, **options) -> dict: the report `urplan verify`\n"
        "prints ('verified', 'min_clearance', 'min_clearance_at', 'segments', 'checks', 'blends',\n"
        "'duration_s', 'clearance_required', 'violations'; 'program' for a program). trajectory:\n"
        "a Trajectory, or a trajectory JSON or URScript program's path (a program with its own\n"
        "movej parameters). options: a, v, t, r, max_speed, max_accel; problem (a file), or\n"
        "start and goal, that the motion must begin and end at.");
  m.def(
      "export_urscript",
      [](py::handle scene, py::handle trajectory, const py::kwargs& kwargs) -> std::string {
        if (py::isinstance<PyTaskResult>(scene)) {
          if (!trajectory.is_none()) {
            throw ArgumentTypeError("export_urscript(task_result, **options) takes no trajectory");
          }
          return ExportTaskArg(scene.cast<const PyTaskResult&>(), kwargs);
        }
        if (trajectory.is_none())
          throw ArgumentTypeError("export_urscript(scene, trajectory): give the trajectory");
        return ExportArg(scene, trajectory, kwargs);
      },
      py::arg("scene"), py::arg("trajectory") = py::none(),
      "export_urscript(scene, trajectory=None, **options)\n--\n\n"
      "export_urscript(scene, trajectory, **options) -> str: the verified URScript program,\n"
      "as `urplan export` writes it. options: a, v, t, r, clearance, sleep, one_way, bare,\n"
      "start_guard (True), start_tolerance (0.01 rad), name, max_speed, max_accel, problem,\n"
      "start, goal, follow_tube (rad: certify send(follow=True)'s tube and its stop) with\n"
      "follow_silence (0.1 s), stop_deadline (0.05 s), stop_decel (4 rad/s^2). Raises NotVerified "
      "(with .report) when the motion cannot be verified.\n"
      "export_urscript(task_result, name='urplan_task', start_tolerance=0.01) -> str: a\n"
      "certified task's program (movej, movel, outputs, sleeps), re-certified and read back.");

  m.def(
      "arm_status",
      [](py::handle host, py::handle port, py::handle timeout) {
        StatusRequest request;
        request.host = StringArg(host, "host");
        request.port = static_cast<int>(IntArg(port, "port", 1, 65535));
        request.timeout = RangeArg(timeout, "timeout", 0.001, 600.0);
        StatusOutcome status;
        {
          py::gil_scoped_release release;
          status = ControllerStatus(request);
        }
        if (!status.read) throw NetworkError(status.error);
        return ToPython(status.report);
      },
      py::arg("host"), py::arg("port") = rtde::kDefaultPort, py::arg("timeout") = 2.0,
      "arm_status(host, port=30004, timeout=2.0)\n--\n\n"
      "arm_status(host, port=30004, timeout=2.0) -> dict: the arm's state read over the\n"
      "controller's RTDE interface, as `urplan status` prints it: 'controller_version',\n"
      "'actual_q' (rad), 'actual_q_deg', 'actual_TCP_pose' (x, y, z [m], rotation vector\n"
      "[rad]), 'runtime_state', 'robot_mode', 'safety_mode', 'program_running', 'messages'.\n"
      "Raises ControllerError when it cannot be read.");
  m.def(
      "send",
      [](py::handle program, py::handle host, const py::kwargs& kwargs) {
        SendRequest request;
        request.program = FileArg(program, "program");
        request.host = StringArg(host, "host");
        OptionSetters setters;
        auto integer = [&](const char* key, int* out, int lo, int hi) {
          setters.push_back({key, [key, out, lo, hi](py::handle x) {
                               *out = static_cast<int>(IntArg(x, key, lo, hi));
                             }});
        };
        auto real = [&](const char* key, double* out, double lo, double hi) {
          setters.push_back(
              {key, [key, out, lo, hi](py::handle x) { *out = RangeArg(x, key, lo, hi); }});
        };
        auto flag = [&](const char* key, bool* out) {
          setters.push_back({key, [key, out](py::handle x) { *out = BoolArg(x, key); }});
        };
        integer("port", &request.port, 1, 65535);
        integer("rtde_port", &request.rtde_port, 1, 65535);
        integer("dashboard_port", &request.dashboard_port, 1, 65535);
        integer("robot_api_port", &request.robot_api_port, 1, 65535);
        real("timeout", &request.timeout, 0.001, 600.0);
        real("tolerance", &request.tolerance, 0.0, kMaxStartTolerance);
        real("tube", &request.tube, 0.0, 1.0);
        real("tcp_tolerance", &request.tcp_tolerance, 1e-9, 1.0);
        real("tcp_tolerance_rad", &request.tcp_tolerance_rad, 1e-9, kPi);
        real("start_timeout", &request.start_timeout, 0.0, 3600.0);
        real("follow_silence", &request.follow_silence, 0.008, 10.0);
        real("stop_deadline", &request.stop_deadline, 1e-3, 1.0);
        flag("wait", &request.wait);
        flag("follow", &request.follow);
        flag("no_pose_check", &request.no_pose_check);
        flag("allow_old_controller", &request.allow_old_controller);
        flag("replace", &request.replace);
        setters.push_back(
            {"scene", [&request](py::handle x) { request.scene = FileArg(x, "scene"); }});
        ApplyOptions(kwargs, setters, "send option");
        SendOutcome r;
        {
          py::gil_scoped_release release;
          r = SendProgram(request);
        }
        for (const std::string& note : r.notes) {
          if (PyErr_WarnEx(PyExc_UserWarning, ("urplan.send: " + note).c_str(), 1) < 0) {
            throw py::error_already_set();
          }
        }
        if (!r.sent) throw NetworkError(r.refusal);
        py::dict out = ToPython(r.report);
        // The followed samples as arrays: t (n,), actual_q and target_q (n, 6), distance (n,).
        const py::ssize_t n = static_cast<py::ssize_t>(r.samples.size());
        py::array_t<double> t(n), distance(n), actual({n, py::ssize_t{kArmJoints}}),
            target({n, py::ssize_t{kArmJoints}});
        for (py::ssize_t i = 0; i < n; ++i) {
          const RunSample& s = r.samples[static_cast<std::size_t>(i)];
          t.mutable_at(i) = s.t;
          distance.mutable_at(i) = s.distance;
          for (int j = 0; j < kArmJoints; ++j) {
            actual.mutable_at(i, j) = s.actual_q[j];
            target.mutable_at(i, j) = s.target_q[j];
          }
        }
        py::dict log;
        log["t"] = t;
        log["actual_q"] = actual;
        log["target_q"] = target;
        log["distance"] = distance;
        out["log"] = log;
        out["completed"] = r.completed;
        out["failure"] = r.failure.empty() ? py::object(py::none()) : py::cast(r.failure);
        out["stop_sent"] = r.stop_sent;
        out["stop_confirmed"] = r.stop_confirmed;
        if (!r.stopped_by.empty()) {
          out["stop_travel"] = r.stop_travel;
          out["stop_certified_radius"] = r.stop_certified_radius;
        }
        if (r.StopUnconfirmed()) {
          if (PyErr_WarnEx(PyExc_RuntimeWarning,
                           "urplan.send: THE STOP WAS NOT CONFIRMED: the arm may still be moving; "
                           "stop it at the pendant",
                           1) < 0) {
            throw py::error_already_set();
          }
        }
        return out;
      },
      py::arg("program"), py::arg("host"),
      "send(program, host, **options)\n--\n\n"
      "send(program, host, **options) -> dict: sends an exported program as `urplan send`\n"
      "does and, unless wait=False, follows it until it has run: the report, with\n"
      "'completed', 'failure' (what the controller did, or None), 'stop_sent' and\n"
      "'stop_confirmed' (follow=True: a stop after a fault or a lost sight, and whether RTDE\n"
      "confirmed it; an unconfirmed stop also warns, RuntimeWarning) and 'log' (arrays t,\n"
      "actual_q, target_q, distance of the samples followed with follow=True). options:\n"
      "port (30002), rtde_port (30004), dashboard_port (29999), robot_api_port (80, PolyScope X),\n"
      "timeout (2.0), scene,\n"
      "tolerance, tube, tcp_tolerance (0.002 m), tcp_tolerance_rad (0.01), start_timeout,\n"
      "follow_silence and stop_deadline (the program's certified follow tube's: follow=True\n"
      "needs a program exported with follow_tube), replace (False: a paused program is\n"
      "refused),\n"
      "wait (True), follow (False), no_pose_check, allow_old_controller. Raises\n"
      "ControllerError when nothing was sent (the refusal says why), InputError for bad\n"
      "input.");
}

}  // namespace urplan::python
