# Fuzz entry points of the io text parsers, the AEDAT4 and ROS1 bag readers, and the scene
# and study loaders; the committed
# seed corpus is corpus/<target>/ (valid_* accepted, reject_* rejected).
#  * Always: test_io_fuzz_replay and test_loaders_fuzz_replay (gcc/gtest) replay the corpus
#    and deterministic mutations of it.
#  * -DGPEIO_BUILD_FUZZERS=ON with clang (CXX=clang++-14): one libFuzzer binary per target,
#    fuzz_<target> (target = the corpus folder name), all in the custom target `fuzzers`.
#    The top-level CMakeLists.txt instruments the whole build for them (.ci/fuzz.sh runs them).
gpeio_add_test(test_io_fuzz_replay SOURCES test_fuzz_replay.cpp fuzz_entry.cpp fuzz_replay.cpp
               LIBS gpeio::core)

# The study loader lives in gpeio::harness (tools/harness/src/study_plan.cpp); its one source
# file is compiled in.
if(TARGET gpeio_simulator)
  add_library(gpeio_fuzz_loaders STATIC fuzz_loaders.cpp ${PROJECT_SOURCE_DIR}/tools/harness/src/study_plan.cpp)
  target_include_directories(gpeio_fuzz_loaders PRIVATE ${PROJECT_SOURCE_DIR}/tools
                           ${PROJECT_SOURCE_DIR}/tools/harness/include)
  target_compile_definitions(gpeio_fuzz_loaders PRIVATE GPEIO_HAVE_SIMULATOR=1)
  target_link_libraries(gpeio_fuzz_loaders PUBLIC gpeio::simulator yaml-cpp PRIVATE gpeio_warnings)
  gpeio_add_test(test_loaders_fuzz_replay SOURCES test_loaders_fuzz_replay.cpp fuzz_replay.cpp
                 LIBS gpeio_fuzz_loaders LABELS simulator)
endif()

if(GPEIO_BUILD_FUZZERS)
  add_library(gpeio_fuzz_io STATIC fuzz_entry.cpp)
  target_link_libraries(gpeio_fuzz_io PUBLIC gpeio::core PRIVATE gpeio_warnings)
  add_custom_target(fuzzers)
  # <Target enum name>:<corpus folder name>
  set(_targets Seconds:seconds Events:events EcdImu:ecd_imu EcdGroundTruth:ecd_groundtruth
      EcdImages:ecd_images EcdCalib:ecd_calib GroundTruthFull:groundtruth_full
      Landmarks:landmarks EurocImu:euroc_imu EurocGroundTruth:euroc_groundtruth Tum:tum
      CsvTrajectory:csv_trajectory Tracks:tracks KalibrCamchain:kalibr_camchain
      KalibrImu:kalibr_imu EurocSensor:euroc_sensor Aedat4:aedat4 Rosbag:rosbag)
  if(TARGET gpeio_fuzz_loaders)
    list(APPEND _targets runSceneTarget:scene runStudyTarget:study)
  endif()
  foreach(pair ${_targets})
    string(REPLACE ":" ";" pair "${pair}")
    list(GET pair 0 _entry)
    list(GET pair 1 _name)
    add_executable(fuzz_${_name} fuzz_libfuzzer.cpp)
    target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
    if(_entry MATCHES "^run")
      target_compile_definitions(fuzz_${_name} PRIVATE GPEIO_FUZZ_LOADER=${_entry})
      target_link_libraries(fuzz_${_name} PRIVATE gpeio_fuzz_loaders gpeio_warnings)
    else()
      target_compile_definitions(fuzz_${_name} PRIVATE GPEIO_FUZZ_TARGET=${_entry})
      target_link_libraries(fuzz_${_name} PRIVATE gpeio_fuzz_io gpeio_warnings)
    endif()
    add_dependencies(fuzzers fuzz_${_name})
  endforeach()
endif()
# MVSEC HDF5 reader (fuzz_mvsec.h): the gcc replay always; fuzz_mvsec with the fuzzers.
add_library(gpeio_fuzz_mvsec STATIC fuzz_mvsec.cpp)
target_link_libraries(gpeio_fuzz_mvsec PUBLIC gpeio::core PkgConfig::GPEIO_HDF5 PRIVATE gpeio_warnings)
gpeio_add_test(test_mvsec_fuzz_replay SOURCES test_mvsec_fuzz_replay.cpp fuzz_replay.cpp LIBS gpeio_fuzz_mvsec)
if(GPEIO_BUILD_FUZZERS)
  add_executable(fuzz_mvsec fuzz_mvsec_libfuzzer.cpp)
  target_link_options(fuzz_mvsec PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_mvsec PRIVATE gpeio_fuzz_mvsec gpeio_warnings)
  add_dependencies(fuzzers fuzz_mvsec)
endif()
