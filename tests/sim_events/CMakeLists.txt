# Event and frame simulator tests (synthetic images, no renderer) and the event-step benchmark.
if(TARGET gpeio::simulator)
  gpeio_add_test(test_sim_events
    SOURCES test_event_sim_core.cpp test_event_sim_noise.cpp test_sampling_frames.cpp
            test_event_sim_fast.cpp
    LIBS gpeio::simulator
    LABELS simulator
    TIMEOUT 120)
  # test_event_sim_fast.cpp checks the private event_sim_math.h
  target_include_directories(test_sim_events PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../simulator/src)
  # Not a test: prints the event-step cost (see benchmarkEventStep in event_sim.h).
  add_executable(bench_event_step bench_event_step.cpp)
  target_link_libraries(bench_event_step PRIVATE gpeio::simulator gpeio_warnings)
endif()
