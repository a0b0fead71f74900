gpeio_add_test(test_frontend_patch SOURCES test_patch_cost.cpp LIBS gpeio::frontend)
gpeio_add_test(test_frontend_tracker SOURCES test_tracker.cpp LIBS gpeio::frontend)
gpeio_add_test(test_frontend_manager SOURCES test_feature_manager.cpp LIBS gpeio::frontend)
gpeio_add_test(test_frontend_patch_linear SOURCES test_patch_linear.cpp LIBS gpeio::frontend)
target_include_directories(test_frontend_patch_linear PRIVATE ${PROJECT_SOURCE_DIR}/estimator/frontend/src)
gpeio_add_test(test_frontend_pipeline SOURCES test_pipeline.cpp LIBS gpeio::frontend)
if(TARGET gpeio)
  gpeio_add_test(test_frontend_track_cli SOURCES test_track_cli.cpp LABELS "cli;realdata")
  target_compile_definitions(test_frontend_track_cli PRIVATE GPEIO_CLI="$<TARGET_FILE:gpeio>")
  add_dependencies(test_frontend_track_cli gpeio)
endif()
if(TARGET gpeio)
  add_test(NAME frontend.track_accuracy_shapes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/track_accuracy.sh $<TARGET_FILE:gpeio> ${CMAKE_SOURCE_DIR})
  set_tests_properties(frontend.track_accuracy_shapes PROPERTIES LABELS "gate;frontend_accuracy;cli" TIMEOUT 300)
  add_test(NAME frontend.eval_tracks_ideal
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/eval_tracks_ideal.sh $<TARGET_FILE:gpeio> ${CMAKE_SOURCE_DIR})
  set_tests_properties(frontend.eval_tracks_ideal PROPERTIES LABELS "frontend_accuracy;cli" TIMEOUT 300)
  add_test(NAME frontend.track_obs_diagnostics_writes_one_row_per_observation_of_tracks_txt
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/track_obs_diagnostics.sh $<TARGET_FILE:gpeio> ${CMAKE_SOURCE_DIR})
  set_tests_properties(frontend.track_obs_diagnostics_writes_one_row_per_observation_of_tracks_txt PROPERTIES LABELS "cli" TIMEOUT 300)
  # reports/report/imu_variant.sh (the IMU variants of reports/frontend/track_set.md, section 11).
  add_test(NAME frontend.imu_variant_keeps_the_camera_data_and_swaps_the_imu
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/imu_variant.sh $<TARGET_FILE:gpeio> ${CMAKE_SOURCE_DIR})
  set_tests_properties(frontend.imu_variant_keeps_the_camera_data_and_swaps_the_imu PROPERTIES LABELS "cli" TIMEOUT 120)
endif()
gpeio_add_test(test_frontend_frame_align SOURCES test_frame_align.cpp LIBS gpeio::frontend)
gpeio_add_test(test_frontend_settings SOURCES test_settings_table.cpp LIBS gpeio::frontend)
# reports/report/track_oracle.py's partial modes (the study of reports/frontend/track_set.md, section 6).
foreach(case
    exact_gross_replaces_only_the_observations_beyond_the_threshold
    exact_young_replaces_only_the_observations_younger_than_the_age
    exact_unchecked_replaces_the_observations_before_the_first_frame_after_the_start
    exact_doomed_replaces_the_tracks_the_front_end_dropped
    debias_subtracts_each_tracks_mean_error
    drop_selected_removes_instead_of_replacing
    exact_along_zeroes_the_along_motion_error_and_keeps_the_cross_motion_one
    debias_along_removes_each_tracks_mean_along_motion_error_only
    detrend_along_removes_each_tracks_straight_line_in_time_of_its_along_errors
    lead_along_moves_each_observation_forward_along_its_true_motion
    offset_moves_every_observation_of_a_track_by_one_vector_of_the_given_length
    process_adds_a_per_track_offset_correlated_part_and_white_noise_by_their_shares
    jitter_perturbs_every_observation_and_the_seed_repeats_it
    select_replaces_only_the_observations_meeting_every_condition
    select_by_patch_depth_step_replaces_the_observations_of_tracks_that_straddle_an_edge
    exact_along_with_select_zeroes_the_along_error_of_the_selected_observations_only
    time_shift_moves_each_exact_pixel_to_the_truth_at_the_shifted_time
    a_bad_select_or_time_shift_is_refused_by_name
    a_partial_mode_without_its_input_is_refused_by_name)
  add_test(NAME frontend.track_oracle.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_track_oracle.py PartialModes.test_${case})
endforeach()
# reports/report/along_error.py (the start study of reports/frontend/track_set.md, section 11).
foreach(case
    a_run_too_fast_along_the_path_is_ahead_and_its_cross_drift_is_not_along
    a_tilted_first_pose_turns_the_run_by_the_gauge_yaw_not_by_its_euler_yaw
    a_run_without_its_states_is_refused_naming_the_file)
  add_test(NAME frontend.along_error.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_along_error.py AlongError.test_${case})
endforeach()
# reports/report/variant_seeds.py (the sensitivity study of reports/frontend/track_set.md, section 9).
foreach(case
    pairs_each_seed_with_the_reference_seed_in_file_order
    a_variant_with_other_seeds_than_the_reference_is_refused_by_name)
  add_test(NAME frontend.variant_seeds.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_variant_seeds.py VariantSeeds.test_${case})
endforeach()
# reports/report/frame_checks.py (the frame-check study of reports/frontend/track_set.md).
foreach(case
    errors_along_and_cross_the_motion_and_the_kept_share
    birth_truth_without_its_binary_is_refused_by_name
    a_checks_file_without_its_columns_is_refused_naming_the_file)
  add_test(NAME frontend.frame_checks.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_frame_checks.py FrameChecks.test_${case})
endforeach()
# reports/report/track_kills.py and reid_stages.py (the study of reports/frontend/track_set.md, section 10).
foreach(case
    a_kill_within_half_a_pixel_is_false_and_named_by_its_test
    a_frame_mismatch_end_without_its_check_is_refused_naming_the_file
    reid_stages_averages_the_line_of_gpeio_track_per_scene
    reid_stages_refuses_a_log_without_the_line_by_name)
  add_test(NAME frontend.track_kills.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_track_kills.py TrackKills.test_${case})
endforeach()
# reports/report/obs_signal_auc.py (the signals of reports/frontend/track_set.md, section 17).
foreach(case
    a_signal_lower_on_the_edge_tracks_separates_them_completely
    a_diagnostics_file_without_its_columns_is_refused_naming_the_file)
  add_test(NAME frontend.obs_signal_auc.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_obs_signal_auc.py ObsSignalAuc.test_${case})
endforeach()
# reports/report/neighbour_depth_auc.py (the neighbour depth step of reports/frontend/track_set.md, section 18).
foreach(case
    the_two_depths_beside_an_edge_track_separate_it_completely
    a_file_without_the_patch_depth_column_is_refused_naming_it
    a_depth_that_is_not_positive_is_refused_naming_its_line)
  add_test(NAME frontend.neighbour_depth_auc.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_neighbour_depth_auc.py NeighbourDepthAuc.test_${case})
endforeach()
# reports/frontend/callgrind_table.py (the instruction tables of reports/frontend/tracker_cpu.md).
foreach(case
    names_drop_arguments_binary_lambdas_and_the_namespace
    a_file_that_is_not_a_callgrind_output_is_refused_naming_it)
  add_test(NAME frontend.callgrind_table.${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_callgrind_table.py CallgrindTable.test_${case})
endforeach()
