# The HTML snapshot's viewer (studio/snapshot_viewer.{html,js,css}) becomes three string
# constants in a generated .cc (studio/snapshot_embed.cmake), rebuilt when a viewer file changes.
# The script is the visual style (studio/visual_style.{h,cc}, written as JavaScript by the
# gos_visual_style_js tool built here from the same source) followed by the viewer's three
# parts (snapshot_viewer_data.js, snapshot_viewer.js, snapshot_viewer_panels.js) in one closure.
add_executable(gos_visual_style_js ${CMAKE_CURRENT_SOURCE_DIR}/visual_style_js_main.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/visual_style.cc)
target_include_directories(gos_visual_style_js PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(gos_visual_style_js PRIVATE gos_warnings)
set(GOS_VISUAL_STYLE_JS ${CMAKE_CURRENT_BINARY_DIR}/visual_style.js)
add_custom_command(
  OUTPUT ${GOS_VISUAL_STYLE_JS}
  COMMAND gos_visual_style_js ${GOS_VISUAL_STYLE_JS}
  DEPENDS gos_visual_style_js
  COMMENT "Writing the visual style as JavaScript"
  VERBATIM)
set(GOS_SNAPSHOT_VIEWER_HTML ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_viewer.html)
set(GOS_SNAPSHOT_VIEWER_JS_DATA ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_viewer_data.js)
set(GOS_SNAPSHOT_VIEWER_JS ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_viewer.js)
set(GOS_SNAPSHOT_VIEWER_JS_PANELS ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_viewer_panels.js)
set(GOS_SNAPSHOT_VIEWER_CSS ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_viewer.css)
set(GOS_SNAPSHOT_VIEWER_CC ${CMAKE_CURRENT_BINARY_DIR}/snapshot_viewer_embedded.cc)
add_custom_command(
  OUTPUT ${GOS_SNAPSHOT_VIEWER_CC}
  COMMAND ${CMAKE_COMMAND} -DHTML=${GOS_SNAPSHOT_VIEWER_HTML} -DSTYLE_JS=${GOS_VISUAL_STYLE_JS}
          -DJS_DATA=${GOS_SNAPSHOT_VIEWER_JS_DATA} -DJS=${GOS_SNAPSHOT_VIEWER_JS}
          -DJS_PANELS=${GOS_SNAPSHOT_VIEWER_JS_PANELS}
          -DCSS=${GOS_SNAPSHOT_VIEWER_CSS} -DOUTPUT=${GOS_SNAPSHOT_VIEWER_CC}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_embed.cmake
  DEPENDS ${GOS_SNAPSHOT_VIEWER_HTML} ${GOS_VISUAL_STYLE_JS} ${GOS_SNAPSHOT_VIEWER_JS_DATA}
          ${GOS_SNAPSHOT_VIEWER_JS} ${GOS_SNAPSHOT_VIEWER_JS_PANELS} ${GOS_SNAPSHOT_VIEWER_CSS}
          ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_embed.cmake
  COMMENT "Embedding the HTML snapshot viewer"
  VERBATIM)
target_sources(gos_studio PRIVATE ${GOS_SNAPSHOT_VIEWER_CC})
