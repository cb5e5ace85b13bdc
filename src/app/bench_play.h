// The benchmark behind `urplan bench play`: frames per second of headless capture (EGL),
// rendering alone and rendering into PNG frames, for a problem's planned trajectory (or a given
// one). Only with rendering (URPLAN_HAVE_RENDER); nothing here prints (cli/cmd_bench_play.cc does).
#pragma once

#ifdef URPLAN_HAVE_RENDER

#include <nlohmann/json.hpp>
#include <string>

namespace urplan {

struct PlayBenchRequest {
  // The problem whose rrt-connect path is played (seed 1), unless `trajectory` names a
  // trajectory JSON to play instead (on the problem's scene).
  std::string problem = "mjcf/problems/seed.json";
  std::string trajectory;
  std::string quality = "fast";   // "high" or "fast"
  int width = 640, height = 480;  // pixels, 16 to 8192
  int frames = 150;               // frames to render (>= 2), spread over the whole motion
  int egl_device = -1;            // EGL device index; -1: as EglContext picks one
};

// {"renderer", "platform", "software_renderer", "quality", "width", "height", "frames",
//  "render_fps" (rendering alone), "png_fps" (a playback into PNG frames in a temporary folder,
//  removed afterwards), "png_kib_per_frame"}. InputError for a bad request or a problem or
// trajectory that cannot be loaded, RenderError when rendering cannot start, std::runtime_error
// when the problem was not solved or no temporary folder could be made.
nlohmann::ordered_json BenchPlay(const PlayBenchRequest& request);

}  // namespace urplan

#endif  // URPLAN_HAVE_RENDER
