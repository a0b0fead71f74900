# Recording faults of the simulator (scene key faults:): each fault on its own against the
# fault-free output of the same scene and seed.
if(TARGET gpeio::simulator)
  gpeio_add_test(test_sim_faults
    SOURCES test_faults.cpp
    LIBS gpeio::simulator
    LABELS simulator
    TIMEOUT 600)
endif()
