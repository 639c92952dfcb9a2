# Debian's component packages (libopencv-core-dev, -imgproc-dev, -imgcodecs-dev, -ml-dev) ship
# no CMake config (only the big libopencv-dev meta package does), so find the libraries
# directly. Defines imported targets murmur::opencv_<component>.
include_guard(GLOBAL)
find_path(MURMUR_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(component core imgproc imgcodecs ml)
  find_library(MURMUR_OPENCV_${component}_LIBRARY opencv_${component})
  if(MURMUR_OPENCV_${component}_LIBRARY AND NOT TARGET murmur::opencv_${component})
    add_library(murmur::opencv_${component} UNKNOWN IMPORTED)
    set_target_properties(murmur::opencv_${component} PROPERTIES
      IMPORTED_LOCATION ${MURMUR_OPENCV_${component}_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${MURMUR_OPENCV_INCLUDE_DIR})
  endif()
endforeach()
