# gpeio::harness: the Monte-Carlo harness of `gpeio montecarlo / merge / report` (study files
# and their expansion, run execution, results files, merge). It is neither the estimator nor
# the simulator, so it may link both (README.md).
file(GLOB _harness_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(NOT TARGET gpeio::simulator)
  list(REMOVE_ITEM _harness_srcs ${CMAKE_CURRENT_SOURCE_DIR}/src/simulated_dataset.cpp)
endif()
add_library(gpeio_harness STATIC ${_harness_srcs})
add_library(gpeio::harness ALIAS gpeio_harness)
target_include_directories(gpeio_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gpeio_harness
  PUBLIC gpeio::core nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE gpeio_cli_common gpeio_warnings yaml-cpp ${OpenCV_LIBS})
target_include_directories(gpeio_harness SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# PUBLIC: simulated_dataset.h gives gpeio run its dataset (gpeio::pipeline) when it has one.
gpeio_link_optional(gpeio_harness PUBLIC)
