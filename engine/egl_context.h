// A headless OpenGL 3.3+ core context through EGL (no window, no X): a GPU device when there
// is one, else Mesa's surfaceless platform (llvmpipe), else the default display.
#pragma once

#include <memory>
#include <string>

namespace gos {

// Note: with Mesa, a process forked after its parent created an EGL context hangs on its own
// first EGL call. Fork worker processes before any GL exists (gos demos --jobs does).
class EglContext {
 public:
  // Creates a context and makes it current on the calling thread. Tries, in order,
  // EGL_EXT_platform_device (the first device that initialises), EGL_PLATFORM_SURFACELESS_MESA
  // and eglGetDisplay(EGL_DEFAULT_DISPLAY). Throws RenderSystemError (one line) when none works.
  static std::shared_ptr<EglContext> Create();

  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on the calling thread (cheap when it already is).
  void MakeCurrent() const;

  // Which display worked: "device", "surfaceless" or "default".
  const std::string& display_kind() const { return display_kind_; }

 private:
  EglContext(void* display, void* context, std::string display_kind);

  void* display_;  // EGLDisplay
  void* context_;  // EGLContext
  std::string display_kind_;
};

}  // namespace gos
