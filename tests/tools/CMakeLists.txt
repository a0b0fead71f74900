# Smoke tests of the CLI: `gpeio --help` and `gpeio <cmd> --help` for every subcommand, plus
# `gpeio inspect` on the shared real-data fixtures (skipped when the folder is absent) and
# error exits on bad input.
set(_gpeio $<TARGET_FILE:gpeio>)
add_test(NAME cli.help COMMAND ${_gpeio} --help)
foreach(cmd inspect convert bench-io demo eval simulate bench-sim bench-preint bench-inertial bench-frontend bench-backend bench-pipeline run track
    eval-tracks settings)
  add_test(NAME cli.help.${cmd} COMMAND ${_gpeio} ${cmd} --help)
  set_tests_properties(cli.help.${cmd} PROPERTIES LABELS cli)
endforeach()
add_test(NAME cli.unknown_subcommand_fails COMMAND ${_gpeio} no-such-command)
set_tests_properties(cli.unknown_subcommand_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.inspect_missing_path_fails COMMAND ${_gpeio} inspect /nonexistent/path)
set_tests_properties(cli.inspect_missing_path_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME cli.run_landmark_truth_needs_gt_init
         COMMAND ${_gpeio} run --dataset /nonexistent --tracks /nonexistent/t.txt --landmark-truth
                 --out /nonexistent/out)
set_tests_properties(cli.run_landmark_truth_needs_gt_init PROPERTIES LABELS cli
                     PASS_REGULAR_EXPRESSION "--landmark-truth needs --init gt")
