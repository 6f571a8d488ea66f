# duet::sim — the MuJoCo plant, actuator model, off-screen renderer.
file(GLOB DUET_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(duet_sim ${DUET_SIM_SOURCES})
add_library(duet::sim ALIAS duet_sim)
set_target_properties(duet_sim PROPERTIES EXPORT_NAME sim POSITION_INDEPENDENT_CODE ON)
target_include_directories(duet_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(duet_sim PUBLIC duet_core mujoco::mujoco
  PRIVATE PkgConfig::OSMESA PNG::PNG $<BUILD_INTERFACE:duet_warnings>)
install(TARGETS duet_sim EXPORT duetTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# the MuJoCo-free headers of duet::sim (duet/sim/scene_data.hpp: Hand, ObjectParams, ObjectFigures)
# for the program's layers that must not see MuJoCo (app/CMakeLists.txt); they link no MuJoCo
add_library(duet_sim_data INTERFACE)
target_include_directories(duet_sim_data INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
