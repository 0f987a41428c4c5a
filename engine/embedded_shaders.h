// GLSL sources from shaders/, compiled into the binary (cmake/EmbedShaders.cmake).
#pragma once

#include <string_view>

namespace gos {

// The text of shaders/<name> (e.g. "scene.vert.glsl"), or nullptr when there is none.
const char* FindEmbeddedShader(std::string_view name);

}  // namespace gos
