# gos_policy: segment extraction, the GoS network and its baselines (LibTorch), merge/prune,
# FLOP counting, the per-block trace. LibTorch headers stay in the .cc files (and in
# policy/torch_*.h, included only by .cc files): each file that includes them compiles slowly.

file(GLOB GOS_POLICY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gos_policy ${GOS_POLICY_SOURCES})
target_link_libraries(gos_policy PUBLIC gos_scenes ${TORCH_LIBRARIES}
  PRIVATE gos_warnings nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(gos_policy SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
