# gos_studio: the `gos` command line and its commands; `gos` is a thin main over it.
file(GLOB GOS_STUDIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM GOS_STUDIO_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(gos_studio ${GOS_STUDIO_SOURCES})
target_link_libraries(gos_studio PUBLIC gos_policy
  PRIVATE gos_warnings nlohmann_json::nlohmann_json CLI11::CLI11 ${OpenCV_LIBS})
target_include_directories(gos_studio SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# --- The ImGui studio (studio/studio_*.cc): Dear ImGui, its OpenGL3 and GLFW backends, GLFW.
include(${CMAKE_CURRENT_SOURCE_DIR}/imgui.cmake)
# --- The HTML snapshot's viewer (studio/snapshot_viewer.*), embedded as a string.
include(${CMAKE_CURRENT_SOURCE_DIR}/snapshot.cmake)

add_executable(gos main.cc)
target_link_libraries(gos PRIVATE gos_studio gos_warnings)
# The binary lands at build/gos.
set_target_properties(gos PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
