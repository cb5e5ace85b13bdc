// urplan task: plan, export and verify tasks (src/app/task.h; the file format in
// src/model/task_file.h and the README's "Tasks" section).
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>

#include "cli/cli.h"
#include "src/app/task.h"
#include "src/io/script_stamp.h"
#include "src/io/task_program.h"
#include "src/model/task_file.h"
#include "src/platform/atomic_file.h"
#include "src/platform/interrupt.h"
#ifdef URPLAN_HAVE_RENDER
#include "src/render/egl_context.h"
#include "src/render/frame_sink.h"
#include "src/render/playback.h"
#include "src/render/renderer.h"
#endif

namespace urplan::cli {
namespace {

struct TaskCliOptions {
  std::string task, scene, out, planner, input, name = "urplan_task";
  std::string video, frames, quality = "auto";
  std::string tcp;            // --tcp: the TCP for a program's scene (a result records its own)
  std::string view = "task";  // task play: "task" frames the task's working volume, "arm" the arm's
  bool no_gripper = false, no_zoom = false, quiet = false;
  int width = 640, height = 480;
  double fps = 30.0;
  std::uint64_t seed = 1;
  bool seed_given = false;
  double padding = 0.001;
  bool padding_given = false;
  double start_tolerance = kDefaultStartTolerance;
};

// The motion of a task result or program, and its scene.
struct LoadedTask {
  TaskMotion motion;
  std::shared_ptr<const Scene> scene;
  double padding = 0.001, tolerance = 0.0;
  bool result_file = false;
  // A program: whether its stamped scene identity is the scene's ("" when it is).
  std::string scene_mismatch;
};
LoadedTask LoadTaskInput(const TaskCliOptions& o) {
  LoadedTask out;
  const std::string text = ReadFileBytes(o.input);
  std::string scene_path = o.scene;
  SceneOptions scene_options;
  out.padding = o.padding;
  out.result_file = LooksLikeTaskResult(text);
  if (out.result_file) {
    const TaskResultFile result = ParseTaskResult(text, o.input);
    out.motion = result.motion;
    if (scene_path.empty()) scene_path = result.scene;
    scene_options = result.scene_options;
    if (!o.padding_given) out.padding = result.padding;
  } else {
    if (scene_path.empty()) throw InputError("--scene is required with a program");
    out.motion = TaskMotionOf(ParseUrScript(text, o.input), o.input, &out.tolerance);
  }
  if (!o.tcp.empty()) scene_options.tcp = o.tcp;
  out.scene = Scene::Load(scene_path, scene_options);
  if (!out.result_file) {
    out.scene_mismatch = SceneMismatch(CheckStamp(text), out.scene->identity(), scene_path);
  }
  return out;
}

int RunTaskPlan(const TaskCliOptions& o) {
  const TaskSpec task = LoadTask(o.task);
  const auto scene = Scene::Load(o.scene.empty() ? task.scene_path : o.scene, task.scene_options);
  TaskPlanOptions options;
  options.planner.seed = o.seed_given ? o.seed : task.seed;
  options.planner_name = o.planner;
  options.padding_given = o.padding_given;
  options.planner.padding = o.padding;
  const TaskPlan plan = PlanTask(task, scene, options);
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < plan.reports.size(); ++i) {
    const TaskStepReport& r = plan.reports[i];
    nlohmann::ordered_json j = {{"index", r.index},
                                {"kind", TaskStepKindName(r.kind)},
                                {"plan_ms", r.plan_ms},
                                {"certify_ms", r.certify_ms}};
    if (i < plan.certificate.steps.size()) {
      const TaskStepCertificate& c = plan.certificate.steps[i];
      j["certified"] = c.certified;
      j["carried"] = c.carried;
      j["min_clearance_mm"] = c.min_clearance * 1e3;
      if (r.kind == TaskMotionStep::Kind::kLine) {
        j["pieces"] = static_cast<int>(c.line.s.size()) - 1;
        j["max_distance_deviation_mm"] = c.line.max_distance_deviation * 1e3;
      }
    }
    steps.push_back(j);
  }
  nlohmann::ordered_json doc = {{"task", task.path}, {"certified", plan.ok}};
  if (!plan.ok) doc["failure"] = plan.failure;
  doc["steps"] = steps;
  doc["total_ms"] = plan.total_ms;
  doc["certify_ms"] = plan.certificate.certify_ms;
  if (!plan.ok) {
    PrintJson(doc);
    std::cerr << "urplan task plan: " << plan.failure << "\n"
              << "urplan task plan: not certified; nothing written"
              << (o.out.empty() ? "" : " to " + o.out) << "\n";
    return kExitNo;
  }
  if (!o.out.empty()) {
    WriteFileAtomically(o.out, TaskResultJson(TaskResultOf(task, *scene, plan)).dump(2) + "\n");
    doc["out"] = o.out;
  }
  PrintJson(doc);
  return kExitOk;
}

int RunTaskExport(const TaskCliOptions& o) {
  if (!IsValidProgramName(o.name)) {
    throw InputError("--name '" + o.name +
                     "' must be [A-Za-z_][A-Za-z0-9_]* of at most 31 characters");
  }
  const TaskResultFile result = ReadTaskResult(o.input);
  const auto scene = Scene::Load(o.scene.empty() ? result.scene : o.scene, result.scene_options);
  const ExportedTask exported = ExportTask(scene, result, o.name, o.start_tolerance);
  if (exported.text.empty()) {
    std::cerr << "urplan task export: " << exported.refusal << "\n"
              << "urplan task export: not verified; nothing written to " << o.out << "\n";
    return kExitNo;
  }
  WriteFileAtomically(o.out, exported.text);
  PrintJson({{"program", o.out},
             {"verified", true},
             {"steps", result.motion.steps.size()},
             {"certify_ms", exported.verification.certificate.certify_ms},
             {"start_tolerance_rad", o.start_tolerance}});
  return kExitOk;
}

int RunTaskVerify(const TaskCliOptions& o) {
  const LoadedTask task = LoadTaskInput(o);
  const bool result_file = task.result_file;
  const double padding = task.padding;
  const std::shared_ptr<const Scene>& scene = task.scene;
  const TaskVerification v = VerifyTask(scene, task.motion, padding, task.tolerance);
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const TaskStepCertificate& c : v.certificate.steps) {
    steps.push_back({{"certified", c.certified},
                     {"carried", c.carried},
                     {"min_clearance_mm", c.min_clearance * 1e3},
                     {"checks", c.checks},
                     {"certify_ms", c.certify_ms}});
  }
  nlohmann::ordered_json doc = {{"input", o.input},
                                {"kind", result_file ? "task result" : "task program"},
                                {"verified", v.verified()},
                                {"padding_m", padding},
                                {"start_guard_certified", v.guard_certified},
                                {"motion_steps", steps},
                                {"certify_ms", v.certificate.certify_ms}};
  if (!result_file) {
    doc["scene_identity_matches"] = task.scene_mismatch.empty();
    if (!task.scene_mismatch.empty()) {
      const std::string note = "the program's header: " + task.scene_mismatch +
                               "; certifying it in " + scene->path() + " (send --scene refuses it)";
      doc["notes"] = {note};
      std::cerr << "urplan task verify: " << note << "\n";
    }
  }
  if (!v.verified()) {
    doc["refusal"] = v.refusal;
    std::cerr << "urplan task verify: " << v.refusal << "\n";
  }
  PrintJson(doc);
  return v.verified() ? kExitOk : kExitNo;
}

