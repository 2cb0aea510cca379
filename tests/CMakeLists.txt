# One GoogleTest executable per *_test.cpp, mirroring the source folders.
include(GoogleTest)

add_library(valvesim_test_support INTERFACE)
target_include_directories(valvesim_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(valvesim_test_support INTERFACE
  VALVESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(valvesim_test_support INTERFACE GTest::gtest GTest::gtest_main valvesim_testbed)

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
file(GLOB VALVESIM_SHIPPED_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.json
     ${PROJECT_SOURCE_DIR}/scenarios/suite/*.json)
list(FILTER VALVESIM_SHIPPED_SCENARIOS EXCLUDE REGEX "valvesim\\.schema\\.json$")
add_test(NAME scenarios.shipped_scenarios_match_schema
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_schema.py
                 ${PROJECT_SOURCE_DIR}/scenarios/valvesim.schema.json ${VALVESIM_SHIPPED_SCENARIOS})
set_tests_properties(scenarios.shipped_scenarios_match_schema PROPERTIES LABELS scenarios)

# The include layering (docs/architecture.md, "Layers"): core/ only Eigen and std, sim/ never
# vision/, only app/ includes CLI11.
add_test(NAME layering.includes
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/layering_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(layering.includes PROPERTIES LABELS scripts)

# Every C++ source formatted by the repository's .clang-format.
add_test(NAME format.clang_format
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/format_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(format.clang_format PROPERTIES LABELS scripts)

# clang-tidy's small check set (.clang-tidy) on core/ and sim/, clean.
add_test(NAME tidy.clang_tidy
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/tidy_test.py
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(tidy.clang_tidy PROPERTIES LABELS scripts PROCESSORS 2 TIMEOUT 900)

# The sweep and gate scripts (scripts/sweep*.py, scripts/regress*.py), without the executable.
foreach(_name sweep_spec sweep_stats sweep_runner regress_compare plot_sweep)
  add_test(NAME scripts.${_name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/${_name}_test.py)
  set_tests_properties(scripts.${_name} PROPERTIES LABELS scripts)
endforeach()

# Sweeps with the real executable: parallel equals sequential byte for byte, validation before
# anything runs, killing the driver stops its episodes, locks and --resume.
add_test(NAME scripts.sweep_run
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/sweep_run_test.py
                 $<TARGET_FILE:valvesim>)
set_tests_properties(scripts.sweep_run PROPERTIES LABELS scripts PROCESSORS 2 TIMEOUT 300)

# The bad-input corpus drives the real executable too.
target_compile_definitions(e2e_bad_input_corpus_test PRIVATE VALVESIM_CLI="$<TARGET_FILE:valvesim>")
add_dependencies(e2e_bad_input_corpus_test valvesim)

# A run killed at each of its renames (an LD_PRELOAD helper sends the signal).
add_library(valvesim_rename_killer SHARED e2e/rename_killer.c)
target_link_libraries(valvesim_rename_killer PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(e2e_interrupted_run_test PRIVATE
  VALVESIM_CLI="$<TARGET_FILE:valvesim>"
  VALVESIM_RENAME_KILLER="$<TARGET_FILE:valvesim_rename_killer>")
add_dependencies(e2e_interrupted_run_test valvesim valvesim_rename_killer)
# Not instrumented: it is preloaded into the (possibly sanitized) executable.
set_target_properties(valvesim_rename_killer PROPERTIES COMPILE_OPTIONS "" LINK_OPTIONS "")
# plot.py rollout draws a rollout against its demonstrations (drives the real executable).
add_test(NAME scripts.plot_rollout
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_rollout_test.py
                 $<TARGET_FILE:valvesim>)
set_tests_properties(scripts.plot_rollout PROPERTIES LABELS scripts)
# plot.py trajectory draws the paper-like figure of a real run (the perturbed scenario).
add_test(NAME scripts.plot_trajectory
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_trajectory_test.py
                 $<TARGET_FILE:valvesim>)
set_tests_properties(scripts.plot_trajectory PROPERTIES LABELS scripts)

# Sweeps on a real single-node Slurm (munged, slurmctld, slurmd on localhost, started and
# stopped by the test): a job array equals the same sweep run with GNU parallel, byte for byte.
# Skipped (77) when not root or Slurm is not installed.
add_test(NAME scripts.sweep_slurm_job_array_equals_parallel
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/slurm_test.py
                 $<TARGET_FILE:valvesim>)
set_tests_properties(scripts.sweep_slurm_job_array_equals_parallel PROPERTIES LABELS scripts
                     SKIP_RETURN_CODE 77 TIMEOUT 300 PROCESSORS 2)

# The regression gate (scripts/regress.py): the whole suite with the detection model, and the
# nominal, pushed and occluded scenarios with the rendered camera, against the committed
# baseline; then the gate's own tests (a worse gain fails it, update, the README's quotes).
add_test(NAME scripts.regress_gate_model
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/regress.py check
                 --binary $<TARGET_FILE:valvesim> -o ${CMAKE_BINARY_DIR}/regress --jobs 2)
add_test(NAME scripts.regress_gate_render
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/regress.py check --render
                 --only nominal,paper_pushes,camera_occlusion
                 --binary $<TARGET_FILE:valvesim> -o ${CMAKE_BINARY_DIR}/regress --jobs 2)
add_test(NAME scripts.regress
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/regress_test.py
                 $<TARGET_FILE:valvesim>)
set_tests_properties(scripts.regress_gate_model scripts.regress_gate_render scripts.regress
                     PROPERTIES LABELS scripts PROCESSORS 2 TIMEOUT 600)

# The installed package: cmake --install into a temporary prefix, the installed executable's
# own data, and a consumer project with its own controller (CMake package and pkg-config).
add_test(NAME install.consumer_project
         COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.consumer_project PROPERTIES LABELS install PROCESSORS 2 TIMEOUT 600)
