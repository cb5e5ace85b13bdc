#include "src/render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <dlfcn.h>

#include <cstdlib>
#include <type_traits>
#include <vector>

namespace urplan {
namespace {

constexpr char kFix[] =
    "install Mesa's EGL for CPU rendering (sudo apt-get install libegl1 libegl-mesa0), or your "
    "GPU vendor's EGL driver";

std::string EglErrorName(EGLint error) {
  switch (error) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error " + std::to_string(error);
  }
}

bool HasExtension(const char* list, const std::string& name) {
  if (!list) return false;
  const std::string all = std::string(" ") + list + " ";
  return all.find(" " + name + " ") != std::string::npos;
}

// EGL's entry points, from libEGL.so.1 loaded on first use: the commands that do not render do not
// load EGL and OpenGL at all (~1.2 ms of start-up). MuJoCo's renderer loads OpenGL's functions
// itself.
struct Egl {
  decltype(&::eglGetProcAddress) GetProcAddress = nullptr;
  decltype(&::eglGetError) GetError = nullptr;
  decltype(&::eglInitialize) Initialize = nullptr;
  decltype(&::eglChooseConfig) ChooseConfig = nullptr;
  decltype(&::eglBindAPI) BindAPI = nullptr;
  decltype(&::eglCreateContext) CreateContext = nullptr;
  decltype(&::eglMakeCurrent) MakeCurrent = nullptr;
  decltype(&::eglDestroyContext) DestroyContext = nullptr;
};

const Egl& Api() {
  static const Egl api = [] {
    Egl e;
    void* library = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
    if (!library) {
      const char* why = dlerror();
      throw RenderError(std::string("EGL cannot be loaded (") + (why ? why : "libEGL.so.1") +
                        "): " + kFix);
    }
    auto get = [&](auto& slot, const char* name) {
      slot = reinterpret_cast<std::remove_reference_t<decltype(slot)>>(dlsym(library, name));
      if (!slot) throw RenderError(std::string("libEGL.so.1 has no ") + name + ": " + kFix);
    };
    get(e.GetProcAddress, "eglGetProcAddress");
    get(e.GetError, "eglGetError");
    get(e.Initialize, "eglInitialize");
    get(e.ChooseConfig, "eglChooseConfig");
    get(e.BindAPI, "eglBindAPI");
    get(e.CreateContext, "eglCreateContext");
    get(e.MakeCurrent, "eglMakeCurrent");
    get(e.DestroyContext, "eglDestroyContext");
    return e;
  }();
  return api;
}

int DeviceFromEnvironment() {
  const char* env = std::getenv("URPLAN_EGL_DEVICE");
  if (!env || !*env) return -1;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 1000) {
    throw RenderError(std::string("URPLAN_EGL_DEVICE='") + env +
                      "' is not a device index (0, 1, ...)");
  }
  return static_cast<int>(v);
}

}  // namespace

EglContext::EglContext(int device) {
  if (device < 0) device = DeviceFromEnvironment();
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(Api().GetProcAddress("eglQueryDevicesEXT"));
  auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      Api().GetProcAddress("eglQueryDeviceStringEXT"));
  auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      Api().GetProcAddress("eglGetPlatformDisplayEXT"));
  if (!platform_display) {
    throw RenderError(std::string("EGL has no eglGetPlatformDisplayEXT: ") + kFix);
  }
  std::vector<EGLDeviceEXT> devices(16);
  EGLint count = 0;
  if (!query_devices ||
      !query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count)) {
    count = 0;
  }
  devices.resize(count);
  auto is_software = [&](EGLDeviceEXT d) {
    return query_device_string &&
           HasExtension(query_device_string(d, EGL_EXTENSIONS), "EGL_MESA_device_software");
  };

  // The candidates, in order of preference.
  struct Candidate {
    EGLenum platform;
    void* native;
    std::string name;
  };
  std::vector<Candidate> candidates;
  if (device >= 0) {
    if (device >= count) {
      throw RenderError("EGL device " + std::to_string(device) + " does not exist (" +
                        std::to_string(count) + " found; URPLAN_EGL_DEVICE chooses one)");
    }
    candidates.push_back(
        {EGL_PLATFORM_DEVICE_EXT, devices[device], "EGL device " + std::to_string(device)});
  } else {
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = 0; i < count; ++i) {
        if (is_software(devices[i]) == (pass == 1)) {
          candidates.push_back(
              {EGL_PLATFORM_DEVICE_EXT, devices[i], "EGL device " + std::to_string(i)});
        }
      }
    }
    candidates.push_back({EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, "Mesa surfaceless"});
  }

  std::string tried;
  for (const Candidate& c : candidates) {
    EGLDisplay display = platform_display(c.platform, c.native, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !Api().Initialize(display, &major, &minor)) {
      tried += "; " + c.name + ": " + EglErrorName(Api().GetError());
      continue;
    }
    const EGLint attributes[] = {EGL_SURFACE_TYPE,
                                 EGL_PBUFFER_BIT,
                                 EGL_RENDERABLE_TYPE,
                                 EGL_OPENGL_BIT,
                                 EGL_RED_SIZE,
                                 8,
                                 EGL_GREEN_SIZE,
                                 8,
                                 EGL_BLUE_SIZE,
                                 8,
                                 EGL_ALPHA_SIZE,
                                 8,
                                 EGL_DEPTH_SIZE,
                                 24,
                                 EGL_NONE};
    EGLConfig config;
    EGLint configs = 0;
    if (!Api().ChooseConfig(display, attributes, &config, 1, &configs) || configs < 1 ||
        !Api().BindAPI(EGL_OPENGL_API)) {
      tried += "; " + c.name + ": no desktop OpenGL config";
      continue;
    }
    EGLContext context = Api().CreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT ||
        !Api().MakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      tried += "; " + c.name + ": " + EglErrorName(Api().GetError());
      if (context != EGL_NO_CONTEXT) Api().DestroyContext(display, context);
      continue;
    }
    display_ = display;
    context_ = context;
    platform_ = c.name;
    // A core function through eglGetProcAddress (EGL 1.5, EGL_KHR_get_all_proc_addresses).
    const auto gl_get_string =
        reinterpret_cast<decltype(&::glGetString)>(Api().GetProcAddress("glGetString"));
    const auto* r =
        reinterpret_cast<const char*>(gl_get_string ? gl_get_string(GL_RENDERER) : nullptr);
    renderer_ = r ? r : "unknown";
    software_ = renderer_.find("llvmpipe") != std::string::npos ||
                renderer_.find("softpipe") != std::string::npos ||
                renderer_.find("swrast") != std::string::npos ||
                (c.platform == EGL_PLATFORM_DEVICE_EXT && is_software(c.native));
    return;
  }
  throw RenderError("no EGL display could be created (" +
                    (tried.empty() ? std::string("nothing to try") : tried.substr(2)) +
                    "): " + kFix);
}

EglContext::~EglContext() {
  // The display is not terminated: EGL shares one per platform and device in a process, and
  // another context may still use it.
  if (display_) {
    Api().MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) Api().DestroyContext(display_, context_);
  }
}

void EglContext::MakeCurrent() {
  if (!Api().MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    throw RenderError("eglMakeCurrent failed: " + EglErrorName(Api().GetError()));
  }
}

}  // namespace urplan
