# Google Benchmark programs: they print numbers; they are not tests.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(_src IN LISTS _benches)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE valvesim_app valvesim_testbed benchmark::benchmark)
  target_compile_definitions(${_name} PRIVATE VALVESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The floors (scripts/bench.sh) call Bullet and OpenGL themselves.
target_link_libraries(floor_bullet_bench PRIVATE PkgConfig::BULLET)
target_link_libraries(floor_render_bench PRIVATE PkgConfig::OSMESA)
