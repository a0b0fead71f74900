# Test suite. Every test file is registered through gpeio_add_test(); each area has
# its own CMakeLists.txt. Tests that need ../shared/data read GPEIO_SHARED_DATA (default
# below) and skip with a message when it is absent.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(gpeio_test_support STATIC support/test_support.cpp)
target_include_directories(gpeio_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(gpeio_test_support PUBLIC gpeio::core GTest::gtest GTest::gmock
                      PRIVATE gpeio_warnings)
target_compile_definitions(gpeio_test_support PRIVATE
  GPEIO_DEFAULT_SHARED_DATA="${GPEIO_DEFAULT_SHARED_DATA}"
  GPEIO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# gpeio_add_test(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [TIMEOUT s])
function(gpeio_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} gpeio_test_support GTest::gtest_main gpeio_warnings)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

# The test helpers' own tests (scratch folders removed at each test's end).
gpeio_add_test(test_support_scratch SOURCES support/test_scratch_dir.cpp LABELS support)

file(GLOB _areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${_areas})
  if(NOT area STREQUAL "support" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# Sanitizer builds (GPEIO_SANITIZE, tests/README.md): every test runs with these run-time
# options, so a plain `ctest` in the build folder uses them. They are set in ctest's own
# environment by a ctest include file of every test folder (read before any test starts),
# which reaches the discovered gtest cases and the plain add_test ones alike.
if(GPEIO_SANITIZE)
  set(_san_supp ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers)
  set(_san_env_file ${CMAKE_CURRENT_BINARY_DIR}/sanitizer_env.cmake)
  file(WRITE ${_san_env_file}
    "# Leaks fail the test; the suppressions name third-party libraries only (see the files).\n"
    "set(ENV{ASAN_OPTIONS} \"detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1\")\n"
    "set(ENV{LSAN_OPTIONS} \"suppressions=${_san_supp}/lsan.supp:print_suppressions=0\")\n"
    "# -fno-sanitize-recover already aborts on UB; print where it happened.\n"
    "set(ENV{UBSAN_OPTIONS} \"print_stacktrace=1:halt_on_error=1\")\n"
    "set(ENV{TSAN_OPTIONS} \"halt_on_error=1:second_deadlock_stack=1:suppressions=${_san_supp}/tsan.supp\")\n")
  get_property(_san_dirs DIRECTORY PROPERTY SUBDIRECTORIES)
  foreach(dir ${CMAKE_CURRENT_SOURCE_DIR} ${_san_dirs})
    set_property(DIRECTORY ${dir} APPEND PROPERTY TEST_INCLUDE_FILES ${_san_env_file})
  endforeach()
endif()
