# cmake --install: the libraries as the CMake package valvesim (find_package(valvesim) gives
# valvesim::core, ::sim, ::vision, ::scenarios) and the pkg-config module valvesim, their
# headers under include/valvesim/, the valvesim executable, and the data valvesim reads
# (panel template, JSON Schema, shipped scenarios and demonstrations) under share/valvesim/.
include(CMakePackageConfigHelpers)

set(VALVESIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/valvesim)
set(VALVESIM_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/valvesim)

install(TARGETS valvesim_core valvesim_sim valvesim_vision valvesim_scenarios
        EXPORT valvesimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS valvesim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Headers: every one of the four libraries but sim's Bullet internals (Bullet never leaks into a
# public header: sim/world.hpp).
foreach(_dir core sim vision scenarios)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/valvesim/${_dir}
          FILES_MATCHING PATTERN "*.hpp"
          PATTERN "world_impl.hpp" EXCLUDE PATTERN "bullet_*.hpp" EXCLUDE
          PATTERN "arm_servos.hpp" EXCLUDE PATTERN "gripper.hpp" EXCLUDE
          PATTERN "panel_multibody.hpp" EXCLUDE PATTERN "vehicle_multibody.hpp" EXCLUDE
          PATTERN "contacts.hpp" EXCLUDE PATTERN "demos" EXCLUDE PATTERN "suite" EXCLUDE)
endforeach()

# Data: the layout of the source tree, so DataDir() finds the same relative paths.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${VALVESIM_INSTALL_DATADIR}/assets)
install(FILES ${PROJECT_SOURCE_DIR}/scenarios/nominal.json
              ${PROJECT_SOURCE_DIR}/scenarios/perturbed.json
              ${PROJECT_SOURCE_DIR}/scenarios/valvesim.schema.json
        DESTINATION ${VALVESIM_INSTALL_DATADIR}/scenarios)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/demos ${PROJECT_SOURCE_DIR}/scenarios/suite
        DESTINATION ${VALVESIM_INSTALL_DATADIR}/scenarios)

# The CMake package.
install(EXPORT valvesimTargets NAMESPACE valvesim:: DESTINATION ${VALVESIM_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/valvesimConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/valvesimConfig.cmake
                              INSTALL_DESTINATION ${VALVESIM_INSTALL_CMAKEDIR}
                              PATH_VARS VALVESIM_INSTALL_DATADIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/valvesimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/valvesimConfig.cmake
              ${PROJECT_BINARY_DIR}/valvesimConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindOpenCV.cmake
        DESTINATION ${VALVESIM_INSTALL_CMAKEDIR})

# The pkg-config module (static libraries: Bullet and OSMesa are in its Requires).
get_target_property(_opencv_includes opencv_core INTERFACE_INCLUDE_DIRECTORIES)
list(TRANSFORM _opencv_includes PREPEND "-I")
list(JOIN _opencv_includes " " VALVESIM_OPENCV_CFLAGS)
# Relocatable: the prefix is found from the .pc file's own folder (cmake --install --prefix).
file(RELATIVE_PATH VALVESIM_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig"
     "${CMAKE_INSTALL_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/valvesim.pc.in ${PROJECT_BINARY_DIR}/valvesim.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/valvesim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
