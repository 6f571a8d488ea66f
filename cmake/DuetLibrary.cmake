# duet_installed_library(NAME SOURCES...): one of duet's installed libraries, duet_<NAME> with the
# alias duet::<NAME>: position-independent, its include/ folder public (in the build tree and where
# it is installed), installed with its headers into the duetTargets export. Its links are the
# caller's (core/CMakeLists.txt, sim/CMakeLists.txt).
function(duet_installed_library name)
  add_library(duet_${name} ${ARGN})
  add_library(duet::${name} ALIAS duet_${name})
  set_target_properties(duet_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(duet_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS duet_${name} EXPORT duetTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
