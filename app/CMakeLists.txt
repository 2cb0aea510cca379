# valvesim_app: CLI subcommands and output writers; the valvesim executable is main.cpp.
file(GLOB VALVESIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM VALVESIM_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(valvesim_app STATIC ${VALVESIM_APP_SOURCES})
# ROS bag export and import (app/rosbag/bag_io.hpp): Debian's ROS 1 libraries. Their generated
# message headers need C++17, so they are compiled apart. rosbag_storage's pkg-config file names
# a pluginlib.pc Debian does not ship, and its headers reach ROS 2 folders laid out as
# /usr/include/NAME/NAME: the library and those folders are named here.
pkg_check_modules(ROS_MSGS REQUIRED IMPORTED_TARGET roscpp_serialization rostime std_msgs
                  geometry_msgs sensor_msgs tf2_msgs)
add_library(valvesim_rosbag STATIC rosbag/bag_io.cpp)
set_target_properties(valvesim_rosbag PROPERTIES CXX_STANDARD 17)
target_include_directories(valvesim_rosbag PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(valvesim_rosbag SYSTEM PRIVATE /usr/include/pluginlib
                           /usr/include/class_loader /usr/include/rcpputils /usr/include/rcutils
                           /usr/include/ament_index_cpp)
target_link_libraries(valvesim_rosbag PRIVATE PkgConfig::ROS_MSGS rosbag_storage boost_filesystem
                      console_bridge class_loader)
# camera.avi (app/camera_video.hpp) is read back with OpenCV's video I/O, for the app only (the
# installed libraries do not need it).
find_package(OpenCV REQUIRED COMPONENTS videoio)
target_link_libraries(valvesim_app PUBLIC valvesim_core valvesim_scenarios valvesim_sim
                      valvesim_vision valvesim_rosbag opencv_videoio nlohmann_json::nlohmann_json CLI11::CLI11)
# The data folder of an installed valvesim, relative to its executable's folder (app/commands.hpp,
# DataDir).
file(RELATIVE_PATH VALVESIM_DATA_DIR_FROM_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/valvesim")
target_compile_definitions(valvesim_app PUBLIC VALVESIM_VERSION="${PROJECT_VERSION}"
                           VALVESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           VALVESIM_DATA_DIR_FROM_BINDIR="${VALVESIM_DATA_DIR_FROM_BINDIR}")
add_executable(valvesim main.cpp)
target_link_libraries(valvesim PRIVATE valvesim_app)