#ifdef URPLAN_HAVE_RENDER
// `inset` into the bottom right corner of `picture`, 4 px from its edges, framed white.
void PasteInset(const Image& inset, Image* picture) {
  const int x0 = picture->width - inset.width - 4, y0 = picture->height - inset.height - 4;
  if (x0 < 2 || y0 < 2) return;
  auto px = [picture](int x, int y) { return picture->rgb.data() + 3 * (y * picture->width + x); };
  for (int y = y0 - 2; y < y0 + inset.height + 2; ++y) {
    for (int x = x0 - 2; x < x0 + inset.width + 2; ++x) std::memset(px(x, y), 255, 3);
  }
  for (int y = 0; y < inset.height; ++y) {
    std::memcpy(px(x0, y0 + y), inset.rgb.data() + 3 * y * inset.width, 3 * inset.width);
  }
}

// Task playback's view and gripper (drawn, not modelled: the fingers are overlay boxes).
class TaskView {
 public:
  TaskView(const TaskMotion& motion, const TaskTimeline& timeline)
      : motion_(motion), timeline_(timeline) {
    // Per step: the part held while it runs (after the steps before it), else "".
    std::string held;
    for (const TaskMotionStep& step : motion.steps) {
      held_.push_back(held);
      if (step.kind == Kind::kAttach) held = step.object;
      if (step.kind == Kind::kDetach) held.clear();
    }
  }

