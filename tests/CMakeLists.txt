# One GoogleTest binary per folder of tests/ (tests/<area>/*.cpp -> test_<area>), so that an area's
# tests build and run on their own. Benchmarks live in tests/bench (Google Benchmark).
find_package(GTest REQUIRED)
include(GoogleTest)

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
  target_link_libraries(test_${area} PRIVATE duet_app GTest::gtest_main duet_warnings)
  target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(test_${area} PRIVATE DUET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DUET_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared" DUET_BINARY="$<TARGET_FILE:duet>"
    DUET_SOURCE_DIR="${DUET_SOURCE_DIR}")
  add_dependencies(test_${area} duet)
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

if(DUET_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(bench_sources)
    add_executable(duet_benchmarks ${bench_sources})
    target_link_libraries(duet_benchmarks PRIVATE duet_app benchmark::benchmark_main duet_warnings)
  endif()
endif()

# scenario regression tests and command-line tests (tests/cli.cmake), E2 force variants (tests/e2.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz.cmake)  # libFuzzer targets, with -DDUET_FUZZ=ON only
