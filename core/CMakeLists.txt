# valvesim_core: pure math and algorithms. Eigen and the standard library only.
file(GLOB VALVESIM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(valvesim_core STATIC ${VALVESIM_CORE_SOURCES})
target_include_directories(valvesim_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(valvesim_core PUBLIC Eigen3::Eigen)
