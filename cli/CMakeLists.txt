# gos_cli: the `gos` command line, one file per verb (cli/*_verb.cc, listed in cli/verbs.cc)
# that registers its flags and calls the libraries; `gos` is cli/main.cc over it. No file here
# includes LibTorch headers.
file(GLOB GOS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM GOS_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(gos_cli ${GOS_CLI_SOURCES})
target_link_libraries(gos_cli PUBLIC gos_studio
  PRIVATE gos_warnings nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(gos main.cc)
target_link_libraries(gos PRIVATE gos_cli gos_warnings CLI11::CLI11)
# The binary lands at build/gos.
set_target_properties(gos PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
