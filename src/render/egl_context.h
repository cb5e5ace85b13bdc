// A headless OpenGL context through EGL, with no X server: an EGL device (a GPU, chosen by index
// or the first hardware one) when there is one, else Mesa's surfaceless platform (CPU rendering
// with llvmpipe). Desktop OpenGL (eglBindAPI(EGL_OPENGL_API)), as MuJoCo's renderer needs.
// A context belongs to the thread that made it current: render from that thread only.
#pragma once

#include <string>

#include "src/core/types.h"

namespace urplan {

class EglContext {
 public:
  // `device` >= 0 picks that EGL device; -1 reads URPLAN_EGL_DEVICE, and when it is unset tries
  // the first hardware device, then the software one, then Mesa's surfaceless platform.
  explicit EglContext(int device = -1);
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on the calling thread (done by the constructor).
  void MakeCurrent();

  const std::string& platform() const { return platform_; }  // e.g. "EGL device 0"
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER
  // A CPU rasteriser (llvmpipe, softpipe, swrast): about 100x slower than a GPU.
  bool software() const { return software_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string platform_, renderer_;
  bool software_ = false;
};

}  // namespace urplan
