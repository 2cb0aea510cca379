# valvesim_scenarios: the scenario schema (JSON <-> core structs), strict loading.
file(GLOB VALVESIM_SCENARIOS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(valvesim_scenarios STATIC ${VALVESIM_SCENARIOS_SOURCES})
target_link_libraries(valvesim_scenarios PUBLIC valvesim_core nlohmann_json::nlohmann_json)
set_target_properties(valvesim_scenarios PROPERTIES EXPORT_NAME scenarios)
add_library(valvesim::scenarios ALIAS valvesim_scenarios)
