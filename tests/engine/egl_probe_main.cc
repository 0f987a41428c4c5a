// Child process of RendererNoEglTest: creates a renderer and prints the outcome, so that the
// test can start it with an EGL environment that has no vendor.
#include <cstdio>
#include <memory>

#include "base/error.h"
#include "engine/renderer.h"

int main() {
  auto model = std::make_shared<gos::RenderModel>();
  try {
    gos::Renderer::Create(model);
    std::printf("NO ERROR\n");
  } catch (const gos::RenderSystemError& error) {
    std::printf("RenderSystemError: %s\n", error.what());
  }
  return 0;
}
