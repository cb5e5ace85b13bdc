// The benchmark of src/app/bench_play.h: headless capture, rendering alone and into PNG frames
// (only with rendering).
#include "src/app/bench_play.h"

#ifdef URPLAN_HAVE_RENDER

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "planners/planner.h"
#include "src/core/types.h"
#include "src/io/trajectory_file.h"
#include "src/model/problem.h"
#include "src/render/frame_sink.h"
#include "src/render/playback.h"
#include "src/render/renderer.h"

namespace urplan {

nlohmann::ordered_json BenchPlay(const PlayBenchRequest& request) {
  if (request.quality != "high" && request.quality != "fast") {
    throw InputError("bench play: quality must be high or fast, not '" + request.quality + "'");
  }
  if (request.frames < 2) throw InputError("bench play: frames must be at least 2");
  const Problem problem = LoadProblem(request.problem);
  const auto scene = Scene::Load(problem.scene_path, problem.scene_options);
  Path path;
  if (request.trajectory.empty()) {
    const PlanResult plan = PlanPath("rrt-connect", scene, problem.start, problem.goal, {});
    if (plan.status != PlanStatus::kSolved)
      throw std::runtime_error("the seed problem was not solved");
    path = plan.path;
  } else {
    path = LoadTrajectory(request.trajectory, *scene);
  }
  const Timeline timeline = Timeline::OfPath(path, MoveParameters{});
  // Frames spread over the whole motion, whatever its length.
  const double fps = (request.frames - 1) / std::max(timeline.duration(), 1e-9);
  EglContext context(request.egl_device);
  RenderOptions ro;
  ro.width = request.width;
  ro.height = request.height;
  ro.high_quality = request.quality == "high";
  Renderer renderer(scene, ro, context);
  Overlay overlay;
  overlay.trace = TcpTrace(scene, timeline);
  PlaybackOptions po;
  po.fps = fps;
  renderer.Render(path.front(), overlay);  // warm-up: shader compilation, buffers

  // Rendering alone (with the contact checks of a playback left out).
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < request.frames; ++k) renderer.Render(timeline.At(k / fps), overlay);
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

  const double render_fps = request.frames / render_s, png_fps = png.frames / png.wall_s;
  return {{"renderer", context.renderer()},
          {"platform", context.platform()},
          {"software_renderer", context.software()},
          {"quality", ro.high_quality ? "high" : "fast"},
          {"width", request.width},
          {"height", request.height},
          {"frames", png.frames},
          {"render_fps", render_fps},
          {"png_fps", png_fps},
          {"png_kib_per_frame", bytes / 1024.0 / png.frames}};
}

}  // namespace urplan

#endif  // URPLAN_HAVE_RENDER
