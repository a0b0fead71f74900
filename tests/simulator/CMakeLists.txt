# The simulator's render-thread hand-off (simulator/src/sample_ring.h) with a fake renderer.
# Header-only and free of OSMesa, so it is built in every configuration, the ThreadSanitizer
# build (.ci/tsan.sh, simulator off) included.
find_package(Threads REQUIRED)
gpeio_add_test(test_simulator_ring
  SOURCES test_sample_ring.cpp
  LIBS Threads::Threads
  LABELS simulator)
target_include_directories(test_simulator_ring PRIVATE ${CMAKE_SOURCE_DIR}/simulator/src)
