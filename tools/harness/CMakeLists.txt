# gpeio::harness: the Monte-Carlo harness of `gpeio montecarlo / merge / report` (study files
# and their expansion, run execution, results files, merge). It is neither the estimator nor
# the simulator, so it may link both (README.md).
file(GLOB _harness_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gpeio_harness STATIC ${_harness_srcs})
add_library(gpeio::harness ALIAS gpeio_harness)
target_include_directories(gpeio_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gpeio_harness
  PUBLIC gpeio::core nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE gpeio_cli_common gpeio_warnings yaml-cpp)
gpeio_link_optional(gpeio_harness PRIVATE)
