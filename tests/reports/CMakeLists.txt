# Reports: regenerate.sh end to end (--smoke on whole_room: 2 runs of 3 s), the study files'
# `report:` recipes, and the tree checks (paths named in markdown exist; PNGs few and small;
# no absolute path of a machine in a committed file), and the front-end study scripts on small inputs.
set(_py /usr/bin/python3)
set(_t ${CMAKE_CURRENT_SOURCE_DIR}/test_reports.py)
foreach(case
    Regenerate.test_smoke_run_rebuilds_and_compares_a_committed_report
    Regenerate.test_refuses_a_missing_binary_or_one_built_from_another_commit
    Regenerate.test_refuses_an_out_folder_that_is_not_empty
    Regenerate.test_names_an_unknown_study_and_a_study_without_recipe
    Recipes.test_every_results_folder_is_written_by_a_study_recipe
    Recipes.test_every_committed_study_file_is_accepted_by_the_harness
    TreeChecks.test_every_study_and_results_path_named_in_markdown_exists
    TreeChecks.test_a_missing_path_or_a_path_absent_at_its_commit_is_named
    TreeChecks.test_no_committed_file_holds_an_absolute_path_of_a_machine
    TreeChecks.test_a_machine_path_in_a_committed_file_is_named
    TreeChecks.test_committed_pngs_are_few_per_folder_and_small
    TreeChecks.test_a_large_png_or_a_crowded_results_folder_is_named
    TrackScripts.test_a_revival_onto_another_point_is_counted_as_a_false_match
    TrackScripts.test_track_reid_names_a_missing_input
    TrackScripts.test_track_outages_counts_the_bins_without_tracks_and_how_the_tracks_ended
    TrackScripts.test_track_trail_splits_the_error_along_and_across_the_motion
    TrackScripts.test_track_trail_names_a_missing_input_and_a_bad_value
    TrackScripts.test_track_first_obs_gives_each_early_observations_along_error_by_birth_speed
    TrackScripts.test_track_lead_measures_a_correction_along_the_motion
    TrackScripts.test_track_lead_names_a_missing_input_and_a_bad_image_size
    TrackScripts.test_obs_weighting_finds_the_independent_weighting_consistent_on_independent_errors
    TrackScripts.test_obs_weighting_finds_the_track_offset_consistent_on_a_constant_plus_white_error
    TrackScripts.test_obs_weighting_names_a_report_without_its_table
    TrackScripts.test_gross_reach_sorts_the_used_observations_by_error_and_names_the_lagging_track
    TrackScripts.test_gross_reach_names_a_missing_error_file_and_an_observation_it_lacks
    TrackScripts.test_nees_axes_puts_an_orientation_error_on_its_covariance_axis_and_in_yaw_or_tilt)
  string(REGEX REPLACE "^([A-Za-z]+)\\.test_" "\\1." _name ${case})
  string(TOLOWER "reports.${_name}" _name)
  add_test(NAME ${_name} COMMAND ${_py} ${_t} ${CMAKE_BINARY_DIR} ${case})
  set_tests_properties(${_name} PROPERTIES LABELS "reports" TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()