add_test(NAME cli.inspect_fixtures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/inspect_fixtures.sh ${_gpeio} ${GPEIO_DEFAULT_SHARED_DATA})
set_tests_properties(cli.inspect_fixtures PROPERTIES LABELS "cli;realdata" SKIP_RETURN_CODE 77)
add_test(NAME cli.convert_fixtures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/convert_fixtures.sh ${_gpeio} ${GPEIO_DEFAULT_SHARED_DATA})
set_tests_properties(cli.convert_fixtures PROPERTIES LABELS "cli;realdata" SKIP_RETURN_CODE 77)
# `gpeio run` / `gpeio eval` outputs under SIGINT, SIGTERM, --force and a full disk
# (test_run_outputs.py drives the real binary; the full disk is the GPEIO_TEST_FULL_DISK hook).
foreach(case
    Interrupt.test_sigint_with_force_keeps_the_complete_out_and_marks_the_partial
    Interrupt.test_sigterm_without_force_creates_no_out
    Interrupt.test_frontend_run_stops_on_sigint
    FullDisk.test_each_output_on_a_full_disk_is_an_error_naming_it
    FullDisk.test_eval_json_on_a_full_disk_leaves_no_file
    Provenance.test_run_json_records_source_version_and_effective_config)
  string(REGEX REPLACE "^([A-Za-z]+)\\.test_" "\\1." _name ${case})
  string(TOLOWER "run_outputs.${_name}" _name)
  add_test(NAME ${_name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_run_outputs.py
                                 ${_gpeio} ${case})
  set_tests_properties(${_name} PROPERTIES LABELS "cli;outputs" TIMEOUT 300)
endforeach()
# Peak memory of `gpeio run` against input length (a ratio bound, not a timing); excluded from
# sanitizer runs with `ctest -LE memory`.
add_test(NAME run_outputs.memory.peak_memory_is_flat_in_input_length
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_run_outputs.py ${_gpeio}
                 Memory.test_peak_memory_is_flat_in_input_length)
set_tests_properties(run_outputs.memory.peak_memory_is_flat_in_input_length PROPERTIES
                     LABELS "cli;memory" TIMEOUT 300)
# The same from events through the front-end, and under an event burst (run.json reports it).
add_test(NAME run_outputs.memory.peak_memory_from_events_is_flat_and_bounded_under_a_burst
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_run_outputs.py ${_gpeio}
                 Memory.test_peak_memory_from_events_is_flat_in_length_and_bounded_under_a_burst)
set_tests_properties(run_outputs.memory.peak_memory_from_events_is_flat_and_bounded_under_a_burst
                     PROPERTIES LABELS "cli;memory" TIMEOUT 300)
add_test(NAME cli.bad_inputs_are_refused
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_inputs.sh ${_gpeio} ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.bad_inputs_are_refused PROPERTIES LABELS cli TIMEOUT 600)
# `gpeio run` / `track` / `inspect` on each container of the real fixture pair, through the
# dataset source (a nominal camera from the test, as the fixture has none).
foreach(ext bag aedat4)
  add_test(NAME cli.readers_${ext}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_readers_cli.sh ${_gpeio} ${GPEIO_DEFAULT_SHARED_DATA} ${ext})
  set_tests_properties(cli.readers_${ext} PROPERTIES LABELS "cli;realdata" SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
# gpeio bench-io writes one stream in every container and each reader gives the same events
# (exit 1 and MISMATCH otherwise).
add_test(NAME cli.bench_io_reads_the_same_events_from_every_container
         COMMAND ${_gpeio} bench-io --out ${CMAKE_CURRENT_BINARY_DIR}/bench_io --force --events 20000)
set_tests_properties(cli.bench_io_reads_the_same_events_from_every_container PROPERTIES LABELS cli
                     FAIL_REGULAR_EXPRESSION "MISMATCH")
# gpeio eval compares like frames: --est-frame / --gt-frame camera with T_b_c from --dataset /
# --calib against the body-frame evaluation of the same simulated run.
add_test(NAME cli.eval_compares_like_frames
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_eval_frames.py ${_gpeio} ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.eval_compares_like_frames PROPERTIES LABELS cli TIMEOUT 300)
# gpeio simulate --format bag reads back (gpeio convert, gpeio eval --gt FILE.bag) identical to
# the folder output of the same scene and seed.
add_test(NAME cli.simulate_bag_round_trip
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_simulate_bag.py ${_gpeio} ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.simulate_bag_round_trip PROPERTIES LABELS cli TIMEOUT 300)
# gpeio run takes the observation model of its track source (run.json's effective config).
add_test(NAME cli.run_takes_the_observation_model_of_its_track_source
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_observation_model.py ${_gpeio})
set_tests_properties(cli.run_takes_the_observation_model_of_its_track_source PROPERTIES LABELS cli TIMEOUT 300)
# `gpeio bench-pipeline` on 1.5 s of the poster scene (its dataset cache, a build
# against itself, refused arguments).
add_test(NAME cli.bench_pipeline_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_pipeline.sh ${_gpeio} ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.bench_pipeline_end_to_end PROPERTIES LABELS cli TIMEOUT 600 SKIP_RETURN_CODE 77
                     ENVIRONMENT GPEIO_SHARED_DATA=${GPEIO_DEFAULT_SHARED_DATA})
# `gpeio run` splits the tracker over two threads by default (the output is the same for any
# count; the second core is then the tracker's while the back-end waits).
add_test(NAME cli.run_uses_two_tracker_threads_by_default COMMAND ${_gpeio} run --help)
set_tests_properties(cli.run_uses_two_tracker_threads_by_default PROPERTIES LABELS cli
                     PASS_REGULAR_EXPRESSION "Front-end tracker threads \\(2;")
# gpeio track and gpeio run lead the emitted positions by the threshold lag unless --no-lag-lead
# (estimator/frontend/README.md, section 2).
add_test(NAME cli.track_leads_by_the_threshold_lag_clamped_to_0_15_px_by_default COMMAND ${_gpeio} track --help)
set_tests_properties(cli.track_leads_by_the_threshold_lag_clamped_to_0_15_px_by_default PROPERTIES LABELS cli
                     PASS_REGULAR_EXPRESSION "threshold_lag_max_px, 0.15;.*--no-lag-lead")
add_test(NAME cli.run_leads_the_front_end_by_the_threshold_lag_by_default COMMAND ${_gpeio} run --help)
set_tests_properties(cli.run_leads_the_front_end_by_the_threshold_lag_by_default PROPERTIES LABELS cli
                     PASS_REGULAR_EXPRESSION "--no-lag-lead +Front-end: emit the solved positions")
