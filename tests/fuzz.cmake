# libFuzzer targets (tests/fuzz/, docs/reliability.md): configure with clang and -DDUET_FUZZ=ON in a
# build folder of their own (scripts/setup --fuzz: build-fuzz/), then build only the fuzz_* targets.
#
# With DUET_FUZZ every library is compiled for libFuzzer's coverage and with ASan + UBSan (the
# top-level CMakeLists.txt); fuzz_<name> links duet_runtime (every layer) and libFuzzer's main. scripts/test runs
# each on its seed corpus for a bounded time.
if(NOT DUET_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DUET_FUZZ needs clang (libFuzzer): -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14")
endif()

file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
foreach(source IN LISTS fuzz_sources)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE duet_runtime duet_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
