softdob_add_test(estimation_observer_test SOURCES observer_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_allocation_test SOURCES allocation_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_cartesian_force_test SOURCES cartesian_force_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_theorem2_test SOURCES theorem2_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_cli_test SOURCES estimate_cli_test.cc DEPS softdob::estimation nlohmann_json::nlohmann_json)
target_compile_definitions(estimation_cli_test PRIVATE SOFTDOB_ESTIMATE_BIN="$<TARGET_FILE:softdob_estimate>")
add_dependencies(estimation_cli_test softdob_estimate)
softdob_add_test(estimation_learned_observer_test SOURCES learned_observer_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_tuning_test SOURCES tuning_test.cc DEPS softdob::estimation_tuning)
softdob_add_test(estimation_robustness_test SOURCES robustness_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_tune_cli_test SOURCES tune_cli_test.cc DEPS softdob::estimation softdob::estimation_tuning nlohmann_json::nlohmann_json)
target_compile_definitions(estimation_tune_cli_test PRIVATE SOFTDOB_TUNE_BIN="$<TARGET_FILE:softdob_tune>"
  SOFTDOB_ESTIMATE_BIN="$<TARGET_FILE:softdob_estimate>" SOFTDOB_SIMULATE_BIN="$<TARGET_FILE:softdob_simulate>")
add_dependencies(estimation_tune_cli_test softdob_tune softdob_estimate softdob_simulate)
# Issue 8: contact detection, the estimate's covariance, localisation.
softdob_add_test(estimation_detection_test SOURCES detection_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_change_test_test SOURCES change_test_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_sensitivity_test SOURCES sensitivity_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_localisation_test SOURCES localisation_test.cc DEPS softdob::estimation)
# Contact inference (grid posterior, credible sets, model-error calibration) and the contact load
# (the observer inverted, plateau against baseline, its noise covariance).
softdob_add_test(estimation_contact_inference_test SOURCES contact_inference_test.cc DEPS softdob::estimation)
softdob_add_test(estimation_contact_load_test SOURCES contact_load_test.cc DEPS softdob::estimation)
# Issue 16: the evaluation protocol (CLI events against ground truth).
softdob_add_test(estimation_evaluation_test SOURCES evaluation_test.cc DEPS softdob::estimation)
# Golden outputs of softdob_estimate (tests/data/estimate_golden; first from the pre-refactor
# binary of d37f858, regenerated for issue 18's calibration fields): 8 configurations, every
# field within 1e-12 relative.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME estimation_estimate_golden_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/estimate_golden_test.py
                   $<TARGET_FILE:softdob_estimate> ${PROJECT_SOURCE_DIR}/tests/data/estimate_golden
                   --work=${CMAKE_CURRENT_BINARY_DIR}/estimate_golden)
  set_tests_properties(estimation_estimate_golden_test PROPERTIES TIMEOUT 300)
endif()
# softdob_estimate's flags by their behaviour (--observer=learned with a softdob_learn_psi
# GP on a twin log, --gains + --gp, --hold, --pinv, --localise).
softdob_add_test(estimation_estimate_flags_test SOURCES estimate_flags_test.cc
                 DEPS softdob::estimation nlohmann_json::nlohmann_json)
target_compile_definitions(estimation_estimate_flags_test PRIVATE
  SOFTDOB_ESTIMATE_BIN="$<TARGET_FILE:softdob_estimate>"
  SOFTDOB_LEARN_PSI_BIN="$<TARGET_FILE:softdob_learn_psi>" SOFTDOB_TWIN_BIN="$<TARGET_FILE:softdob_twin>")
add_dependencies(estimation_estimate_flags_test softdob_estimate softdob_learn_psi softdob_twin)
# softdob_learn_psi end to end: outputs, the GP at its samples, exit codes 2, 3 (fit failed), 4.
softdob_add_test(estimation_learn_psi_cli_test SOURCES learn_psi_cli_test.cc
                 DEPS softdob::estimation nlohmann_json::nlohmann_json)
target_compile_definitions(estimation_learn_psi_cli_test PRIVATE
  SOFTDOB_LEARN_PSI_BIN="$<TARGET_FILE:softdob_learn_psi>" SOFTDOB_TWIN_BIN="$<TARGET_FILE:softdob_twin>")
add_dependencies(estimation_learn_psi_cli_test softdob_learn_psi softdob_twin)
softdob_add_test(estimation_estimator_test SOURCES estimator_test.cc DEPS softdob::estimation)
# Issue 18: the covariance's motion term (NEES in motion on model (1)), the momentum observer in the Estimator.
softdob_add_test(estimation_motion_covariance_test SOURCES motion_covariance_test.cc DEPS softdob::estimation)
# softdob_twin end to end: columns, numbers, seeds (reproducible, each changes only its part), bad flags;
# its Motive export and controller log through softdob_frames give back its log.
softdob_add_test(estimation_twin_cli_test SOURCES twin_cli_test.cc
                 DEPS softdob::estimation nlohmann_json::nlohmann_json)
target_compile_definitions(estimation_twin_cli_test PRIVATE SOFTDOB_TWIN_BIN="$<TARGET_FILE:softdob_twin>"
                           SOFTDOB_FRAMES_BIN="$<TARGET_FILE:softdob_frames>")
add_dependencies(estimation_twin_cli_test softdob_twin softdob_frames)
softdob_add_test(estimation_input_errors_test SOURCES input_errors_test.cc DEPS softdob::estimation_tuning)
softdob_add_test(estimation_momentum_observer_test SOURCES momentum_observer_test.cc DEPS softdob::estimation)
# Issue 22: defaults from the data on a torque arm (the soft MuJoCo arm) and a pressure arm
# (softdob_twin), the calibration's hold warning, repeatable --point, the per-contact table.
softdob_add_test(estimation_first_day_test SOURCES first_day_test.cc
                 DEPS softdob::estimation nlohmann_json::nlohmann_json)
target_compile_definitions(estimation_first_day_test PRIVATE
  SOFTDOB_ESTIMATE_BIN="$<TARGET_FILE:softdob_estimate>"
  SOFTDOB_LEARN_PSI_BIN="$<TARGET_FILE:softdob_learn_psi>" SOFTDOB_TWIN_BIN="$<TARGET_FILE:softdob_twin>")
add_dependencies(estimation_first_day_test softdob_estimate softdob_learn_psi softdob_twin)
# Issue 22: report.html renders in headless Chromium (fails, naming the tool, without
# chromium or gnuplot: scripts/install_deps.sh installs both).
add_test(NAME estimation_report_render_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_render_test.sh $<TARGET_FILE:softdob_estimate>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_render)
set_tests_properties(estimation_report_render_test PROPERTIES TIMEOUT 120)
