# Finds the OpenCV modules valvesim uses from Debian's per-module -dev packages
# (libopencv-core-dev, ...), which ship headers and libraries but not
# OpenCVConfig.cmake (that comes only with the umbrella libopencv-dev, which
# pulls VTK and MPI). If a full OpenCVConfig.cmake exists, it is used instead.
#   find_package(OpenCV REQUIRED COMPONENTS core imgproc ...)
# Defines imported targets opencv_<component> and OpenCV_LIBS.
find_package(OpenCV CONFIG QUIET COMPONENTS ${OpenCV_FIND_COMPONENTS})
if(OpenCV_FOUND)
  return()
endif()

find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(OpenCV_LIBS)
foreach(_c IN LISTS OpenCV_FIND_COMPONENTS)
  find_library(OpenCV_${_c}_LIBRARY NAMES opencv_${_c})
  if(OpenCV_${_c}_LIBRARY AND NOT TARGET opencv_${_c})
    add_library(opencv_${_c} UNKNOWN IMPORTED)
    set_target_properties(opencv_${_c} PROPERTIES
      IMPORTED_LOCATION "${OpenCV_${_c}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${OpenCV_INCLUDE_DIR}")
  endif()
  if(OpenCV_${_c}_LIBRARY)
    set(OpenCV_${_c}_FOUND TRUE)
    list(APPEND OpenCV_LIBS opencv_${_c})
  else()
    set(OpenCV_${_c}_FOUND FALSE)
  endif()
endforeach()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(OpenCV REQUIRED_VARS OpenCV_INCLUDE_DIR OpenCV_LIBS
  HANDLE_COMPONENTS)
