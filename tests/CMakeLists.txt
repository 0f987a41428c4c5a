# Tests mirror the source tree: tests/engine/* tests engine/, and so on. One GoogleTest binary
# per folder; each TEST is its own ctest entry.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB GOS_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
add_library(gos_test_support STATIC ${GOS_TEST_SUPPORT_SOURCES})
target_include_directories(gos_test_support PUBLIC ${PROJECT_SOURCE_DIR})
# The golden harness calls studio/golden.h (the comparison `gos golden` uses).
target_link_libraries(gos_test_support PUBLIC gos_studio GTest::gtest nlohmann_json::nlohmann_json
  PRIVATE gos_warnings)
target_compile_definitions(gos_test_support PUBLIC
  GOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GOS_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  GOS_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

function(gos_add_test_folder folder library)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(NOT sources)
    return()
  endif()
  set(target gos_${folder}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${library} gos_test_support GTest::gtest_main
                        gos_warnings nlohmann_json::nlohmann_json)
  # Listing the tests loads LibTorch: on a loaded 2-core machine that takes longer than the
  # default 5 s.
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES TIMEOUT 600)
endfunction()

# The fuzz targets' entry functions; gos_fuzz_tests replays the committed corpora.
add_subdirectory(fuzz)

gos_add_test_folder(base gos_base)
gos_add_test_folder(engine gos_engine)
gos_add_test_folder(scenes gos_scenes)
gos_add_test_folder(policy gos_policy)
gos_add_test_folder(studio gos_studio)
gos_add_test_folder(cli gos_cli)
gos_add_test_folder(fuzz gos_fuzz_entries)

# The CLI tests run the real `gos` binary.
if(TARGET gos_cli_tests)
  add_dependencies(gos_cli_tests gos)
  target_compile_definitions(gos_cli_tests PRIVATE GOS_BINARY="$<TARGET_FILE:gos>")
endif()

# A child process for the no-EGL test of the renderer.
add_executable(gos_egl_probe engine/egl_probe_main.cc)
target_link_libraries(gos_egl_probe PRIVATE gos_engine gos_warnings)
add_dependencies(gos_engine_tests gos_egl_probe)
# tests/engine/xml_limits_test.cc compares the XML depth count with TinyXML's own tree.
target_link_libraries(gos_engine_tests PRIVATE PkgConfig::TINYXML)
target_compile_definitions(gos_engine_tests PRIVATE GOS_EGL_PROBE="$<TARGET_FILE:gos_egl_probe>")
