cmake_minimum_required(VERSION 3.25)
project(gos_studio VERSION 0.1.0 LANGUAGES C CXX)

# base <- engine <- scenes <- policy <- studio <- cli: one library per folder, a folder never
# includes from a folder to its right.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(GOS_CCACHE ccache)
if(GOS_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${GOS_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${GOS_CCACHE})
endif()

option(GOS_BUILD_TESTS "Build the test suite" ON)
option(GOS_BUILD_FUZZERS "Build the libFuzzer targets (clang; see scripts/fuzz.sh)" OFF)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
# Double-precision Bullet so that link poses agree with Eigen kinematics to 1e-6 m.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
# TinyXML 2.6, urdfdom's parser: the URDF loader reads the joint graph with it before urdfdom
# builds the tree (engine/urdf_loader.cc).
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# The policy: LibTorch (CPU) and OpenCV. Found here, since imported targets are per folder and
# everything that links gos_policy needs torch's.
find_package(Torch REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc ximgproc videoio)

# Warnings for our own targets only.
add_library(gos_warnings INTERFACE)
target_compile_options(gos_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)

# Where assets and shaders live when no --assets flag / GOS_ASSET_DIR is given.
set(GOS_DEFAULT_ASSET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")

add_subdirectory(base)
add_subdirectory(engine)
add_subdirectory(scenes)
add_subdirectory(policy)
add_subdirectory(studio)
add_subdirectory(cli)
add_subdirectory(tools)
add_subdirectory(bench)

if(GOS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
