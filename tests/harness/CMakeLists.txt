# Verification-harness tests: gpeio montecarlo / merge / report and `simulate --set`
# (test_montecarlo.py, run with /usr/bin/python3 which has matplotlib). The back-end step
# uses fake_run.py except in harness.e2e (real `gpeio run`; exit 77 = skipped when absent).
set(_py /usr/bin/python3)
set(_t ${CMAKE_CURRENT_SOURCE_DIR}/test_montecarlo.py)
foreach(case
    Expansion.test_shards_partition_the_run_list
    Expansion.test_bad_study_names_the_key
    Expansion.test_per_scene_duration
    Reeval.test_reeval_repeats_only_the_eval_step
    ShardMerge.test_resume_then_two_shards_merged_equal_unsharded
    Sharding.test_three_shards_one_after_another_merged_equal_unsharded
    Sharding.test_slurm_example_matches_the_cli
    Resume.test_sigint_then_resume
    Interrupts.test_sigkill_then_resume_gives_identical_metrics
    Interrupts.test_damaged_row_is_redone
    Interrupts.test_sigint_stops_a_study_within_two_seconds
    DiskFull.test_results_append_on_a_full_disk_stops_then_resumes
    DiskFull.test_run_folder_output_on_a_full_disk_stops_then_resumes
    DiskFull.test_step_exiting_74_stops_then_resumes
    Provenance.test_study_manifest_records_source_version_and_settings
    Provenance.test_study_manifest_records_the_tree_the_study_file_and_each_runs_settings
    Failures.test_failing_diverging_timeout_recorded
    Failures.test_every_run_failed_is_not_success
    SceneSet.test_simulate_set_and_imu_noise_scale
    Report.test_study_and_run_reports
    Report.test_report_names_paths_relative_to_the_study_folder
    Report.test_report_manifest_holds_no_absolute_path
    InProcess.test_in_process_run_equals_the_text_dataset_run
    InProcess.test_in_process_sigint_stops_within_two_seconds_then_resumes
    InProcess.test_in_process_timeout_is_recorded
    InProcess.test_in_process_refuses_another_run_executable
    E2E.test_real_run)
  string(REGEX REPLACE "^([A-Za-z]+)\\.test_" "\\1." _name ${case})
  string(TOLOWER "harness.${_name}" _name)
  add_test(NAME ${_name} COMMAND ${_py} ${_t} $<TARGET_FILE:gpeio> ${case})
  set_tests_properties(${_name} PROPERTIES LABELS "harness" TIMEOUT 180 SKIP_RETURN_CODE 77)
endforeach()
# gpeio table1 on simulated sequences named as Table-I sequences (real `gpeio run`s).
foreach(case
    Runs.test_simulated_sequences_give_rows_and_the_others_are_not_found
    Runs.test_sigint_stops_the_runs_and_writes_no_table
    Refusals.test_a_missing_data_folder_is_a_clear_error
    Refusals.test_no_sequence_found_names_the_files_and_writes_nothing
    Refusals.test_a_foreign_output_folder_is_refused
    Refusals.test_bad_published_figures_name_the_line
    Refusals.test_an_unknown_sequence_or_twin_is_refused_by_name)
  string(REGEX REPLACE "^([A-Za-z0-9]+)\\.test_" "\\1." _name ${case})
  string(TOLOWER "table1.${_name}" _name)
  add_test(NAME ${_name} COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/test_table1.py $<TARGET_FILE:gpeio> ${case})
  set_tests_properties(${_name} PROPERTIES LABELS "harness;cli" TIMEOUT 300)
endforeach()
foreach(cmd montecarlo merge report table1)
  add_test(NAME harness.help.${cmd} COMMAND $<TARGET_FILE:gpeio> ${cmd} --help)
  set_tests_properties(harness.help.${cmd} PROPERTIES LABELS "harness;cli")
endforeach()
# The analysis scripts of reports/report parse their arguments and import what they need.
foreach(script bias_error gauge_decomp gyro_drift mc_consistency table1_compare tilt_nees
    timing_table twist_psd wnoa_interp_error nees_blocks gt_interp_error gauge_share nees_axes
    variant_score obs_weighting gross_reach)
  add_test(NAME reports.help.${script}
           COMMAND ${_py} ${CMAKE_SOURCE_DIR}/reports/report/${script}.py --help)
  set_tests_properties(reports.help.${script} PROPERTIES LABELS "harness;cli")
endforeach()
# The harness library in C++: study expansion, the run cap, shards, merge, damaged rows, the
# job pool.
if(TARGET gpeio::harness)
  gpeio_add_test(test_harness SOURCES test_study_plan.cpp test_merge.cpp test_table1.cpp
                 test_job_pool.cpp
                 LIBS gpeio::harness LABELS "harness")
endif()
# Simulated datasets read in memory (needs the simulator).
if(TARGET gpeio::harness AND TARGET gpeio::simulator)
  gpeio_add_test(test_simulated_dataset SOURCES test_simulated_dataset.cpp
                 LIBS gpeio::harness gpeio::simulator LABELS "harness;simulator")
endif()
