# gos_scenes: scene assembly (panda_table now; the five tasks later), seeded randomisation.
file(GLOB GOS_SCENES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/tasks/*.cc)
add_library(gos_scenes ${GOS_SCENES_SOURCES})
target_link_libraries(gos_scenes PUBLIC gos_engine PRIVATE gos_warnings nlohmann_json::nlohmann_json)
