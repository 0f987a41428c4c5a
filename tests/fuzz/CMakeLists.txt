# Fuzzing (docs/RELIABILITY.md). The entry functions are built in every build: the ordinary
# test suite replays the committed corpora through them (gos_fuzz_tests). With
# -DGOS_BUILD_FUZZERS=ON (clang only; scripts/fuzz.sh sets it up, with
# -fsanitize=fuzzer-no-link,address,undefined for all code) one libFuzzer executable per
# target is added: gos_fuzz_<target>.

add_library(gos_fuzz_entries STATIC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_entries.cc)
target_include_directories(gos_fuzz_entries PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gos_fuzz_entries
  PUBLIC gos_studio gos_policy gos_scenes gos_engine gos_base
  PRIVATE gos_warnings PkgConfig::TINYXML)

if(GOS_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GOS_BUILD_FUZZERS needs clang (libFuzzer)")
  endif()
  # LibTorch 1.13's headers do not compile as C++20 with clang 14 and libstdc++ 12 (a
  # std::vector<c10::IValue> of a then incomplete type meets libstdc++'s constexpr vector);
  # gcc accepts them. The policy files that include them use no C++20 feature that clang lacks
  # as an extension of C++17, so in this build they are C++17.
  set(GOS_TORCH_SOURCES checkpoint.cc distributed.cc network.cc token_ops.cc torch_network.cc
                        training.cc)
  list(TRANSFORM GOS_TORCH_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/policy/)
  set_source_files_properties(${GOS_TORCH_SOURCES} DIRECTORY ${PROJECT_SOURCE_DIR}/policy
                              PROPERTIES COMPILE_OPTIONS "-std=c++17;-Wno-c++20-extensions")
  set(GOS_FUZZ_TARGETS urdf mesh png dataset_meta dataset_observation trace checkpoint_meta
                       eval_results studio_script)
  set(GOS_FUZZ_ENTRIES FuzzUrdf FuzzMesh FuzzPng FuzzDatasetMeta FuzzDatasetObservation
                       FuzzTrace FuzzCheckpointMeta FuzzEvalResults FuzzStudioScript)
  foreach(target entry IN ZIP_LISTS GOS_FUZZ_TARGETS GOS_FUZZ_ENTRIES)
    add_executable(gos_fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_main.cc)
    target_compile_definitions(gos_fuzz_${target} PRIVATE GOS_FUZZ_ENTRY=${entry})
    target_link_libraries(gos_fuzz_${target} PRIVATE gos_fuzz_entries)
    target_link_options(gos_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
