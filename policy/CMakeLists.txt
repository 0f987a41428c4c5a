# gos_policy: segment extraction, the GoS network and its baselines (LibTorch), merge/prune,
# FLOP counting, the per-block trace. LibTorch headers stay in the .cc files (and in
# policy/torch_*.h, included only by .cc files): each file that includes them compiles slowly.

file(GLOB GOS_POLICY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gos_policy ${GOS_POLICY_SOURCES})
target_link_libraries(gos_policy PUBLIC gos_scenes ${TORCH_LIBRARIES}
  PRIVATE gos_warnings nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(gos_policy SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Data-parallel training (policy/distributed.cc) includes c10d's ProcessGroupGloo.hpp, which
# needs the Gloo headers (Debian: libgloo-dev; LibTorch already links libgloo0). Without them
# the project still builds and `gos train --world-size N` (N > 1) says why it cannot run.
find_path(GOS_GLOO_INCLUDE_DIR gloo/algorithm.h)
find_library(GOS_GLOO_LIBRARY gloo)
if(GOS_GLOO_INCLUDE_DIR AND GOS_GLOO_LIBRARY)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/distributed.cc PROPERTIES
    COMPILE_DEFINITIONS "GOS_HAVE_GLOO=1;USE_C10D_GLOO=1")
  target_link_libraries(gos_policy PRIVATE ${GOS_GLOO_LIBRARY})
else()
  message(STATUS "Gloo headers not found (libgloo-dev): data-parallel training is disabled")
endif()