  // A free camera on the task's working volume: the TCP's trace and the objects it attaches,
  // with 0.15 m about them, at the renderer's default azimuth and elevation.
  CameraSpec Framing(const Scene& scene, const std::vector<Eigen::Vector3d>& trace) const {
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : trace) box.extend(p);
    const mjModel* m = scene.model();
    const DataPtr d = MakeData(m);
    mj_kinematics(m, d.get());
    for (const TaskMotionStep& step : motion_.steps) {
      if (step.kind != Kind::kAttach) continue;
      for (const int g : ObjectGeoms(m, step.object))
        box.extend(Eigen::Vector3d(d->geom_xpos + 3 * g));
    }
    CameraSpec c;
    if (box.isEmpty()) return c;
    const double radius = std::max(0.25, 0.5 * box.diagonal().norm() + 0.15);
    c.lookat = box.center();
    c.distance = radius / std::sin(0.5 * m->vis.global.fovy * kPi / 180.0);
    return c;
  }

  // The gripper's two fingers at the TCP for the frame at time t in step `step`, in the model
  // and data of that step: closed on the part it carries, open 20 mm wider otherwise, closing in
  // the sleeps before an attach and opening in those before a detach.
  void Fingers(const Scene& scene, const mjModel* m, const mjData* d, double t, std::size_t step,
               Overlay* overlay) const {
    if (!scene.has_tcp() || step >= motion_.steps.size()) return;
    const Pose tcp = scene.tcp().WorldPose(d);
    const Eigen::Vector3d across = tcp.rot.col(1);
    // The part that matters now: the one held, else the next attached, else the last released.
    std::string part = held_[step];
    double closed = held_[step].empty() ? 0.0 : 1.0;
    std::size_t next = step;
    while (next < motion_.steps.size() &&
           (motion_.steps[next].kind == Kind::kSleep || motion_.steps[next].kind == Kind::kIo)) {
      ++next;
    }
    if (motion_.steps[step].kind == Kind::kSleep && next < motion_.steps.size()) {
      const TaskMotionStep& ahead = motion_.steps[next];
      const double f = PieceFraction(t, step);
      if (ahead.kind == Kind::kAttach) closed = f;
      if (ahead.kind == Kind::kDetach) closed = 1.0 - f;
    }
    for (std::size_t k = step; part.empty() && k < motion_.steps.size(); ++k) {
      if (motion_.steps[k].kind == Kind::kAttach) part = motion_.steps[k].object;
    }
    // Half the part's width across the fingers (20 mm without one).
    double half = 0.02;
    const std::vector<int> geoms = part.empty() ? std::vector<int>{} : ObjectGeoms(m, part);
    if (!geoms.empty()) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const int g : geoms) centre += Eigen::Vector3d(d->geom_xpos + 3 * g);
      centre /= static_cast<double>(geoms.size());
      half = 0.0;
      for (const int g : geoms) {
        const Eigen::Matrix3d r =
            Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g);
        const Eigen::Vector3d u = r.transpose() * across;  // the finger axis in the geom's frame
        const mjtNum* size = m->geom_size + 3 * g;
        double extent = m->geom_rbound[g];
        if (m->geom_type[g] == mjGEOM_BOX) {
          extent = std::abs(u[0]) * size[0] + std::abs(u[1]) * size[1] + std::abs(u[2]) * size[2];
        } else if (m->geom_type[g] == mjGEOM_SPHERE) {
          extent = size[0];
        } else if (m->geom_type[g] == mjGEOM_CAPSULE || m->geom_type[g] == mjGEOM_CYLINDER) {
          extent = size[0] + std::abs(u[2]) * size[1];
        }
        half = std::max(
            half, std::abs(across.dot(Eigen::Vector3d(d->geom_xpos + 3 * g) - centre)) + extent);
      }
    }
    const double gap = half + 0.02 * (1.0 - closed);
    const Eigen::Vector3d finger(0.01, 0.004, 0.025);  // half sizes: tool x, across, tool z
    for (const double side : {-1.0, 1.0}) {
      const Eigen::Vector3d at =
          tcp.pos + across * side * (gap + finger[1]) + tcp.rot.col(2) * 0.015;
      overlay->boxes.push_back({at, tcp.rot, finger, {0.22f, 0.22f, 0.25f, 1.0f}});
    }
  }

 private:
  using Kind = TaskMotionStep::Kind;

  // The geoms of a body (and its descendants) or of one geom, by name; empty when neither.
  static std::vector<int> ObjectGeoms(const mjModel* m, const std::string& name) {
    std::vector<int> out;
    const int body = mj_name2id(m, mjOBJ_BODY, name.c_str());
    if (body > 0) {
      for (int g = 0; g < m->ngeom; ++g) {
        for (int b = m->geom_bodyid[g]; b > 0; b = m->body_parentid[b]) {
          if (b == body) {
            out.push_back(g);
            break;
          }
        }
      }
      return out;
    }
    const int geom = mj_name2id(m, mjOBJ_GEOM, name.c_str());
    if (geom >= 0) out.push_back(geom);
    return out;
  }

  // How far through step `step`'s piece time t is, in [0, 1].
  double PieceFraction(double t, std::size_t step) const {
    for (const TaskTimeline::Piece& p : timeline_.pieces) {
      if (p.step == step && p.duration > 0) return std::clamp((t - p.start) / p.duration, 0.0, 1.0);
    }
    return 1.0;
  }

  const TaskMotion& motion_;
  const TaskTimeline& timeline_;
  std::vector<std::string> held_;
};

