# libFuzzer targets, one per parser a user can feed (docs: README "Fuzzing"). Built only by the
# "fuzz" preset (clang; -fsanitize=fuzzer with AddressSanitizer and UBSan); the normal build
# stays gcc. Each target's seed corpus is fuzz/corpus/<name>/ plus the shipped files
# scripts/fuzz.sh copies in.
set(VALVESIM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

function(valvesim_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${name}_fuzzer.cpp ${F_SOURCES})
  target_compile_options(fuzz_${name} PRIVATE ${VALVESIM_FUZZ_FLAGS})
  target_link_options(fuzz_${name} PRIVATE ${VALVESIM_FUZZ_FLAGS})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_compile_definitions(fuzz_${name} PRIVATE VALVESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(valvesim_fuzzers fuzz_${name})
endfunction()

add_custom_target(valvesim_fuzzers)
# The parsers and what they call, without the rest of core/ (an instrumented build of
# everything is slow): the scenario, demonstration and model readers, the rules and the DMP.
file(GLOB VALVESIM_FUZZ_PARSER_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.cpp)
foreach(_src scenario thruster_allocation dmp dmp_learn dmp_params dmp_preprocess dmp_report
        panel_model vehicle_model frames
        camera_model)
  list(APPEND VALVESIM_FUZZ_PARSER_SOURCES ${PROJECT_SOURCE_DIR}/core/${_src}.cpp)
endforeach()
add_library(valvesim_fuzz_parsers STATIC ${VALVESIM_FUZZ_PARSER_SOURCES})
target_link_libraries(valvesim_fuzz_parsers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_include_directories(valvesim_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR})
valvesim_add_fuzzer(scenario LIBS valvesim_fuzz_parsers)
valvesim_add_fuzzer(override LIBS valvesim_fuzz_parsers)
valvesim_add_fuzzer(demonstration LIBS valvesim_fuzz_parsers)
valvesim_add_fuzzer(model LIBS valvesim_fuzz_parsers)
valvesim_add_fuzzer(detect SOURCES ${PROJECT_SOURCE_DIR}/app/input_checks.cpp
                    LIBS valvesim_vision valvesim_scenarios)

# The sweep-file reader is Python (scripts/sweep.py): this target embeds the interpreter and
# feeds it the bytes (coverage comes from the inputs alone; CPython is not instrumented).
find_package(Python3 COMPONENTS Development.Embed)
if(Python3_Development.Embed_FOUND)
  valvesim_add_fuzzer(sweep LIBS Python3::Python)
endif()
