# valvesim_app: CLI subcommands and output writers; the valvesim executable is main.cpp.
file(GLOB VALVESIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM VALVESIM_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(valvesim_app STATIC ${VALVESIM_APP_SOURCES})
# camera.avi (app/camera_video.hpp) is read back with OpenCV's video I/O, for the app only (the
# installed libraries do not need it).
find_package(OpenCV REQUIRED COMPONENTS videoio)
target_link_libraries(valvesim_app PUBLIC valvesim_core valvesim_scenarios valvesim_sim
                      valvesim_vision opencv_videoio nlohmann_json::nlohmann_json CLI11::CLI11)
# The data folder of an installed valvesim, relative to its executable's folder (app/commands.hpp,
# DataDir).
file(RELATIVE_PATH VALVESIM_DATA_DIR_FROM_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/valvesim")
target_compile_definitions(valvesim_app PUBLIC VALVESIM_VERSION="${PROJECT_VERSION}"
                           VALVESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VALVESIM_DATA_DIR_FROM_BINDIR="${VALVESIM_DATA_DIR_FROM_BINDIR}")
add_executable(valvesim main.cpp)
target_link_libraries(valvesim PRIVATE valvesim_app)
