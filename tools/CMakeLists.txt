# The single CLI program `gpeio` with subcommands. Each subcommand lives in its own
# cmd_<name>.cpp and is listed in commands.h / main.cpp. Only tools write files.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)  # convert writes PNG frames
file(GLOB _tool_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gpeio ${_tool_srcs})
target_link_libraries(gpeio PRIVATE gpeio::core gpeio_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json yaml-cpp Threads::Threads ${OpenCV_LIBS})
target_include_directories(gpeio SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
foreach(lib inertial eval simulator backend frontend)
  if(TARGET gpeio::${lib})
    target_link_libraries(gpeio PRIVATE gpeio::${lib})
    string(TOUPPER ${lib} _LIB)
    target_compile_definitions(gpeio PRIVATE GPEIO_HAVE_${_LIB}=1)
  endif()
endforeach()
