if(TARGET gpeio::eval)
  find_package(nlohmann_json 3 REQUIRED)
  gpeio_add_test(test_eval
    SOURCES test_alignment.cpp test_metrics.cpp test_nees.cpp test_trajectory_io.cpp
            test_evaluate.cpp test_frames.cpp
    LIBS gpeio::eval nlohmann_json::nlohmann_json
    TIMEOUT 120)
endif()
