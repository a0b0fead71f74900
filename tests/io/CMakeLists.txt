gpeio_add_test(test_io_camera SOURCES test_camera.cpp LIBS gpeio::core)
gpeio_add_test(test_io_readers
  SOURCES test_io_text.cpp test_io_ecd.cpp test_io_formats.cpp test_io_summary.cpp
  LIBS gpeio::core)
gpeio_add_test(test_io_real_data SOURCES test_io_real_data.cpp LIBS gpeio::core LABELS realdata)
gpeio_add_test(test_io_aedat4 SOURCES test_io_aedat4.cpp LIBS gpeio::core lz4 zstd LABELS realdata)
gpeio_add_test(test_io_rosbag SOURCES test_io_rosbag.cpp LIBS gpeio::core LABELS realdata)