int RunTaskPlay(const TaskCliOptions& o) {
  if (o.video.empty() == o.frames.empty())
    throw InputError("give exactly one of --video F.mp4, --frames DIR");
  const LoadedTask task = LoadTaskInput(o);
  const std::shared_ptr<const Scene>& scene = task.scene;
  const TaskTimeline timeline = MakeTaskTimeline(scene, task.motion);
  const TaskView view(task.motion, timeline);
  Overlay overlay;
  const InverseKinematics ik(scene, scene->tcp());
  for (int k = 0; k <= 400; ++k) {
    const JointVector q = timeline.At(timeline.duration * k / 400, nullptr);
    overlay.trace.push_back(scene->base_pose().pos + scene->base_pose().rot * ik.Forward(q).pos);
  }
  RenderOptions ro;
  ro.width = o.width;
  ro.height = o.height;
  if (o.view == "task") ro.camera = view.Framing(*scene, overlay.trace);
  EglContext context;
  ro.high_quality = o.quality == "high" || (o.quality == "auto" && !context.software());
  Renderer renderer(scene, ro, context);
  // The zoom: a third of the picture, bottom right, the tool seen from 0.35 m.
  std::unique_ptr<Renderer> zoom;
  if (!o.no_zoom && scene->has_tcp() && o.width >= 48 && o.height >= 48) {
    RenderOptions zo = ro;
    zo.width = o.width / 3;
    zo.height = o.height / 3;
    zo.camera = CameraSpec{};
    zo.camera.distance = 0.35;
    zoom = std::make_unique<Renderer>(scene, zo, context);
  }
  std::unique_ptr<FrameSink> sink;
  if (!o.frames.empty()) {
    sink = std::make_unique<PngFolderSink>(o.frames);
  } else {
    sink = std::make_unique<VideoSink>(o.video, o.width, o.height, o.fps);
  }
  const DataPtr data = MakeData(scene->model());
  const int frames = FrameCount(timeline.duration, o.fps);
  const auto begun = std::chrono::steady_clock::now();
  auto said = begun;
  for (int k = 0; k < frames; ++k) {
    ThrowIfInterrupted();
    std::size_t step = 0;
    const double t = k / o.fps;
    const JointVector q = timeline.At(t, &step);
    // The model as the task has it at this step: the part carried, released or at home.
    const mjModel* m = timeline.scenes[step]->model();
    mju_copy(data->qpos, m->qpos0, m->nq);
    scene->SetArmQpos(q, data->qpos);
    mj_kinematics(m, data.get());
    mj_camlight(m, data.get());
    Overlay frame = overlay;
    if (!o.no_gripper) view.Fingers(*timeline.scenes[step], m, data.get(), t, step, &frame);
    if (!zoom) {
      sink->Write(renderer.Render(data.get(), frame));
    } else {
      Image picture = renderer.Render(data.get(), frame);
      zoom->LookAt(timeline.scenes[step]->tcp().WorldPoint(data.get()), 0.35);
      PasteInset(zoom->Render(data.get(), frame), &picture);
      sink->Write(picture);
    }
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && (k + 1 == frames || now - said >= std::chrono::seconds(1))) {
      said = now;
      const double s = std::chrono::duration<double>(now - begun).count();
      std::fprintf(stderr, "urplan task play: %d/%d frames, %.1f fps\n", k + 1, frames,
                   s > 0 ? (k + 1) / s : 0.0);
    }
  }
  sink->Finish();
  PrintJson({{"input", o.input},
             {"frames", frames},
             {"duration_s", timeline.duration},
             {"output", o.frames.empty() ? o.video : o.frames},
             {"renderer", context.renderer()}});
  return kExitOk;
}
#endif

}  // namespace

