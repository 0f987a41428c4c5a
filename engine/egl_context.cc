// Headless EGL: display selection, an OpenGL core context, surfaceless current.
#include "engine/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "base/error.h"

namespace gos {
namespace {

bool HasExtension(const char* extensions, const char* name) {
  if (extensions == nullptr) return false;
  const size_t length = std::strlen(name);
  for (const char* p = extensions; (p = std::strstr(p, name)) != nullptr; p += length) {
    const bool starts = p == extensions || p[-1] == ' ';
    const bool ends = p[length] == ' ' || p[length] == '\0';
    if (starts && ends) return true;
  }
  return false;
}

// Creates a 3.3 core context on an initialised display and makes it current without a
// surface. Returns EGL_NO_CONTEXT when the display cannot.
EGLContext CreateCoreContext(EGLDisplay display) {
  if (!HasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
    return EGL_NO_CONTEXT;
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) return EGL_NO_CONTEXT;
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (eglChooseConfig(display, config_attributes, &config, 1, &num_configs) != EGL_TRUE ||
      num_configs < 1) {
    config = nullptr;
    if (!HasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
      return EGL_NO_CONTEXT;
    }
  }
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                       3,
                                       EGL_CONTEXT_MINOR_VERSION,
                                       3,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                       EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                       EGL_NONE};
  EGLContext context = eglCreateContext(display, config ? config : EGL_NO_CONFIG_KHR,
                                        EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT) return EGL_NO_CONTEXT;
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    eglDestroyContext(display, context);
    return EGL_NO_CONTEXT;
  }
  return context;
}

struct Candidate {
  EGLDisplay display;
  const char* kind;
};

// Displays to try, best first. Uninitialised; the caller initialises them.
std::vector<Candidate> CandidateDisplays() {
  std::vector<Candidate> candidates;
  const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display != nullptr &&
      HasExtension(client_extensions, "EGL_EXT_platform_device")) {
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    EGLint num_devices = 0;
    if (query_devices != nullptr && query_devices(0, nullptr, &num_devices) == EGL_TRUE &&
        num_devices > 0) {
      std::vector<EGLDeviceEXT> devices(num_devices);
      if (query_devices(num_devices, devices.data(), &num_devices) == EGL_TRUE) {
        for (EGLint i = 0; i < num_devices; ++i) {
          EGLDisplay display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
          if (display != EGL_NO_DISPLAY) candidates.push_back({display, "device"});
        }
      }
    }
  }
  if (get_platform_display != nullptr &&
      HasExtension(client_extensions, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay display =
        get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display != EGL_NO_DISPLAY) candidates.push_back({display, "surfaceless"});
  }
  EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display != EGL_NO_DISPLAY) candidates.push_back({display, "default"});
  return candidates;
}

}  // namespace

std::shared_ptr<EglContext> EglContext::Create() {
  bool any_display_initialised = false;
  for (const Candidate& candidate : CandidateDisplays()) {
    EGLint major = 0, minor = 0;
    if (eglInitialize(candidate.display, &major, &minor) != EGL_TRUE) continue;
    any_display_initialised = true;
    EGLContext context = CreateCoreContext(candidate.display);
    // No eglTerminate on failure: displays are shared per process and another context may
    // live on this one.
    if (context == EGL_NO_CONTEXT) continue;
    return std::shared_ptr<EglContext>(new EglContext(candidate.display, context, candidate.kind));
  }
  if (any_display_initialised) {
    throw RenderSystemError(
        "EGL: no display offers an OpenGL 3.3 core surfaceless context (tried device, "
        "surfaceless, default)");
  }
  throw RenderSystemError(
      "EGL: no display could be initialised (tried device, surfaceless, default); is Mesa's "
      "libegl-mesa0 installed?");
}

EglContext::EglContext(void* display, void* context, std::string display_kind)
    : display_(display), context_(context), display_kind_(std::move(display_kind)) {}

EglContext::~EglContext() {
  if (eglGetCurrentContext() == context_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(display_, context_);
}

void EglContext::MakeCurrent() const {
  if (eglGetCurrentContext() == context_) return;
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    char code[16];
    std::snprintf(code, sizeof(code), "0x%04x", eglGetError());
    throw RenderSystemError(std::string("EGL: eglMakeCurrent failed (error ") + code + ")");
  }
}

}  // namespace gos
