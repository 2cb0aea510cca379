# valvesim_vision: OSMesa off-screen renderer, panel detector, valve-angle estimator.
file(GLOB VALVESIM_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(valvesim_vision STATIC ${VALVESIM_VISION_SOURCES})
target_link_libraries(valvesim_vision PUBLIC valvesim_core ${OpenCV_LIBS} PRIVATE PkgConfig::OSMESA)
set_target_properties(valvesim_vision PROPERTIES EXPORT_NAME vision)
add_library(valvesim::vision ALIAS valvesim_vision)
