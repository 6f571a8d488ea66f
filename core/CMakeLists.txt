# duet::core — Eigen and urdfdom only. Never MuJoCo.
file(GLOB DUET_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/qp/*.cpp)
add_library(duet_core ${DUET_CORE_SOURCES})
add_library(duet::core ALIAS duet_core)
set_target_properties(duet_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(duet_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(duet_core PUBLIC Eigen3::Eigen PRIVATE ${urdfdom_LIBRARIES} $<BUILD_INTERFACE:duet_warnings>)
target_include_directories(duet_core SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_compile_features(duet_core PUBLIC cxx_std_20)
if(DUET_NATIVE_ARCH)
  target_compile_options(duet_core PUBLIC -march=native)
endif()
install(TARGETS duet_core EXPORT duetTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
