# The HTML snapshot's viewer (studio/snapshot_viewer.{html,js,css}) becomes three string
# constants in a generated .cc (studio/snapshot_embed.cmake), rebuilt when a viewer file changes.
set(GOS_SNAPSHOT_VIEWER_HTML ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_viewer.html)
set(GOS_SNAPSHOT_VIEWER_JS ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_viewer.js)
set(GOS_SNAPSHOT_VIEWER_CSS ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_viewer.css)
set(GOS_SNAPSHOT_VIEWER_CC ${CMAKE_CURRENT_BINARY_DIR}/snapshot_viewer_embedded.cc)
add_custom_command(
  OUTPUT ${GOS_SNAPSHOT_VIEWER_CC}
  COMMAND ${CMAKE_COMMAND} -DHTML=${GOS_SNAPSHOT_VIEWER_HTML} -DJS=${GOS_SNAPSHOT_VIEWER_JS}
          -DCSS=${GOS_SNAPSHOT_VIEWER_CSS} -DOUTPUT=${GOS_SNAPSHOT_VIEWER_CC}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_embed.cmake
  DEPENDS ${GOS_SNAPSHOT_VIEWER_HTML} ${GOS_SNAPSHOT_VIEWER_JS} ${GOS_SNAPSHOT_VIEWER_CSS}
          ${CMAKE_CURRENT_SOURCE_DIR}/snapshot_embed.cmake
  COMMENT "Embedding the HTML snapshot viewer"
  VERBATIM)
target_sources(gos_studio PRIVATE ${GOS_SNAPSHOT_VIEWER_CC})
