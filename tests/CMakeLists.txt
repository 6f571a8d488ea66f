# One GoogleTest binary per folder of tests/ (tests/<area>/*.cpp -> test_<area>), so that an area's
# tests build and run on their own. Benchmarks live in tests/bench (Google Benchmark).
find_package(GTest REQUIRED)
include(GoogleTest)

# what each area's binary links: only the layer it tests. core, ik, qp and rbd see no MuJoCo (their
# binaries compile with duet_without_mujoco and build without duet_sim); an area not named here
# links the runtime, which brings every layer below it.
set(DUET_TEST_LINK_core duet_core)
set(DUET_TEST_LINK_ik duet_core yaml-cpp)
set(DUET_TEST_LINK_qp duet_core duet_schema)  # qp_file.hpp, the problem files
set(DUET_TEST_LINK_rbd duet_core)
set(DUET_TEST_LINK_e2 duet_sim)
set(DUET_TEST_LINK_render duet_sim)
set(DUET_TEST_LINK_report duet_report)
set(DUET_TEST_WITHOUT_MUJOCO core ik qp rbd report)
# the areas whose tests run the duet program (DUET_BINARY)
set(DUET_TEST_RUNS_DUET scenario)

file(GLOB DUET_TEST_AREAS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area IN LISTS DUET_TEST_AREAS)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area} OR area MATCHES "^(bench|data|consumer|cli|support|fuzz)$")
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(test_${area} ${sources})
  set(layers duet_runtime)
  if(DEFINED DUET_TEST_LINK_${area})
    set(layers ${DUET_TEST_LINK_${area}})
  endif()
  target_link_libraries(test_${area} PRIVATE ${layers} GTest::gtest_main duet_warnings)
  if(area IN_LIST DUET_TEST_WITHOUT_MUJOCO)
    duet_without_mujoco(test_${area})
  endif()
  target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(test_${area} PRIVATE DUET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DUET_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared" DUET_SOURCE_DIR="${DUET_SOURCE_DIR}")
  if(area IN_LIST DUET_TEST_RUNS_DUET)
    target_compile_definitions(test_${area} PRIVATE DUET_BINARY="$<TARGET_FILE:duet>")
    add_dependencies(test_${area} duet)
  endif()
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

if(DUET_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(bench_sources)
    add_executable(duet_benchmarks ${bench_sources})
    target_link_libraries(duet_benchmarks PRIVATE duet_runtime benchmark::benchmark_main duet_warnings)
  endif()
endif()

# duet_without_mujoco stops a compile that reaches MuJoCo's header (the check the MuJoCo-free layers
# and test binaries are built under): plant.hpp compiled under it must fail on that header
add_test(NAME layers.without_mujoco_stops_a_mujoco_include
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${DUET_NO_MUJOCO_DIR} -I${CMAKE_SOURCE_DIR}/sim/include
    -I${CMAKE_SOURCE_DIR}/core/include -x c++ ${CMAKE_SOURCE_DIR}/sim/include/duet/sim/plant.hpp)
set_tests_properties(layers.without_mujoco_stops_a_mujoco_include PROPERTIES
  PASS_REGULAR_EXPRESSION "this target is MuJoCo-free: a header it includes reaches mujoco/mujoco.h")

# scenario regression tests and command-line tests (tests/cli.cmake), E2 force variants (tests/e2.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/browser.cmake)  # report.html in headless chromium
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz.cmake)  # libFuzzer targets, with -DDUET_FUZZ=ON only
