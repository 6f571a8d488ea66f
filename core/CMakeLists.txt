# duet::core — Eigen and urdfdom only. Never MuJoCo.
file(GLOB DUET_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/qp/*.cpp)
duet_installed_library(core ${DUET_CORE_SOURCES})
duet_without_mujoco(duet_core)  # core never includes MuJoCo: a MuJoCo include here stops the build
target_link_libraries(duet_core PUBLIC Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES} $<BUILD_INTERFACE:duet_warnings>)
target_include_directories(duet_core SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_features(duet_core PUBLIC cxx_std_20)
if(DUET_NATIVE_ARCH)
  # duet's own targets (core, sim, the program, the tests) all see it; an installed duet::core does
  # not impose the building machine's CPU on the projects that use it
  target_compile_options(duet_core PUBLIC $<BUILD_INTERFACE:-march=native>)
endif()

# Eigen's alignment is part of duet's ABI: with AVX-512 (-march=native here) Eigen aligns fixed-size
# objects such as Isometry3d (BimanualIK's members) to 64 bytes and allocates dynamic ones through
# its own aligned malloc; code built without AVX aligns them to 16 and frees with free(). So the
# installed duet::core tells its users the two alignments it was compiled with
# (EIGEN_MAX_STATIC_ALIGN_BYTES, EIGEN_MAX_ALIGN_BYTES, read here from Eigen under the same flags):
# with them a user's Eigen lays out and allocates as duet's does on any CPU flags up to duet's own
# (a user compiling for wider vectors than duet's build cannot be matched this way: Eigen raises its
# heap alignment to what the flags allow). Only the install interface carries them: duet's own build
# is compiled exactly as without them, and src/eigen_alignment.cpp checks that the values exported
# are those duet is compiled with.
set(probe ${CMAKE_CURRENT_BINARY_DIR}/eigen_alignment_probe.cpp)
file(WRITE ${probe} "#include <Eigen/Core>\n#include <cstdio>\n"
  "int main() { std::printf(\"%d;%d\", EIGEN_MAX_STATIC_ALIGN_BYTES, EIGEN_MAX_ALIGN_BYTES); }\n")
set(probe_flags "")
if(DUET_NATIVE_ARCH)
  set(probe_flags -march=native)
endif()
try_run(probe_ran probe_compiled ${CMAKE_CURRENT_BINARY_DIR}/eigen_alignment_probe ${probe}
  COMPILE_DEFINITIONS ${probe_flags} LINK_LIBRARIES Eigen3::Eigen RUN_OUTPUT_VARIABLE probe_out)
if(NOT probe_compiled OR NOT probe_ran EQUAL 0)
  message(FATAL_ERROR "duet: could not read Eigen's alignment under duet's flags")
endif()
list(GET probe_out 0 DUET_EIGEN_MAX_STATIC_ALIGN_BYTES)
list(GET probe_out 1 DUET_EIGEN_MAX_ALIGN_BYTES)
message(STATUS "duet: Eigen alignment ${DUET_EIGEN_MAX_STATIC_ALIGN_BYTES} (static), ${DUET_EIGEN_MAX_ALIGN_BYTES} (heap)")
target_compile_definitions(duet_core INTERFACE
  $<INSTALL_INTERFACE:EIGEN_MAX_STATIC_ALIGN_BYTES=${DUET_EIGEN_MAX_STATIC_ALIGN_BYTES}>
  $<INSTALL_INTERFACE:EIGEN_MAX_ALIGN_BYTES=${DUET_EIGEN_MAX_ALIGN_BYTES}>)
set_source_files_properties(src/eigen_alignment.cpp PROPERTIES COMPILE_DEFINITIONS
  "DUET_EXPORTED_STATIC_ALIGN=${DUET_EIGEN_MAX_STATIC_ALIGN_BYTES};DUET_EXPORTED_ALIGN=${DUET_EIGEN_MAX_ALIGN_BYTES}")
