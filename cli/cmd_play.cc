// urplan play: plays a trajectory (JSON) or a program (URScript) back in MuJoCo and captures it
// headless with EGL: PNG frames, an MP4 video, or one overview picture.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/cli.h"
#include "src/app/send.h"
#include "src/core/joint_input.h"
#include "src/io/trajectory_file.h"
#include "src/io/urscript.h"
#include "src/kinematics/kinematics.h"
#include "src/platform/atomic_file.h"
#include "src/platform/interrupt.h"
#include "src/render/frame_sink.h"
#include "src/render/playback.h"
#include "src/render/renderer.h"

namespace urplan::cli {
namespace {

struct PlayOptions {
  std::string scene, trajectory, frames, video, image, camera, lookat, quality = "auto";
  std::string log, plot;  // a run log of send --follow, and its deviation plot
  SceneFlags scene_flags;
  int width = 640, height = 480, egl_device = -1;
  double fps = 30.0;
  std::optional<double> azimuth, elevation, distance;
  MoveParameters move;
  bool move_given = false, dynamic = false, no_feedforward = false, tree = false, no_trace = false,
       quiet = false;
};

// The motion to play: a program's own, or the trajectory timed with its recorded movej
// parameters (or the options', or the report's defaults); a trajectory's search trees too.
Timeline LoadTimeline(const PlayOptions& o, const Scene& scene, Path* goal_side,
                      std::vector<SearchTree>* trees) {
  if (IsScriptPath(o.trajectory)) {
    const ScriptMotion motion = MotionOf(LoadUrScript(o.trajectory), o.trajectory);
    // The goal of a program that returns is where it first holds.
    std::size_t goal = motion.path.size() - 1;
    for (std::size_t i = 0; i < motion.path.size(); ++i) {
      if (motion.hold[i] > 0 && i > 0) {
        goal = i;
        break;
      }
    }
    goal_side->assign(motion.path.begin(), motion.path.begin() + goal + 1);
    return Timeline::OfProgram(motion);
  }
  const TrajectoryFile trajectory = ReadTrajectoryFile(o.trajectory, scene);
  MoveParameters move = o.move;
  if (!o.move_given && trajectory.timing) {
    move.a = trajectory.timing->move.a;
    move.v = trajectory.timing->move.v;
    move.t = trajectory.timing->move.t;
  }
  *goal_side = trajectory.path;
  *trees = trajectory.trees;
  return Timeline::OfPath(trajectory.path, move);
}

// The search trees stored by urplan plan --save-tree, as TCP line segments.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> TreeLines(
    const std::string& file, const std::vector<SearchTree>& trees,
    const std::shared_ptr<const Scene>& scene) {
  if (IsScriptPath(file)) {
    throw InputError("--tree draws the trees of a trajectory JSON planned with --save-tree; " +
                     file + " is a program");
  }
  if (trees.empty()) {
    throw InputError(file + " has no search trees: plan with --save-tree (rrt, rrt-connect)");
  }
  Kinematics kinematics(scene);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> lines;
  for (const SearchTree& tree : trees) {
    std::vector<Eigen::Vector3d> tcp;
    for (const JointVector& q : tree.nodes) tcp.push_back(kinematics.TcpPose(q).pos);
    for (std::size_t i = 0; i < tcp.size(); ++i) {
      if (tree.parents[i] >= 0) lines.push_back({tcp[tree.parents[i]], tcp[i]});
    }
  }
  return lines;
}

// Frames to a folder of PNGs (--frames) or to an MP4 (--video).
std::unique_ptr<FrameSink> MakeSink(const PlayOptions& o) {
  if (!o.frames.empty()) return std::make_unique<PngFolderSink>(o.frames);
  return std::make_unique<VideoSink>(o.video, o.width, o.height, o.fps);
}

int RunPlay(PlayOptions o) {
  const int outputs = !o.frames.empty() + !o.video.empty() + !o.image.empty();
  if (outputs != 1)
    throw InputError("give exactly one of --frames DIR, --video F.mp4, --image F.png");
  if (!o.image.empty() && o.dynamic) throw InputError("--image is a still picture: drop --dynamic");
  if (IsTaskInput(o.trajectory)) {
    // A task result or task program: the part drawn where the task has it (urplan task play).
    if (!o.image.empty() || o.dynamic || o.tree || !o.log.empty() || !o.camera.empty() ||
        o.azimuth || o.elevation || o.distance || !o.lookat.empty()) {
      throw InputError(o.trajectory +
                       " is a task: it plays as a video or frames (--image, --dynamic, --tree, "
                       "--log and the camera options are for trajectories and programs)");
    }
    return PlayTaskFor(o.trajectory, o.scene, o.video, o.frames, o.width, o.height, o.fps,
                       o.quality);
  }
  if (!o.camera.empty() && (o.azimuth || o.elevation || o.distance || !o.lookat.empty())) {
    throw InputError("--camera names a model camera; the free camera options go without it");
  }
  std::optional<RunLog> run;
  if (!o.log.empty()) {
    if (o.dynamic || o.tree) throw InputError("--log plays a recorded run: drop --dynamic, --tree");
    run = LoadRunLog(o.log);
    if (run->samples.empty()) {
      throw InputError(o.log +
                       ": the log holds no samples to draw (the run failed before its "
                       "first: " +
                       run->failure + ")");
    }
  } else if (!o.plot.empty()) {
    throw InputError("--plot draws a run log's deviation: give --log RUN.json");
  }
  const auto scene = Scene::Load(o.scene, o.scene_flags.options());
  Path goal_side;
  std::vector<SearchTree> trees;
  const Timeline timeline = LoadTimeline(o, *scene, &goal_side, &trees);

  RenderOptions ro;
  ro.width = o.width;
  ro.height = o.height;
  ro.camera.name = o.camera;
  ro.camera.azimuth = o.azimuth;
  ro.camera.elevation = o.elevation;
  ro.camera.distance = o.distance;
  if (!o.lookat.empty()) {
    ro.camera.lookat = ParsePoint(o.lookat, "--lookat");
  }
  Overlay overlay;
  if (!o.no_trace) overlay.trace = TcpTrace(scene, timeline);
  if (o.tree) overlay.lines = TreeLines(o.trajectory, trees, scene);

  EglContext context(o.egl_device);
  ro.high_quality =
      o.quality == "high" || (o.quality == "auto" && (!context.software() || !o.image.empty()));
  if (!o.quiet) {
    std::cerr << "urplan play: rendering with " << context.renderer() << " (" << context.platform()
              << ")"
              << (context.software() ? "; a software renderer, about 100x slower than a GPU" : "")
              << "\n";
  }
  Renderer renderer(scene, ro, context);
  if (renderer.enlarged() && !o.quiet) {
    std::cerr << "urplan play: the model's offscreen buffer (<visual><global offwidth offheight>) "
                 "is smaller than "
              << o.width << "x" << o.height << "; rendering with an enlarged copy\n";
  }

  nlohmann::ordered_json doc;
  if (run) {
    // The recorded run: the arm as it was (solid), as it was planned at that moment (ghosted).
    const std::vector<RunSample>& samples = run->samples;
    std::size_t worst = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (samples[i].distance > samples[worst].distance) worst = i;
    }
    auto frame = [&](const RunSample& s) {
      Overlay with = overlay;
      with.ghosts.push_back({s.target_q, 0.3f});
      return renderer.Render(s.actual_q, with);
    };
    int frames = 0;
    if (!o.image.empty()) {
      WriteFileAtomically(o.image, EncodePng(frame(samples[worst]), 6));
      frames = 1;
    } else {
      const CooperativeInterrupts cooperative;
      const std::unique_ptr<FrameSink> sink = MakeSink(o);
      const double t0 = samples.front().t, t1 = samples.back().t;
      std::size_t at = 0;
      for (int k = 0; t0 + k / o.fps <= t1 + 1e-9; ++k) {
        ThrowIfInterrupted();
        const double t = t0 + k / o.fps;
        while (at + 1 < samples.size() && samples[at + 1].t <= t + 1e-9) ++at;
        sink->Write(frame(samples[at]));
        ++frames;
      }
      sink->Finish();
    }
    if (!o.plot.empty()) WriteFileAtomically(o.plot, DeviationPlotSvg(*run));
    doc = {{"log", o.log},
           {"samples", samples.size()},
           {"completed", run->completed},
           {"max_distance", samples[worst].distance},
           {"max_distance_t", samples[worst].t},
           {"tube", run->tube},
           {"frames", frames},
           {"output", !o.image.empty()   ? o.image
                      : o.frames.empty() ? o.video
                                         : o.frames},
           {"plot", o.plot.empty() ? nullptr : nlohmann::ordered_json(o.plot)}};
  } else if (!o.image.empty()) {
    // The picture for a report: the arm at the start, ghosts along the way, the goal.
    const auto t0 = std::chrono::steady_clock::now();
    AddOverviewGhosts(goal_side, &overlay);
    const Image& image = renderer.Render(goal_side.front(), overlay);
    WriteFileAtomically(o.image, EncodePng(image, 6));
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    doc = {{"image", o.image},
           {"width", o.width},
           {"height", o.height},
           {"frames", 1},
           {"duration_s", timeline.duration()},
           {"wall_s", wall}};
  } else {
    // A signal stops the playback at the next frame; the sink then removes what it wrote.
    const CooperativeInterrupts cooperative;
    const std::unique_ptr<FrameSink> sink = MakeSink(o);
    PlaybackOptions po;
    po.fps = o.fps;
    po.dynamic = o.dynamic;
    po.feedforward = !o.no_feedforward;
    auto last = std::chrono::steady_clock::now();
    const auto start = last;
    if (!o.quiet) {
      po.progress = [&](int done, int total) {
        const auto now = std::chrono::steady_clock::now();
        if (done < total && now - last < std::chrono::seconds(1)) return;
        last = now;
        const double s = std::chrono::duration<double>(now - start).count();
        std::fprintf(stderr, "urplan play: %d/%d frames, %.1f fps\n", done, total,
                     s > 0 ? done / s : 0.0);
      };
    }
    const PlaybackReport r = Play(scene, timeline, &renderer, sink.get(), overlay, po);
    nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
    for (const PlaybackContact& c : r.contacts) {
      contacts.push_back(
          {{"geom1", c.geom1}, {"geom2", c.geom2}, {"time_s", c.time}, {"depth", c.depth}});
    }
    doc = {{"frames", r.frames},
           {"duration_s", r.duration},
           {"fps", o.fps},
           {"render_fps", r.wall_s > 0 ? r.frames / r.wall_s : 0.0},
           {"wall_s", r.wall_s},
           {"width", o.width},
           {"height", o.height},
           {"output", o.frames.empty() ? o.video : o.frames},
           {"mode", o.dynamic ? "dynamic" : "kinematic"},
           {"contacts", contacts}};
    if (o.dynamic) {
      doc["max_tracking_error"] = JointsJson(r.max_tracking_error);
      doc["peak_torque"] = JointsJson(r.peak_torque);
      doc["feedforward"] = !o.no_feedforward;
    }
  }
  doc["renderer"] = context.renderer();
  doc["platform"] = context.platform();
  doc["software_renderer"] = context.software();
  doc["quality"] = ro.high_quality ? "high" : "fast";
  PrintJson(doc);
  return kExitOk;
}

}  // namespace

