// urplan bench play: prints what BenchPlay (src/app/bench_play.h) measures, frames per second of
// headless capture (EGL), rendering alone and rendering into PNG frames, for the seed problem's
// planned trajectory (or a given one).
#include <cstdio>

#include "cli/cli.h"
#include "src/app/bench_play.h"

namespace urplan::cli {
namespace {

struct BenchPlayOptions {
  PlayBenchRequest request;
  bool json = false;
};

int RunBenchPlay(const BenchPlayOptions& o) {
  const nlohmann::ordered_json out = BenchPlay(o.request);
  if (o.json) {
    PrintJson(out);
  } else {
    std::printf(
        "%s (%s, %s quality), %dx%d, %d frames: render %.1f fps, PNG frames %.1f fps "
        "(%.0f KiB each)\n",
        out["renderer"].get<std::string>().c_str(), out["platform"].get<std::string>().c_str(),
        out["quality"].get<std::string>().c_str(), out["width"].get<int>(),
        out["height"].get<int>(), out["frames"].get<int>(), out["render_fps"].get<double>(),
        out["png_fps"].get<double>(), out["png_kib_per_frame"].get<double>());
  }
  return kExitOk;
}

}  // namespace

void RegisterBenchPlay(CLI::App& bench, Commands& commands) {
  auto o = std::make_shared<BenchPlayOptions>();
  CLI::App* app = bench.add_subcommand(
      "play", "Frames per second of headless capture: rendering alone and into PNG frames");
  app->add_option("--problem", o->request.problem, "Problem whose planned path is played")
      ->capture_default_str();
  app->add_option("--trajectory", o->request.trajectory, "Play this trajectory JSON instead");
  app->add_option("--width", o->request.width, "Width [px]")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--height", o->request.height, "Height [px]")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--frames", o->request.frames, "Frames to render")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  app->add_option("--quality", o->request.quality, "fast or high")
      ->check(CLI::IsMember({"high", "fast"}))
      ->capture_default_str();
  app->add_option("--egl-device", o->request.egl_device, "EGL device index")
      ->check(CLI::Range(0, 1000));
  app->add_flag("--json", o->json, "Print the figures as JSON");
  app->footer("Example:\n  urplan bench play --width 640 --height 480 --frames 300");
  commands.push_back({app, [o] { return RunBenchPlay(*o); }});
}

}  // namespace urplan::cli
