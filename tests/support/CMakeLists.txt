# Scaffolding the tests and the benchmarks share, not part of valvesim: a kinematic stand-in
# for the vehicle and arm, and scenarios they share (the nominal grasp, a wall to push into).
add_library(valvesim_testbed STATIC kinematic_plant.cpp nominal_grasp.cpp)
target_include_directories(valvesim_testbed PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(valvesim_testbed PUBLIC valvesim_core)
