// The ImGui studio (studio/studio_app.h) in a GLFW window, or headless: an EGL context and a
// framebuffer object, driven by a checked script (studio/studio_script.h), each `capture`
// read back into a PNG.
//
// Sections: ImGui session (context and backends, both modes) | headless (framebuffer, frames,
// captures) | window (GLFW).
#include "studio/studio_session.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <cfloat>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "engine/egl_context.h"
#include "engine/image_io.h"
#include "studio/studio_app.h"

namespace gos {
namespace {

// ---------------------------------------------------------------------------------------------
// ImGui session

// An ImGui context configured for the studio, with the OpenGL3 backend (and GLFW's in a
// window) once Init* is called; torn down in the reverse order.
class ImGuiSession {
 public:
  ImGuiSession() {
    IMGUI_CHECKVERSION();
    context_ = ImGui::CreateContext();
    ConfigureStudioImGui();
  }
  ~ImGuiSession() {
    if (renderer_) ImGui_ImplOpenGL3_Shutdown();
    if (glfw_) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext(context_);
  }
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;

  void InitGlfw(GLFWwindow* window) {
    if (!ImGui_ImplGlfw_InitForOpenGL(window, /*install_callbacks=*/true)) {
      throw RenderSystemError("ImGui: the GLFW backend did not initialise");
    }
    glfw_ = true;
  }
  void InitOpenGl3() {
    if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
      throw RenderSystemError("ImGui: the OpenGL3 backend did not initialise");
    }
    renderer_ = true;
  }

 private:
  ImGuiContext* context_ = nullptr;
  bool glfw_ = false, renderer_ = false;
};

std::string GlString(GLenum name) {
  const GLubyte* value = glGetString(name);
  return value ? reinterpret_cast<const char*>(value) : "";
}

void RequireGl33() {
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) {
    throw RenderSystemError("GL: OpenGL 3.3 core is required, got '" + GlString(GL_VERSION) + "'");
  }
}

// ---------------------------------------------------------------------------------------------
// Headless

// An RGBA8 colour buffer of width x height px that frames are drawn into and read back from.
class OffscreenFramebuffer {
 public:
  OffscreenFramebuffer(int width, int height) : width_(width), height_(height) {
    glGenFramebuffers(1, &framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glGenRenderbuffers(1, &colour_);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      char code[16];
      std::snprintf(code, sizeof(code), "0x%04x", status);
      throw RenderSystemError("GL: the studio's " + std::to_string(width) + "x" +
                              std::to_string(height) + " framebuffer is incomplete (status " +
                              code + ")");
    }
  }
  ~OffscreenFramebuffer() {
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteRenderbuffers(1, &colour_);
  }
  OffscreenFramebuffer(const OffscreenFramebuffer&) = delete;
  OffscreenFramebuffer& operator=(const OffscreenFramebuffer&) = delete;

  // Draws ImGui's last frame (ImGui::Render()) over a cleared buffer.
  void DrawImGui() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width_, height_);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DITHER);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }

  // 8-bit RGB, row 0 at the top (GL's row 0 is the bottom).
  std::vector<uint8_t> ReadRgb() const {
    std::vector<uint8_t> rgba(static_cast<size_t>(width_) * height_ * 4);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    std::vector<uint8_t> rgb(static_cast<size_t>(width_) * height_ * 3);
    for (int y = 0; y < height_; ++y) {
      const uint8_t* source = &rgba[static_cast<size_t>(height_ - 1 - y) * width_ * 4];
      uint8_t* target = &rgb[static_cast<size_t>(y) * width_ * 3];
      for (int x = 0; x < width_; ++x) {
        target[3 * x + 0] = source[4 * x + 0];
        target[3 * x + 1] = source[4 * x + 1];
        target[3 * x + 2] = source[4 * x + 2];
      }
    }
    return rgb;
  }

 private:
  int width_, height_;
  GLuint framebuffer_ = 0, colour_ = 0;
};

