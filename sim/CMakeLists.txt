# duet::sim — the MuJoCo plant, actuator model, off-screen renderer.
file(GLOB DUET_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
duet_installed_library(sim ${DUET_SIM_SOURCES})
target_link_libraries(duet_sim PUBLIC duet_core mujoco::mujoco
  PRIVATE PkgConfig::OSMESA PNG::PNG $<BUILD_INTERFACE:duet_warnings>)

# the MuJoCo-free headers of duet::sim (duet/sim/scene_data.hpp: Hand, ObjectParams, ObjectFigures)
# for the program's layers that must not see MuJoCo (app/CMakeLists.txt); they link no MuJoCo
add_library(duet_sim_data INTERFACE)
target_include_directories(duet_sim_data INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