bool IsTaskInput(const std::string& path) {
  std::string text;
  try {
    text = ReadFileBytes(path);
  } catch (const InputError&) {
    return false;  // the command's own reading reports it
  }
  return LooksLikeTaskResult(text) ||
         text.find("# " + std::string(kStepMarker)) != std::string::npos;
}

int ExportTaskFor(const std::string& input, const std::string& scene, const std::string& out,
                  const std::string& name, double start_tolerance) {
  TaskCliOptions o;
  o.input = input;
  o.scene = scene;
  o.out = out;
  o.name = name;
  o.start_tolerance = start_tolerance;
  return RunTaskExport(o);
}

#ifdef URPLAN_HAVE_RENDER
int PlayTaskFor(const std::string& input, const std::string& scene, const std::string& video,
                const std::string& frames, int width, int height, double fps,
                const std::string& quality) {
  TaskCliOptions o;
  o.input = input;
  o.scene = scene;
  o.video = video;
  o.frames = frames;
  o.width = width;
  o.height = height;
  o.fps = fps;
  o.quality = quality;
  return RunTaskPlay(o);
}
#endif

int VerifyTaskFor(const std::string& input, const std::string& scene) {
  TaskCliOptions o;
  o.input = input;
  o.scene = scene;
  return RunTaskVerify(o);
}

