# gos_studio: what shows a policy's tokens to people: debug frames and overlays, videos, HTML
# snapshots, the ImGui studio and its script, the episode recorder. The `gos` verbs are in cli/.
file(GLOB GOS_STUDIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# The build tool that writes the visual style as JavaScript (snapshot.cmake) has its own main.
list(FILTER GOS_STUDIO_SOURCES EXCLUDE REGEX "/visual_style_js_main\\.cc$")
add_library(gos_studio ${GOS_STUDIO_SOURCES})
target_link_libraries(gos_studio PUBLIC gos_policy
  PRIVATE gos_warnings nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(gos_studio SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# --- The ImGui studio (studio/studio_*.cc): Dear ImGui, its OpenGL3 and GLFW backends, GLFW.
include(${CMAKE_CURRENT_SOURCE_DIR}/imgui.cmake)
# --- The HTML snapshot's viewer (studio/snapshot_viewer.*), embedded as a string.
include(${CMAKE_CURRENT_SOURCE_DIR}/snapshot.cmake)
