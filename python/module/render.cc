// Rendering (with URPLAN_HAVE_RENDER): pictures of the arm at a configuration or of a
// trajectory's overview, a Renderer kept for many, and PNG files; have_render says whether the
// module has them.
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "python/module/bindings.h"

#ifdef URPLAN_HAVE_RENDER
#include "src/platform/atomic_file.h"
#include "src/render/egl_context.h"
#include "src/render/playback.h"
#include "src/render/png_io.h"
#include "src/render/renderer.h"
#endif

namespace urplan::python {

#ifdef URPLAN_HAVE_RENDER
namespace {

py::array_t<std::uint8_t> ImageArray(const Image& image) {
  py::array_t<std::uint8_t> out(
      {py::ssize_t{image.height}, py::ssize_t{image.width}, py::ssize_t{3}});
  std::copy(image.rgb.begin(), image.rgb.end(), out.mutable_data());
  return out;
}

Image ImageArg(py::handle obj) {
  const bool ok = py::isinstance<py::array_t<std::uint8_t>>(obj) &&
                  py::reinterpret_borrow<py::array>(obj).ndim() == 3 &&
                  py::reinterpret_borrow<py::array>(obj).shape(2) == 3;
  if (!ok) {
    std::string got = TypeName(obj);
    if (py::hasattr(obj, "shape")) got = ShapeText(py::tuple(obj.attr("shape")));
    if (py::hasattr(obj, "dtype")) got += " " + py::str(obj.attr("dtype")).cast<std::string>();
    throw InputError("image must be an array of shape (height, width, 3), dtype uint8, got " + got);
  }
  const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast> a =
      py::reinterpret_borrow<py::array>(obj);
  Image image;
  image.height = static_cast<int>(a.shape(0));
  image.width = static_cast<int>(a.shape(1));
  image.rgb.assign(a.data(), a.data() + a.size());
  return image;
}

// The picture's options (width, height, camera, quality, trace), as render() takes them.
RenderOptions RenderOptionsArg(py::handle width_arg, py::handle height_arg,
                               const py::kwargs& kwargs, std::string* quality_out,
                               bool* trace_out) {
  RenderOptions ro;
  ro.width = static_cast<int>(IntArg(width_arg, "width", 16, 8192));
  ro.height = static_cast<int>(IntArg(height_arg, "height", 16, 8192));
  std::string quality = "auto";
  bool trace = true;
  ApplyOptions(
      kwargs,
      {{"camera", [&](py::handle v) { ro.camera.name = StringArg(v, "camera"); }},
       {"azimuth", [&](py::handle v) { ro.camera.azimuth = NumberArg(v, "azimuth"); }},
       {"elevation", [&](py::handle v) { ro.camera.elevation = NumberArg(v, "elevation"); }},
       {"distance",
        [&](py::handle v) { ro.camera.distance = RangeArg(v, "distance", 0.0, 1e6, true); }},
       {"lookat",
        [&](py::handle v) {
          const py::tuple shape = ShapeOf(v, "lookat", "(3,)");
          if (shape.size() != 1 || shape[0].cast<py::ssize_t>() != 3) {
            throw InputError("lookat must have shape (3,), got " + ShapeText(shape));
          }
          Eigen::Vector3d p;
          const py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
          for (int i = 0; i < 3; ++i) p[i] = NumberArg(seq[i], "lookat[" + std::to_string(i) + "]");
          ro.camera.lookat = p;
        }},
       {"quality",
        [&](py::handle v) {
          quality = StringArg(v, "quality");
          if (quality != "auto" && quality != "high" && quality != "fast") {
            throw InputError("quality must be 'auto', 'high' or 'fast', got '" + quality + "'");
          }
        }},
       {"trace", [&](py::handle v) { trace = BoolArg(v, "trace"); }}},
      "render option");
  if (!ro.camera.name.empty() && ro.camera.free()) {
    throw InputError("camera names a model camera; the free camera options go without it");
  }
  *quality_out = quality;
  *trace_out = trace;
  return ro;
}

// What a picture shows: the arm at q, or a trajectory's overview (start, ghosts, goal, trace).
struct PictureRequest {
  bool overview = false;
  JointVector q = JointVector::Zero();
  Path path;
  MoveParameters move;
};

PictureRequest PictureArg(const std::shared_ptr<PyScene>& py_scene, py::handle what, bool deg) {
  PictureRequest out;
  out.overview = py::isinstance<PyTrajectory>(what);
  if (out.overview) {
    const PyTrajectory t = TrajectoryArg(what, py_scene);
    out.path = t.file.path;
    // Timed with its recorded movej parameters, as `urplan play` does.
    if (t.file.timing) {
      out.move.a = t.file.timing->move.a;
      out.move.v = t.file.timing->move.v;
      out.move.t = t.file.timing->move.t;
    }
  } else if (py::isinstance<py::str>(what) || py::hasattr(what, "__fspath__")) {
    throw InputError(
        "render takes a configuration or a Trajectory; read a file with "
        "load_trajectory(path, scene)");
  } else {
    out.q = Radians(JointsArg(what, "q"), deg);
  }
  return out;
}

// The picture on a renderer (the GIL released by the caller).
Image RenderPicture(const std::shared_ptr<const Scene>& scene, Renderer& renderer,
                    const PictureRequest& request, bool trace) {
  Overlay overlay;
  JointVector q = request.q;
  if (request.overview) {
    const Timeline timeline = Timeline::OfPath(request.path, request.move);
    if (trace) overlay.trace = TcpTrace(scene, timeline);
    AddOverviewGhosts(request.path, &overlay);
    q = request.path.front();
  }
  return renderer.Render(q, overlay);
}

// One picture on an EGL context and renderer of its own, the GIL released.
Image RenderOnce(const std::shared_ptr<const Scene>& scene, const PictureRequest& request,
                 RenderOptions ro, const std::string& quality, bool trace) {
  py::gil_scoped_release release;
  EglContext context;
  ro.high_quality =
      quality == "high" || (quality == "auto" && (!context.software() || request.overview));
  Renderer renderer(scene, ro, context);
  return RenderPicture(scene, renderer, request, trace);
}

py::array_t<std::uint8_t> RenderArg(py::handle scene_arg, py::handle what, py::handle width_arg,
                                    py::handle height_arg, const py::kwargs& kwargs) {
  const std::shared_ptr<PyScene> py_scene = SceneArg(scene_arg);
  const std::shared_ptr<const Scene>& scene = py_scene->scene();
  std::string quality;
  bool trace = true;
  py::kwargs options;
  bool deg = false;
  for (const auto& [key, value] : kwargs) {
    if (py::str(key).cast<std::string>() == "deg") {
      deg = BoolArg(value, "deg");
    } else {
      options[key] = value;
    }
  }
  const RenderOptions ro = RenderOptionsArg(width_arg, height_arg, options, &quality, &trace);
  return ImageArray(RenderOnce(scene, PictureArg(py_scene, what, deg), ro, quality, trace));
}

// Trajectory._repr_png_ (IPython's rich display): the overview picture render(scene, trajectory)
// gives, 640 x 480, as PNG bytes; None when there is none to draw (no points, or no EGL: the
// display then falls back to the repr).
py::object TrajectoryPng(py::handle self) {
  const PyTrajectory& t = self.cast<const PyTrajectory&>();
  if (t.file.path.empty()) return py::none();
  const PictureRequest request = PictureArg(t.scene, self, false);
  RenderOptions ro;
  ro.width = 640;
  ro.height = 480;
  std::string bytes;
  try {
    const Image image = RenderOnce(t.scene->scene(), request, ro, "auto", true);
    py::gil_scoped_release release;
    bytes = EncodePng(image, 6);
  } catch (const RenderError&) {
    return py::none();
  }
  return py::bytes(bytes);
}

// urplan.Renderer: an EGL context and a renderer kept for many pictures (one thread at a time:
// each call makes the context current on its thread, under a lock).
class PyRenderer {
 public:
  PyRenderer(std::shared_ptr<PyScene> scene, RenderOptions options, const std::string& quality,
             bool trace)
      : scene_(std::move(scene)), trace_(trace) {
    py::gil_scoped_release release;
    context_ = std::make_unique<EglContext>();
    options.high_quality = quality == "high" || (quality == "auto" && !context_->software());
    renderer_ = std::make_unique<Renderer>(scene_->scene(), options, *context_);
    width_ = options.width;
    height_ = options.height;
  }
  py::array_t<std::uint8_t> Render(py::handle what, bool deg) {
    if (!renderer_) throw InputError("this Renderer was closed");
    const PictureRequest request = PictureArg(scene_, what, deg);
    Image image;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      context_->MakeCurrent();
      image = RenderPicture(scene_->scene(), *renderer_, request, trace_);
    }
    return ImageArray(image);
  }
  void Close() {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    if (context_) context_->MakeCurrent();
    renderer_.reset();
    context_.reset();
  }
  std::string RendererName() const { return context_ ? context_->renderer() : "closed"; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  std::shared_ptr<PyScene> scene_;
  bool trace_ = true;
  int width_ = 0, height_ = 0;
  std::mutex mutex_;
  std::unique_ptr<EglContext> context_;
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace
#endif  // URPLAN_HAVE_RENDER

void BindRender(py::module_& m) {
#ifdef URPLAN_HAVE_RENDER
  py::class_<PyRenderer>(
      m, "Renderer",
      "Renderer(scene, width=640, height=480, **camera): an EGL context and renderer kept for\n"
      "many pictures, each in milliseconds after the first (render() sets one up per call).\n"
      "One thread at a time. camera as render() takes it (azimuth, elevation, distance, lookat\n"
      "or camera=NAME; quality; trace).")
      .def(py::init([](py::handle scene_arg, py::handle width, py::handle height,
                       const py::kwargs& kwargs) {
             const std::shared_ptr<PyScene> scene = SceneArg(scene_arg);
             std::string quality;
             bool trace = true;
             const RenderOptions ro = RenderOptionsArg(width, height, kwargs, &quality, &trace);
             return std::make_unique<PyRenderer>(scene, ro, quality, trace);
           }),
           py::arg("scene"), py::arg("width") = 640, py::arg("height") = 480,
           "__init__(self, scene, width=640, height=480, **camera)\n--\n\n"
           "Sets up the EGL context and the renderer for the scene's model.")
      .def(
          "render",
          [](PyRenderer& r, py::handle what, py::handle deg) {
            return r.Render(what, BoolArg(deg, "deg"));
          },
          py::arg("q_or_trajectory"), py::arg("deg") = false,
          "render(self, q_or_trajectory, deg=False)\n--\n\n"
          "render(q_or_trajectory, deg=False) -> ndarray (height, width, 3) uint8: the arm at q\n"
          "(degrees with deg=True), or a trajectory's overview picture, as urplan.render.")
      .def("close", &PyRenderer::Close, "close(self)\n--\n\nReleases the EGL context.")
      .def_property_readonly("width", &PyRenderer::width)
      .def_property_readonly("height", &PyRenderer::height)
      .def_property_readonly("renderer", &PyRenderer::RendererName,
                             "The OpenGL renderer (e.g. llvmpipe, a GPU's name).")
      .def(
          "__enter__", [](PyRenderer& r) -> PyRenderer& { return r; },
          py::return_value_policy::reference)
      .def("__exit__", [](PyRenderer& r, py::args) { r.Close(); });
  m.def("render", &RenderArg, py::arg("scene"), py::arg("q_or_trajectory"), py::arg("width") = 640,
        py::arg("height") = 480,
        "render(scene, q_or_trajectory, width=640, height=480, **camera)\n--\n\n"
        "render(scene, q_or_trajectory, width=640, height=480, **camera) -> ndarray (height,\n"
        "width, 3) uint8: the arm at q, or a trajectory's overview picture (as `urplan play\n"
        "--image`: start, ghosts, goal, TCP trace). camera: azimuth, elevation [deg], distance\n"
        "[m], lookat (x, y, z), or camera=NAME; quality 'auto' | 'high' | 'fast'; trace;\n"
        "deg=True for q in degrees. Sets up an EGL context per call: urplan.Renderer keeps one.");
  m.def(
      "encode_png",
      [](py::handle image, py::handle level) {
        Image img = ImageArg(image);
        const int l = static_cast<int>(IntArg(level, "level", 0, 9));
        std::string bytes;
        {
          py::gil_scoped_release release;
          bytes = EncodePng(img, l);
        }
        return py::bytes(bytes);
      },
      py::arg("image"), py::arg("level") = 6,
      "encode_png(image, level=6)\n--\n\n"
      "encode_png(image, level=6) -> bytes: a PNG of an (h, w, 3) uint8 image (libpng).");
  m.def(
      "write_png",
      [](py::handle path, py::handle image) {
        const std::string file = FileArg(path, "path");
        // A folder that is not there is the OSError it would be in Python (FileNotFoundError).
        const std::filesystem::path folder = std::filesystem::path(file).parent_path();
        if (!folder.empty() && !std::filesystem::is_directory(folder)) {
          throw MissingFileError(file + ": the folder " + folder.string() + " does not exist");
        }
        Image img = ImageArg(image);
        py::gil_scoped_release release;
        WriteFileAtomically(file, EncodePng(img, 6));
      },
      py::arg("path"), py::arg("image"),
      "write_png(path, image)\n--\n\n"
      "write_png(path, image): writes an (h, w, 3) uint8 image as a PNG file (whole or not at "
      "all).");
  m.attr("have_render") = true;
#else
  m.attr("have_render") = false;
#endif
  // Jupyter shows a trajectory as its overview picture (planning.cc registered the class).
  py::reinterpret_borrow<py::class_<PyTrajectory>>(m.attr("Trajectory"))
      .def(
          "_repr_png_",
          [](py::handle self) -> py::object {
#ifdef URPLAN_HAVE_RENDER
            return TrajectoryPng(self);
#else
            (void)self;
            return py::none();  // built without rendering
#endif
          },
          "_repr_png_(self)\n--\n\n"
          "PNG bytes of the overview picture render(scene, trajectory) gives (640 x 480), for\n"
          "Jupyter; None when it cannot be drawn (no points, no EGL, a build without rendering).");
}

}  // namespace urplan::python
