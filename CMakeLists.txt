cmake_minimum_required(VERSION 3.25)
project(duet VERSION 0.1.0 LANGUAGES C CXX)

# duet: QP-based inverse kinematics for precise bimanual manipulation, in MuJoCo.
#
# Targets
#   duet::core  controller, robot model, rigid-body algorithms, QP solver (Eigen + urdfdom only)
#   duet::sim   the MuJoCo plant, actuator model, renderer (MuJoCo, OSMesa)
#   duet        the command-line program, in layers (app/CMakeLists.txt): duet_schema and
#               duet_report (no MuJoCo), duet_runtime (MuJoCo), the command line
# The target graph enforces SPEC's layering: core never links MuJoCo.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DUET_BUILD_TESTS "Build the GoogleTest suite and CTest tests" ON)
option(DUET_BUILD_BENCHMARKS "Build the Google Benchmark binary" ON)
option(DUET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DUET_FUZZ "Build the libFuzzer targets fuzz_* (clang; tests/fuzz.cmake, docs/reliability.md)" OFF)
# the machine that builds duet is the one that runs it (a robot's control computer, this testbed):
# -march=native gives the QP and the controller AVX2 and FMA where the CPU has them (docs/qp.md,
# "Speed"). OFF for a binary that runs on any x86-64. A compile option of duet's own build only; an
# installed duet::core passes its users the Eigen alignment it was built with (core/CMakeLists.txt).
option(DUET_NATIVE_ARCH "Compile for the building machine's CPU (-march=native)" ON)
if(DUET_NATIVE_ARCH)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native DUET_COMPILER_HAS_MARCH_NATIVE)
  if(NOT DUET_COMPILER_HAS_MARCH_NATIVE)
    message(WARNING "duet: the compiler does not take -march=native; building for generic x86-64")
    set(DUET_NATIVE_ARCH OFF)
  endif()
endif()

include(GNUInstallDirs)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/DuetLibrary.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(duet_warnings INTERFACE)
target_compile_options(duet_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(DUET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DUET_FUZZ)  # every library instrumented for libFuzzer's coverage, with ASan + UBSan (tests/fuzz.cmake)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# A target that must not see MuJoCo (duet::core, the program's schema and report layers, core's tests) compiles
# with a mujoco/mujoco.h of its own that stops the build: MuJoCo's headers sit in a default include
# folder (/usr/include), so leaving out MuJoCo's include path alone would prove nothing.
set(DUET_NO_MUJOCO_DIR ${CMAKE_CURRENT_BINARY_DIR}/no_mujoco)
file(WRITE ${DUET_NO_MUJOCO_DIR}/mujoco/mujoco.h
  "#error \"this target is MuJoCo-free: a header it includes reaches mujoco/mujoco.h\"\n")
function(duet_without_mujoco target)
  target_include_directories(${target} BEFORE PRIVATE ${DUET_NO_MUJOCO_DIR})
endfunction()

# where the program finds the repository's models and scenarios when run from the build tree
set(DUET_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(app)

if(DUET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# install / export: find_package(duet) gives duet::core and duet::sim
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/duet/models)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/duet/scenarios)
install(EXPORT duetTargets NAMESPACE duet:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/duet)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/duetConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/duetConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/duet)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/duetConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/duetConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/duetConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/duet)
