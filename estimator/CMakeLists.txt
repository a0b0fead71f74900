# Estimator side. Each sub-folder is one library target:
#   core      gpeio::core      geometry, types, camera models, dataset I/O (shared with the simulator)
#   inertial  gpeio::inertial  IMU preintegration, GP (UGPM-style) preintegration, WNOA SE(3) prior
#   eval      gpeio::eval      trajectory alignment and error metrics
#   pipeline  gpeio::pipeline  the live pipeline: dataset source -> front-end -> back-end
# Helper: every module globs its own src/*.cpp so modules can grow independently.
function(gpeio_add_module name)
  # Usage: gpeio_add_module(<name> PUBLIC_DEPS ... PRIVATE_DEPS ...)
  cmake_parse_arguments(M "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(NOT _srcs)
    return()  # module not started yet: no target, dependants check if(TARGET ...)
  endif()
  add_library(gpeio_${name} ${_srcs})
  add_library(gpeio::${name} ALIAS gpeio_${name})
  target_include_directories(gpeio_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(gpeio_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE gpeio_warnings ${M_PRIVATE_DEPS})
endfunction()

add_subdirectory(core)
add_subdirectory(inertial)
add_subdirectory(eval)
add_subdirectory(frontend)
add_subdirectory(backend)
add_subdirectory(pipeline)
