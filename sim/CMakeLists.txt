# valvesim_sim: the world (Bullet multibody, hydrodynamics, sensors) and the fixed-step loop.
file(GLOB VALVESIM_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(valvesim_sim STATIC ${VALVESIM_SIM_SOURCES})
target_link_libraries(valvesim_sim PUBLIC valvesim_core PRIVATE PkgConfig::BULLET)
set_target_properties(valvesim_sim PROPERTIES EXPORT_NAME sim)
add_library(valvesim::sim ALIAS valvesim_sim)
