# duet's program in four layers, each a library whose include directory is its own folder, so that
# a layer sees only the headers of the layers it links:
#
#   duet_schema   schema/   the scenario file as plain data and its readers (YAML, settings table,
#                           faults section, object spec, home pose, QP problem files). No MuJoCo.
#   duet_report   report/   what a run reports: the cycle record, run metrics and summary figures,
#                           log columns, expect: lines. No MuJoCo.
#   duet_runtime  runtime/  the run: robot set-up, closed loop, fault models, phases, frames,
#                           run_scenario, the model check, the cycle benchmark's workload. MuJoCo.
#   duet          cli/      the command line (main and the commands)
#
# duet_schema -> duet_core; duet_report -> duet_schema; duet_runtime -> duet_report, duet_sim;
# duet -> duet_runtime. The two MuJoCo-free layers are compiled with a mujoco/mujoco.h that stops
# the build (duet_without_mujoco, top-level CMakeLists.txt): a header of theirs that reached MuJoCo
# would not compile.

file(GLOB DUET_SCHEMA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schema/*.cpp)
add_library(duet_schema STATIC ${DUET_SCHEMA_SOURCES})
target_include_directories(duet_schema PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/schema)
target_link_libraries(duet_schema PUBLIC duet_core duet_sim_data yaml-cpp
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:duet_warnings>)
duet_without_mujoco(duet_schema)
# the data folders only where they are read (paths.cpp), so that no other object depends on where
# the source tree or the install prefix is
set_source_files_properties(schema/paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "DUET_SOURCE_DIR=\"${DUET_SOURCE_DIR}\";DUET_INSTALL_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}/duet\"")

# report.html's scripts and styles (docs/reports.md): uPlot from npm (app/report/web/package.json and
# its lock file; `npm ci` there, which scripts/setup runs, or this configure step when npm is found)
# and duet's own report.js / report.css, inlined into a generated header at build time
set(DUET_REPORT_WEB ${CMAKE_CURRENT_SOURCE_DIR}/report/web)
set(DUET_UPLOT_DIST ${DUET_REPORT_WEB}/node_modules/uplot/dist)
if(NOT EXISTS ${DUET_UPLOT_DIST}/uPlot.iife.min.js)
  find_program(DUET_NPM npm)
  if(DUET_NPM)
    message(STATUS "duet: npm ci in ${DUET_REPORT_WEB} (the report's charting library)")
    execute_process(COMMAND ${DUET_NPM} ci --no-audit --no-fund WORKING_DIRECTORY ${DUET_REPORT_WEB}
                    RESULT_VARIABLE npm_result)
  endif()
  if(NOT EXISTS ${DUET_UPLOT_DIST}/uPlot.iife.min.js)
    message(FATAL_ERROR "duet: ${DUET_UPLOT_DIST}/uPlot.iife.min.js is missing: run `npm ci` in ${DUET_REPORT_WEB} "
                        "(scripts/setup does)")
  endif()
endif()
set(DUET_REPORT_ASSETS ${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.hpp)
set(DUET_REPORT_ASSET_FILES ${DUET_UPLOT_DIST}/uPlot.iife.min.js ${DUET_UPLOT_DIST}/uPlot.min.css
    ${DUET_REPORT_WEB}/report.js ${DUET_REPORT_WEB}/report.css)
add_custom_command(OUTPUT ${DUET_REPORT_ASSETS}
  COMMAND ${CMAKE_COMMAND} -DOUT=${DUET_REPORT_ASSETS} -DNAMESPACE=duet::app::assets
          "-DINPUTS=kUplotJs=${DUET_UPLOT_DIST}/uPlot.iife.min.js|kUplotCss=${DUET_UPLOT_DIST}/uPlot.min.css|kReportJs=${DUET_REPORT_WEB}/report.js|kReportCss=${DUET_REPORT_WEB}/report.css"
          -P ${DUET_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${DUET_REPORT_ASSET_FILES} ${DUET_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Inlining the report's scripts and styles" VERBATIM)

file(GLOB DUET_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_library(duet_report STATIC ${DUET_REPORT_SOURCES} ${DUET_REPORT_ASSETS})
target_include_directories(duet_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/report
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_package(Threads REQUIRED)  # the log's writer thread (report/csv_log.hpp)
target_link_libraries(duet_report PUBLIC duet_schema nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE $<BUILD_INTERFACE:duet_warnings>)
duet_without_mujoco(duet_report)

file(GLOB DUET_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.cpp)
add_library(duet_runtime STATIC ${DUET_RUNTIME_SOURCES})
target_include_directories(duet_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/runtime)
target_link_libraries(duet_runtime PUBLIC duet_report duet_sim PRIVATE $<BUILD_INTERFACE:duet_warnings>)

file(GLOB DUET_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(duet ${DUET_CLI_SOURCES})
target_link_libraries(duet PRIVATE duet_runtime CLI11::CLI11 duet_warnings)
install(TARGETS duet)
