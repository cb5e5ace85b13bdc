// urplan bench play: frames per second of headless capture (EGL), rendering alone and rendering
// into PNG frames, for the seed problem's planned trajectory (or a given one).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/cli.h"
#include "planners/planner.h"
#include "src/io/trajectory_file.h"
#include "src/render/frame_sink.h"
#include "src/render/playback.h"
#include "src/render/renderer.h"

namespace urplan::cli {
namespace {

struct BenchPlayOptions {
  std::string problem = "mjcf/problems/seed.json", trajectory, quality = "fast";
  int width = 640, height = 480, frames = 150, egl_device = -1;
  bool json = false;
};

int RunBenchPlay(const BenchPlayOptions& o) {
  const Problem problem = LoadProblem(o.problem);
  const auto scene = Scene::Load(problem.scene_path, problem.scene_options);
  Path path;
  if (o.trajectory.empty()) {
    const PlanResult plan = PlanPath("rrt-connect", scene, problem.start, problem.goal, {});
    if (plan.status != PlanStatus::kSolved)
      throw std::runtime_error("the seed problem was not solved");
    path = plan.path;
  } else {
    path = LoadTrajectory(o.trajectory, *scene);
  }
  const Timeline timeline = Timeline::OfPath(path, MoveParameters{});
  // Frames spread over the whole motion, whatever its length.
  const double fps = (o.frames - 1) / std::max(timeline.duration(), 1e-9);
  EglContext context(o.egl_device);
  RenderOptions ro;
  ro.width = o.width;
  ro.height = o.height;
  ro.high_quality = o.quality == "high";
  Renderer renderer(scene, ro, context);
  Overlay overlay;
  overlay.trace = TcpTrace(scene, timeline);
  PlaybackOptions po;
  po.fps = fps;
  renderer.Render(path.front(), overlay);  // warm-up: shader compilation, buffers

  // Rendering alone (with the contact checks of a playback left out).
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < o.frames; ++k) renderer.Render(timeline.At(k / fps), overlay);
  const double render_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  char pattern[] = "/tmp/urplan_bench_play_XXXXXX";
  const char* folder = mkdtemp(pattern);
  if (!folder) throw std::runtime_error("cannot make a temporary folder");
  PngFolderSink sink(folder);
  const PlaybackReport png = Play(scene, timeline, &renderer, &sink, overlay, po);
  std::uintmax_t bytes = 0;
  for (const auto& f : std::filesystem::directory_iterator(folder)) bytes += f.file_size();
  std::filesystem::remove_all(folder);

  const double render_fps = o.frames / render_s, png_fps = png.frames / png.wall_s;
  const nlohmann::ordered_json out = {{"renderer", context.renderer()},
                                      {"platform", context.platform()},
                                      {"software_renderer", context.software()},
                                      {"quality", ro.high_quality ? "high" : "fast"},
                                      {"width", o.width},
                                      {"height", o.height},
                                      {"frames", png.frames},
                                      {"render_fps", render_fps},
                                      {"png_fps", png_fps},
                                      {"png_kib_per_frame", bytes / 1024.0 / png.frames}};
  if (o.json) {
    PrintJson(out);
  } else {
    std::printf(
        "%s (%s, %s quality), %dx%d, %d frames: render %.1f fps, PNG frames %.1f fps "
        "(%.0f KiB each)\n",
        context.renderer().c_str(), context.platform().c_str(), ro.high_quality ? "high" : "fast",
        o.width, o.height, png.frames, render_fps, png_fps, bytes / 1024.0 / png.frames);
  }
  return kExitOk;
}

}  // namespace

void RegisterBenchPlay(CLI::App& bench, Commands& commands) {
  auto o = std::make_shared<BenchPlayOptions>();
  CLI::App* app = bench.add_subcommand(
      "play", "Frames per second of headless capture: rendering alone and into PNG frames");
  app->add_option("--problem", o->problem, "Problem whose planned path is played")
      ->capture_default_str();
  app->add_option("--trajectory", o->trajectory, "Play this trajectory JSON instead");
  app->add_option("--width", o->width, "Width [px]")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--height", o->height, "Height [px]")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--frames", o->frames, "Frames to render")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  app->add_option("--quality", o->quality, "fast or high")
      ->check(CLI::IsMember({"high", "fast"}))
      ->capture_default_str();
  app->add_option("--egl-device", o->egl_device, "EGL device index")->check(CLI::Range(0, 1000));
  app->add_flag("--json", o->json, "Print the figures as JSON");
  app->footer("Example:\n  urplan bench play --width 640 --height 480 --frames 300");
  commands.push_back({app, [o] { return RunBenchPlay(*o); }});
}

}  // namespace urplan::cli
