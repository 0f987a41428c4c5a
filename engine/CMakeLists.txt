# gos_engine: world state, URDF import, meshes, kinematics, physics, EGL/GL rendering.

file(GLOB GOS_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)

# GLSL sources from shaders/ are embedded at build time, so the binary needs no shader path.
file(GLOB GOS_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(GOS_EMBEDDED_SHADERS ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cc)
# '|' instead of ';' so that the list survives the shell.
string(REPLACE ";" "|" GOS_SHADER_LIST "${GOS_SHADER_FILES}")
add_custom_command(
  OUTPUT ${GOS_EMBEDDED_SHADERS}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${GOS_EMBEDDED_SHADERS}
          -DINPUTS=${GOS_SHADER_LIST} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  DEPENDS ${GOS_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
  COMMENT "Embedding GLSL shaders" VERBATIM)

add_library(gos_engine ${GOS_ENGINE_SOURCES} ${GOS_EMBEDDED_SHADERS})
target_include_directories(gos_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(gos_engine PUBLIC BT_USE_DOUBLE_PRECISION
  PRIVATE GOS_DEFAULT_ASSET_DIR="${GOS_DEFAULT_ASSET_DIR}")
target_link_libraries(gos_engine
  PUBLIC gos_base Eigen3::Eigen PkgConfig::BULLET
  PRIVATE gos_warnings PkgConfig::URDFDOM PkgConfig::TINYXML assimp::assimp PkgConfig::STB PNG::PNG
          OpenGL::OpenGL OpenGL::EGL nlohmann_json::nlohmann_json)
