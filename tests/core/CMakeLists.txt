gpeio_add_test(test_core_geometry SOURCES test_so3_se3.cpp test_manifolds.cpp test_time.cpp test_imu_spread.cpp LIBS gpeio::core)