// Frames built before each capture. ImGui sizes some things (table columns, text wrapping in
// cells) from the previous frame, so a capture is the third frame of an unchanged selection:
// the same selection then gives the same pixels whatever came before.
constexpr int kFramesPerCapture = 3;
// A fixed clock: nothing in a headless frame depends on wall time.
constexpr float kHeadlessFrameSeconds = 1.0f / 60.0f;

}  // namespace

HeadlessStudioRun RunStudioHeadless(const StudioScript& script, const StudioSelection& initial,
                                    int width, int height, const std::filesystem::path& out,
                                    const StudioCaptureCallback& on_capture) {
  CreateOutputDirectory(out);
  const std::shared_ptr<EglContext> context = EglContext::Create();
  RequireGl33();
  const OffscreenFramebuffer framebuffer(width, height);
  ImGuiSession imgui;
  imgui.InitOpenGl3();
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DisplayFramebufferScale = ImVec2(1, 1);
  io.DeltaTime = kHeadlessFrameSeconds;
  io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);  // no mouse: nothing hovered

  HeadlessStudioRun run;
  {
    StudioApp app(initial);  // its textures go before the backend and the context
    for (const StudioCommand& command : script.commands) {
      ApplyStudioCommand(command, &app.selection());
      if (command.kind != StudioCommandKind::kCapture) continue;
      for (int frame = 0; frame < kFramesPerCapture; ++frame) {
        ImGui_ImplOpenGL3_NewFrame();
        ImGui::NewFrame();
        app.DrawFrame();
        ImGui::Render();
      }
      framebuffer.DrawImGui();
      const std::filesystem::path path = out / (command.argument + ".png");
      WritePng8Rgb(path, width, height, framebuffer.ReadRgb().data());
      ++run.captures;
      run.big_view_rects.push_back(app.big_view_image_rect());
      const StudioCounterfactualResult* counterfactual = app.counterfactual_result();
      run.counterfactuals.push_back(counterfactual ? std::optional(*counterfactual) : std::nullopt);
      if (on_capture) on_capture(command, path, counterfactual);
    }
  }
  run.gl_renderer = GlString(GL_RENDERER);
  return run;
}

// ---------------------------------------------------------------------------------------------
// Window

namespace {

std::string g_glfw_error;  // GLFW's last error, for the messages below

constexpr const char kUseHeadless[] = "use --headless --script FILE --out DIR";

}  // namespace

void RunStudioWindow(const StudioSelection& initial, int width, int height) {
  const char* x_display = std::getenv("DISPLAY");
  const char* wayland_display = std::getenv("WAYLAND_DISPLAY");
  if ((x_display == nullptr || *x_display == '\0') &&
      (wayland_display == nullptr || *wayland_display == '\0')) {
    throw RenderSystemError(std::string("studio: no display ($DISPLAY and $WAYLAND_DISPLAY are "
                                        "unset); ") +
                            kUseHeadless);
  }
  glfwSetErrorCallback([](int, const char* description) { g_glfw_error = description; });
  if (glfwInit() != GLFW_TRUE) {
    throw RenderSystemError("studio: cannot open the display (GLFW: " + g_glfw_error + "); " +
                            kUseHeadless);
  }
  struct GlfwTerminator {
    ~GlfwTerminator() { glfwTerminate(); }
  } terminator;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  const std::string title =
      "GoS Studio" + (initial.trace_name.empty() ? "" : " - " + initial.trace_name);
  GLFWwindow* window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    throw RenderSystemError("studio: cannot open an OpenGL 3.3 core window (GLFW: " + g_glfw_error +
                            "); " + kUseHeadless);
  }
  struct WindowDestroyer {
    GLFWwindow* window;
    ~WindowDestroyer() { glfwDestroyWindow(window); }
  } destroyer{window};
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  RequireGl33();

  ImGuiSession imgui;
  imgui.InitGlfw(window);
  imgui.InitOpenGl3();
  StudioApp app(initial);
  while (!glfwWindowShouldClose(window)) {
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    app.DrawFrame();
    ImGui::Render();
    int width = 0, height = 0;
    glfwGetFramebufferSize(window, &width, &height);
    glViewport(0, 0, width, height);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glfwSwapBuffers(window);
  }
}

}  // namespace gos
