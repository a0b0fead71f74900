# The single CLI program `gpeio` with subcommands. Each subcommand lives in its own
# cmd_<name>.cpp and is listed in commands.h / main.cpp. Only tools write files.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB _tool_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gpeio ${_tool_srcs})
target_link_libraries(gpeio PRIVATE gpeio::core gpeio_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json yaml-cpp Threads::Threads)
foreach(lib inertial eval simulator backend frontend pipeline)
  if(TARGET gpeio::${lib})
    target_link_libraries(gpeio PRIVATE gpeio::${lib})
    string(TOUPPER ${lib} _LIB)
    target_compile_definitions(gpeio PRIVATE GPEIO_HAVE_${_LIB}=1)
  endif()
endforeach()
