# Smoke tests of the CLI: `gpeio --help` and `gpeio <cmd> --help` for every subcommand, plus
# `gpeio inspect` on the shared real-data fixtures (skipped when the folder is absent) and
# error exits on bad input.
set(_gpeio $<TARGET_FILE:gpeio>)
add_test(NAME cli.help COMMAND ${_gpeio} --help)
foreach(cmd inspect convert bench-io demo eval simulate bench-sim bench-preint bench-inertial bench-frontend bench-backend run track
    eval-tracks)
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
