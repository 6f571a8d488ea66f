# the `duet` command
file(GLOB DUET_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schema/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*.cpp)
add_library(duet_app STATIC ${DUET_APP_SOURCES})
target_include_directories(duet_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/schema ${CMAKE_CURRENT_SOURCE_DIR}/report
  ${CMAKE_CURRENT_SOURCE_DIR}/runtime ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(duet_app PUBLIC duet_core duet_sim yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE $<BUILD_INTERFACE:duet_warnings>)
# the data folders only where they are read (paths.cpp), so that no other object depends on where
# the source tree or the install prefix is
set_source_files_properties(schema/paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "DUET_SOURCE_DIR=\"${DUET_SOURCE_DIR}\";DUET_INSTALL_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}/duet\"")
file(GLOB DUET_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(duet ${DUET_CLI_SOURCES})
target_link_libraries(duet PRIVATE duet_app duet_warnings)
install(TARGETS duet)