void RegisterPlay(CLI::App& root, Commands& commands) {
  auto o = std::make_shared<PlayOptions>();
  CLI::App* app = root.add_subcommand(
      "play", "Play a trajectory or program back in MuJoCo, headless: PNG frames, MP4, a picture");
  app->add_option("trajectory", o->trajectory, "Trajectory JSON or URScript program (.script)")
      ->required();
  app->add_option("--scene", o->scene, "MJCF scene file")->required();
  o->scene_flags.Add(app);
  app->add_option("--frames", o->frames, "Folder for frame_00000.png, ...");
  app->add_option("--video", o->video, "MP4 (H.264) file, through ffmpeg");
  app->add_option("--image", o->image, "One overview picture (PNG): start, ghosts, goal, trace");
  app->add_option("--width", o->width, "Image width [px]")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--height", o->height, "Image height [px]")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--fps", o->fps, "Frames per second of motion")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app->add_option("--camera", o->camera, "A camera of the model, by name (default: its first)");
  app->add_option("--azimuth", o->azimuth, "Free camera azimuth [deg]");
  app->add_option("--elevation", o->elevation, "Free camera elevation [deg]");
  app->add_option("--distance", o->distance, "Free camera distance [m]")
      ->check(CLI::PositiveNumber);
  app->add_option("--lookat", o->lookat, "Free camera target X,Y,Z [m]");
  app->add_flag("--dynamic", o->dynamic,
                "Simulate: position actuators track the motion under gravity; report tracking "
                "error and contacts");
  app->add_flag("--no-feedforward", o->no_feedforward,
                "Dynamic: servos alone, without the inverse-dynamics torques of the motion");
  app->add_flag("--tree", o->tree, "Draw the search trees saved by urplan plan --save-tree");
  app->add_flag("--no-trace", o->no_trace, "Do not draw the TCP trace");
  app->add_option("--quality", o->quality,
                  "high (shadows, reflections, 4x MSAA), fast, or auto (high on a GPU and for "
                  "--image, fast on a CPU renderer)")
      ->check(CLI::IsMember({"auto", "high", "fast"}))
      ->capture_default_str();
  app->add_option("--egl-device", o->egl_device,
                  "EGL device index (also URPLAN_EGL_DEVICE); default: first GPU, else CPU")
      ->check(CLI::Range(0, 1000));
  auto* a = app->add_option("--a", o->move.a, "movej acceleration for a trajectory JSON");
  auto* v = app->add_option("--v", o->move.v, "movej speed for a trajectory JSON");
  a->check(CLI::PositiveNumber);
  v->check(CLI::PositiveNumber);
  app->add_flag("--quiet", o->quiet, "No progress or renderer messages on stderr");
  app->add_option("--log", o->log,
                  "Play a run recorded by send --follow --log: the arm as it moved, the plan "
                  "ghosted (--image: at its largest deviation)");
  app->add_option("--plot", o->plot, "With --log: the deviation over time as an SVG plot");
  app->footer(
      "Examples:\n"
      "  urplan play --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json --frames "
      "out/frames\n"
      "  urplan play --scene mjcf/scenes/seed_workspace.xml out/seed.script --video out/seed.mp4\n"
      "  urplan play --scene mjcf/scenes/seed_workspace.xml out/seed_trajectory.json --image "
      "out/seed.png --width 1280 --height 720\n"
      "  urplan play --scene S.xml t.json --frames f --dynamic --azimuth 90 --elevation -20\n"
      "  urplan play --scene S.xml p.script --log run.json --video run.mp4 --plot run.svg");
  commands.push_back({app, [o, a, v] {
                        o->move_given = a->count() > 0 || v->count() > 0;
                        return RunPlay(*o);
                      }});
}

}  // namespace urplan::cli