void RegisterTask(CLI::App& root, Commands& commands) {
  CLI::App* task = root.add_subcommand(
      "task", "Tasks: moves, straight lines, gripper I/O and carried parts, certified end to end");
  task->require_subcommand(1);
  auto o = std::make_shared<TaskCliOptions>();

  CLI::App* plan = task->add_subcommand(
      "plan", "Plan every move, build every line and certify the whole task (parts attached)");
  plan->add_option("task", o->task, "Task JSON (mjcf/tasks/pick_place.json)")->required();
  plan->add_option("--scene", o->scene, "MJCF scene file (default: the task's)");
  plan->add_option("--out", o->out, "Task result JSON to write (only when certified)");
  plan->add_option("--planner", o->planner,
                   "Planner for moves that name none (default: the task's)");
  plan->add_option("--seed", o->seed, "Planner seed (default: the task's)")
      ->each([o](const std::string&) { o->seed_given = true; });
  plan->add_option("--padding", o->padding,
                   "Clearance every configuration keeps [m] (default: the task's)")
      ->check(CLI::Range(0.0, 0.1))
      ->each([o](const std::string&) { o->padding_given = true; });
  plan->footer(
      "Example:\n"
      "  urplan task plan mjcf/tasks/pick_place.json --out out/pick_place.json\n"
      "Exit 0 certified, 1 a step cannot be planned or certified (named; nothing written), 2 bad "
      "input.");
  commands.push_back({plan, [o] { return RunTaskPlan(*o); }});

  CLI::App* exp = task->add_subcommand(
      "export",
      "Re-certify a task result and write it as one URScript program (movej, movel, I/O)");
  exp->add_option("result", o->input, "Task result JSON (from urplan task plan)")->required();
  exp->add_option("--out", o->out, "URScript file to write")->required();
  exp->add_option("--scene", o->scene, "MJCF scene file (default: the result's)");
  exp->add_option("--name", o->name, "Program name (def NAME():)")->capture_default_str();
  exp->add_option("--start-tolerance", o->start_tolerance,
                  "Start guard: the program halts unless every joint is within this many rad of "
                  "the start (the box is certified)")
      ->check(CLI::Range(1e-9, kMaxStartTolerance))
      ->capture_default_str();
  exp->footer(
      "Example:\n"
      "  urplan task export out/pick_place.json --out out/pick_place.script");
  commands.push_back({exp, [o] { return RunTaskExport(*o); }});

  CLI::App* ver = task->add_subcommand(
      "verify", "Re-certify a task result or task program from scratch, parts attached; exit 0/1");
  ver->add_option("input", o->input, "Task result JSON or task program (.script)")->required();
  ver->add_option("--scene", o->scene,
                  "MJCF scene file (a program needs it; default: the result's)");
  ver->add_option("--tcp", o->tcp,
                  "The TCP: a site, or BODY:X,Y,Z (default: a result's, else 'tcp'; give the one "
                  "the task was planned with)");
  ver->add_option("--padding", o->padding,
                  "Clearance to certify [m] (default: the result's, or 0.001)")
      ->check(CLI::Range(0.0, 0.1))
      ->each([o](const std::string&) { o->padding_given = true; });
  ver->footer(
      "Examples:\n"
      "  urplan task verify out/pick_place.json\n"
      "  urplan task verify out/pick_place.script --scene mjcf/scenes/pick_place.xml");
  commands.push_back({ver, [o] { return RunTaskVerify(*o); }});

#ifdef URPLAN_HAVE_RENDER
  CLI::App* play = task->add_subcommand(
      "play",
      "Play a task result or program back headless: the arm, and the part where the task has it");
  play->add_option("input", o->input, "Task result JSON or task program (.script)")->required();
  play->add_option("--scene", o->scene,
                   "MJCF scene file (a program needs it; default: the result's)");
  play->add_option("--tcp", o->tcp,
                   "The TCP: a site, or BODY:X,Y,Z (default: a result's, else 'tcp'; give the one "
                   "the task was planned with)");
  play->add_option("--video", o->video, "MP4 (H.264) file, through ffmpeg");
  play->add_option("--frames", o->frames, "Folder for frame_00000.png, ...");
  play->add_option("--width", o->width, "Image width [px]")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  play->add_option("--height", o->height, "Image height [px]")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  play->add_option("--fps", o->fps, "Frames per second of motion")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  play->add_option("--quality", o->quality,
                   "high, fast, or auto (high on a GPU, fast on a CPU renderer)")
      ->check(CLI::IsMember({"auto", "high", "fast"}))
      ->capture_default_str();
  play->add_option("--view", o->view,
                   "task: a camera on the TCP's path and the parts (0.15 m about them); arm: the "
                   "arm's whole reach, as urplan play")
      ->check(CLI::IsMember({"task", "arm"}))
      ->capture_default_str();
  play->add_flag("--no-gripper", o->no_gripper,
                 "Do not draw the gripper's fingers (two boxes at the TCP, closed on the part "
                 "while it is carried, closing and opening in the sleeps before the attach and "
                 "the detach; drawn only, not part of the model)");
  play->add_flag("--no-zoom", o->no_zoom,
                 "No zoom on the tool (a third of the picture, bottom right: the tool and the "
                 "part from 0.35 m)");
  play->add_flag("--quiet", o->quiet, "No progress on stderr");
  play->footer(
      "Example:\n"
      "  urplan task play out/pick_place.json --video out/pick_place.mp4");
  commands.push_back({play, [o] { return RunTaskPlay(*o); }});
#endif
}

}  // namespace urplan::cli
