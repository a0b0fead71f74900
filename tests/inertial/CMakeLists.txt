# Inertial module tests: one gpeio_add_test per line (other helpers append their own lines).
gpeio_add_test(test_preintegration SOURCES test_preintegration.cpp LIBS gpeio::inertial)
gpeio_add_test(test_imu_factor SOURCES test_imu_factor.cpp LIBS gpeio::inertial)
gpeio_add_test(test_wnoa SOURCES test_wnoa.cpp LIBS gpeio::inertial)
gpeio_add_test(test_gp_preintegration SOURCES test_gp_preintegration.cpp test_gp_factor.cpp LIBS gpeio::inertial)
gpeio_add_test(test_wnoa_qc SOURCES test_wnoa_qc.cpp LIBS gpeio::inertial)
