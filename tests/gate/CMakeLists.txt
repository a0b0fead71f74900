# CI correctness gates (label `gate`): a short simulated run of both twins checked against the
# thresholds in thresholds.json (accuracy, NEES ceiling, determinism), and the same gate with
# an injected regression (doubled pixel noise the estimator is not told about) that must trip.
# The front-end's track-error gate is frontend.track_accuracy_shapes (tests/frontend).
set(_py /usr/bin/python3)
set(_gate ${CMAKE_CURRENT_SOURCE_DIR}/run_gate.py)
set(_common --gpeio $<TARGET_FILE:gpeio> --scenes ${CMAKE_SOURCE_DIR}/scenes
            --thresholds ${CMAKE_CURRENT_SOURCE_DIR}/thresholds.json
            --shared-data-default ${GPEIO_DEFAULT_SHARED_DATA})
add_test(NAME gate.accuracy_consistency_determinism
         COMMAND ${_py} ${_gate} ${_common} --work ${CMAKE_CURRENT_BINARY_DIR}/work_gate)
add_test(NAME gate.injected_pixel_noise_trips
         COMMAND ${_py} ${_gate} ${_common} --work ${CMAKE_CURRENT_BINARY_DIR}/work_injected
                 --sim-set tracks.pixel_sigma=1.0 --expect-fail)
set_tests_properties(gate.accuracy_consistency_determinism gate.injected_pixel_noise_trips
                     PROPERTIES LABELS gate TIMEOUT 600)
# Fault gate (label `faults`, a few CPU minutes): every recording fault of the simulator on its
# own through both twins, against fault_thresholds.json; reports/faults/make_report.py runs the
# same script and writes reports/faults/fault_gate.md.
add_test(NAME gate.faults
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/run_fault_gate.py
                 --gpeio $<TARGET_FILE:gpeio> --scenes ${CMAKE_SOURCE_DIR}/scenes
                 --thresholds ${CMAKE_CURRENT_SOURCE_DIR}/fault_thresholds.json
                 --shared-data-default ${GPEIO_DEFAULT_SHARED_DATA}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/work_faults)
set_tests_properties(gate.faults PROPERTIES LABELS faults TIMEOUT 1800)
