# The single CLI program `gpeio` with subcommands. Each subcommand lives in its own
# cmd_<name>.cpp and is listed in commands.h / main.cpp. Only tools write files.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)  # convert writes PNG frames

# Links the estimator and simulator libraries this build has, each with GPEIO_HAVE_<LIB>=1.
function(gpeio_link_optional target scope)
  foreach(lib inertial eval simulator backend frontend pipeline)
    if(TARGET gpeio::${lib})
      target_link_libraries(${target} ${scope} gpeio::${lib})
      string(TOUPPER ${lib} _LIB)
      target_compile_definitions(${target} ${scope} GPEIO_HAVE_${_LIB}=1)
    endif()
  endforeach()
endfunction()

# run.json and the study manifests record the source version (run_provenance.h): the header
# is regenerated at every build (a new HEAD or a dirty tree shows) and once at configure time.
set(_version_h ${CMAKE_CURRENT_BINARY_DIR}/generated/gpeio_source_version.h)
set(_version_cmd ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${_version_h}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/source_version.cmake)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/generated)
execute_process(COMMAND ${_version_cmd})
add_custom_target(gpeio_source_version COMMAND ${_version_cmd} BYPRODUCTS ${_version_h} VERBATIM)

# The back-end `--set` overrides (run_setup) and the provenance (run_provenance), shared by
# the CLI and the Monte-Carlo harness library.
add_library(gpeio_cli_common STATIC run_setup.cpp run_provenance.cpp)
target_include_directories(gpeio_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(gpeio_cli_common PUBLIC gpeio::core nlohmann_json::nlohmann_json
                      PRIVATE gpeio_warnings)
gpeio_link_optional(gpeio_cli_common PUBLIC)
add_dependencies(gpeio_cli_common gpeio_source_version)

add_subdirectory(harness)

file(GLOB _tool_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _tool_srcs ${CMAKE_CURRENT_SOURCE_DIR}/run_setup.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/run_provenance.cpp)
add_executable(gpeio ${_tool_srcs})
target_link_libraries(gpeio PRIVATE gpeio::core gpeio::harness gpeio_cli_common gpeio_warnings
                      CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp Threads::Threads
                      ${OpenCV_LIBS})
target_include_directories(gpeio SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# bench-io writes its HDF5 and AEDAT4 (LZ4 flatbuffer) files itself: the libraries core found.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPEIO_BENCH_LZ4 REQUIRED IMPORTED_TARGET liblz4)
target_link_libraries(gpeio PRIVATE PkgConfig::GPEIO_HDF5 PkgConfig::GPEIO_BENCH_LZ4)
target_include_directories(gpeio SYSTEM PRIVATE ${GPEIO_FLATBUFFERS_INCLUDE})
gpeio_link_optional(gpeio PRIVATE)
# Where `gpeio report` finds its generator, `gpeio montecarlo` the scenes and `gpeio table1`
# the shipped calibrations and published figures by default (on those three files only: the
# other objects stay shared in the compiler cache across checkouts).
set_source_files_properties(cmd_report.cpp cmd_montecarlo.cpp cmd_table1.cpp PROPERTIES
                            COMPILE_DEFINITIONS GPEIO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(gpeio gpeio_source_version)
target_include_directories(gpeio PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
