# One GoogleTest executable per *_test.cpp, mirroring the source folders.
include(GoogleTest)

add_library(valvesim_test_support INTERFACE)
target_include_directories(valvesim_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(valvesim_test_support INTERFACE
  VALVESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(valvesim_test_support INTERFACE GTest::gtest GTest::gtest_main)

function(valvesim_add_tests folder library)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  foreach(_src IN LISTS _tests)
    get_filename_component(_name ${_src} NAME_WE)
    set(_target ${folder}_${_name})
    add_executable(${_target} ${_src})
    target_link_libraries(${_target} PRIVATE ${library} valvesim_test_support)
    gtest_discover_tests(${_target} DISCOVERY_MODE PRE_TEST
      TEST_PREFIX "${folder}." PROPERTIES LABELS ${folder} ENVIRONMENT
      "VALVESIM_BINARY_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
endfunction()

valvesim_add_tests(core valvesim_core)
valvesim_add_tests(scenarios valvesim_scenarios)
valvesim_add_tests(sim "valvesim_sim;valvesim_scenarios")
valvesim_add_tests(vision valvesim_vision)
valvesim_add_tests(app valvesim_app)
valvesim_add_tests(e2e valvesim_app)

# The photograph of the detector's photo tests: matplotlib's sample data (python3-matplotlib),
# located through matplotlib's own API.
execute_process(
  COMMAND /usr/bin/python3 -c
          "import os, matplotlib.cbook as c; print(os.path.dirname(c.get_sample_data('grace_hopper.jpg', asfileobj=False)))"
  OUTPUT_VARIABLE VALVESIM_MPL_SAMPLE_DATA OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _mpl_result ERROR_QUIET)
if(NOT _mpl_result EQUAL 0 OR NOT EXISTS "${VALVESIM_MPL_SAMPLE_DATA}/grace_hopper.jpg")
  message(WARNING "matplotlib's sample data (python3-matplotlib) not found: the photo tests fail")
endif()
foreach(_target vision_panel_detector_photo_test app_detect_command_test)
  if(TARGET ${_target})
    target_compile_definitions(${_target} PRIVATE
      VALVESIM_MPL_SAMPLE_DATA="${VALVESIM_MPL_SAMPLE_DATA}")
  endif()
endforeach()

# The CLI test drives the real executable.
target_compile_definitions(app_cli_test PRIVATE VALVESIM_CLI="$<TARGET_FILE:valvesim>")
add_dependencies(app_cli_test valvesim)

# Every shipped scenario validates against the committed JSON Schema (independent validator).
file(GLOB VALVESIM_SHIPPED_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.json)
list(FILTER VALVESIM_SHIPPED_SCENARIOS EXCLUDE REGEX "valvesim\\.schema\\.json$")
add_test(NAME scenarios.shipped_scenarios_match_schema
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_schema.py
                 ${PROJECT_SOURCE_DIR}/scenarios/valvesim.schema.json ${VALVESIM_SHIPPED_SCENARIOS})
set_tests_properties(scenarios.shipped_scenarios_match_schema PROPERTIES LABELS scenarios)

# The sweep planner (scripts/sweep.py).
add_test(NAME scripts.sweep_plan COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/sweep_plan_test.py)
set_tests_properties(scripts.sweep_plan PROPERTIES LABELS scripts)

# A sweep run in parallel gives the same bytes as run one at a time (drives the real executable).
add_test(NAME scripts.sweep_run_parallel_equals_sequential
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/sweep_run_test.py
                 $<TARGET_FILE:valvesim>)
set_tests_properties(scripts.sweep_run_parallel_equals_sequential PROPERTIES LABELS scripts)
