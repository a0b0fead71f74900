gpeio_add_test(test_io_camera SOURCES test_camera.cpp LIBS gpeio::core)
gpeio_add_test(test_io_readers
  SOURCES test_io_text.cpp test_io_ecd.cpp test_io_formats.cpp test_io_summary.cpp
  LIBS gpeio::core)
gpeio_add_test(test_io_real_data SOURCES test_io_real_data.cpp LIBS gpeio::core LABELS realdata)
gpeio_add_test(test_io_aedat4 SOURCES test_io_aedat4.cpp LIBS gpeio::core lz4 zstd LABELS realdata)
gpeio_add_test(test_io_rosbag SOURCES test_io_rosbag.cpp LIBS gpeio::core LABELS realdata)
# Writes its bags with librosbag: the headers and libraries found by estimator/core.
gpeio_add_test(test_io_rosbag_messages SOURCES test_io_rosbag_messages.cpp
  LIBS gpeio::core ${GPEIO_LIB_rosbag_storage} ${GPEIO_LIB_roscpp_serialization} ${GPEIO_LIB_rostime}
       ${GPEIO_LIB_cpp_common} ${GPEIO_LIB_console_bridge} ${GPEIO_LIB_boost_filesystem})
target_include_directories(test_io_rosbag_messages SYSTEM PRIVATE ${GPEIO_ROSBAG_INCLUDE}
  ${GPEIO_PLUGINLIB_INCLUDE} ${GPEIO_CLASS_LOADER_INCLUDE} ${GPEIO_RCPPUTILS_INCLUDE}
  ${GPEIO_RCUTILS_INCLUDE} ${GPEIO_AMENT_INDEX_INCLUDE})
gpeio_add_test(test_io_output_file SOURCES test_io_output_file.cpp LIBS gpeio::core)
gpeio_add_test(test_io_dataset_sources SOURCES test_io_dataset_sources.cpp LIBS gpeio::core LABELS realdata)
# Writes its MVSEC-layout files with the HDF5 C API (the library estimator/core finds).
gpeio_add_test(test_io_mvsec SOURCES test_io_mvsec.cpp LIBS gpeio::core PkgConfig::GPEIO_HDF5)
