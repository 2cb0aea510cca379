# valvesim_core: pure math and algorithms. Eigen and the standard library only.
file(GLOB VALVESIM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(valvesim_core STATIC ${VALVESIM_CORE_SOURCES})
# Sources and users include "core/...", "sim/..."; installed, those live under
# include/valvesim/ (users of the package write <valvesim/core/...>).
target_include_directories(valvesim_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/valvesim>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(valvesim_core PUBLIC Eigen3::Eigen)
set_target_properties(valvesim_core PROPERTIES EXPORT_NAME core)
add_library(valvesim::core ALIAS valvesim_core)
