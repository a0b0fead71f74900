# Binary recording readers: AEDAT4 (LZ4 / zstd packets of flatbuffers), ROS1 bags and MVSEC HDF5.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPEIO_LZ4 IMPORTED_TARGET liblz4)
pkg_check_modules(GPEIO_ZSTD IMPORTED_TARGET libzstd)
pkg_check_modules(GPEIO_HDF5 IMPORTED_TARGET GLOBAL hdf5)
find_path(GPEIO_FLATBUFFERS_INCLUDE flatbuffers/flatbuffers.h)
# Debian 12's rosbag_storage.pc requires a pluginlib.pc that no package ships, and its CMake
# config goes through ament (ROS 2); so the headers and libraries are found directly. bag.h
# includes <pluginlib/class_loader.hpp>, installed in the ROS 2 layout (include/<pkg>/<pkg>/),
# as are the class_loader, rcpputils, rcutils and ament_index_cpp headers it pulls in.
find_path(GPEIO_ROSBAG_INCLUDE rosbag/bag.h)
find_path(GPEIO_PLUGINLIB_INCLUDE pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(GPEIO_CLASS_LOADER_INCLUDE class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(GPEIO_RCPPUTILS_INCLUDE rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(GPEIO_RCUTILS_INCLUDE rcutils/types.h PATH_SUFFIXES rcutils)
find_path(GPEIO_AMENT_INDEX_INCLUDE ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
set(_rosbag_libs "")
foreach(_lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge boost_filesystem
    roslz4 bz2)
  find_library(GPEIO_LIB_${_lib} ${_lib})
  if(GPEIO_LIB_${_lib})
    list(APPEND _rosbag_libs ${GPEIO_LIB_${_lib}})
  else()
    set(GPEIO_ROSBAG_INCLUDE GPEIO_ROSBAG_INCLUDE-NOTFOUND)
  endif()
endforeach()
set(_missing "")
if(NOT GPEIO_LZ4_FOUND)
  list(APPEND _missing liblz4-dev)
endif()
if(NOT GPEIO_ZSTD_FOUND)
  list(APPEND _missing libzstd-dev)
endif()
if(NOT GPEIO_HDF5_FOUND)
  list(APPEND _missing libhdf5-dev)
endif()
if(NOT GPEIO_FLATBUFFERS_INCLUDE)
  list(APPEND _missing libflatbuffers-dev)
endif()
if(NOT GPEIO_ROSBAG_INCLUDE OR NOT GPEIO_PLUGINLIB_INCLUDE OR NOT GPEIO_CLASS_LOADER_INCLUDE
   OR NOT GPEIO_RCPPUTILS_INCLUDE OR NOT GPEIO_RCUTILS_INCLUDE OR NOT GPEIO_AMENT_INDEX_INCLUDE)
  list(APPEND _missing librosbag-storage-dev)
endif()
if(_missing)
  list(JOIN _missing " " _missing)
  message(FATAL_ERROR "gpeio core (AEDAT4 / ROS1 bag / MVSEC HDF5 readers) needs the Debian packages: ${_missing}"
                      " (apt-get install ${_missing}, or run tools/setup.sh build)")
endif()

gpeio_add_module(core
  PUBLIC_DEPS Eigen3::Eigen Ceres::ceres
  PRIVATE_DEPS yaml-cpp PkgConfig::GPEIO_LZ4 PkgConfig::GPEIO_ZSTD PkgConfig::GPEIO_HDF5 ${_rosbag_libs})
target_include_directories(gpeio_core SYSTEM PRIVATE ${GPEIO_FLATBUFFERS_INCLUDE}
  ${GPEIO_ROSBAG_INCLUDE} ${GPEIO_PLUGINLIB_INCLUDE} ${GPEIO_CLASS_LOADER_INCLUDE}
  ${GPEIO_RCPPUTILS_INCLUDE} ${GPEIO_RCUTILS_INCLUDE} ${GPEIO_AMENT_INDEX_INCLUDE})
