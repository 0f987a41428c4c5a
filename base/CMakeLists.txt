# gos_base: helpers about no domain that every layer may use: errors, atomic files, HTML
# escaping, durations, benchmark support.

file(GLOB GOS_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gos_base ${GOS_BASE_SOURCES})
target_include_directories(gos_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gos_base PRIVATE gos_warnings)
