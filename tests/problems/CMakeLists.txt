softdob_add_test(problems_kinematics_test SOURCES kinematics_test.cc DEPS softdob::problems)
softdob_add_test(problems_dynamics_test SOURCES dynamics_test.cc DEPS softdob::problems)
softdob_add_test(problems_simulator_test SOURCES simulator_test.cc DEPS softdob::problems)
softdob_add_test(problems_io_test SOURCES io_test.cc DEPS softdob::problems)
softdob_add_test(problems_inverse_map_test SOURCES inverse_map_test.cc DEPS softdob::problems)
softdob_add_test(problems_twin_test SOURCES twin_test.cc DEPS softdob::problems)
softdob_add_test(problems_mujoco_twin_test SOURCES mujoco_twin_test.cc DEPS softdob::problems)
# softdob_inspect end to end: keys, values from the model file, library and finite-difference agreement, bad input.
softdob_add_test(problems_inspect_cli_test SOURCES inspect_cli_test.cc DEPS softdob::problems nlohmann_json::nlohmann_json)
target_compile_definitions(problems_inspect_cli_test PRIVATE SOFTDOB_INSPECT_BIN="$<TARGET_FILE:softdob_inspect>")
add_dependencies(problems_inspect_cli_test softdob_inspect)
# Motion capture in: Motive / frames readers, round trips from known q, noise, gaps, calibration, bad input.
softdob_add_test(problems_mocap_import_test SOURCES mocap_import_test.cc DEPS softdob::problems)
# softdob_frames end to end: Motive export + rest recording + controller log -> log.csv, fit.csv, summary.json, plot; bad input exits 2.
softdob_add_test(problems_frames_cli_test SOURCES frames_cli_test.cc DEPS softdob::problems nlohmann_json::nlohmann_json)
target_compile_definitions(problems_frames_cli_test PRIVATE SOFTDOB_FRAMES_BIN="$<TARGET_FILE:softdob_frames>")
add_dependencies(problems_frames_cli_test softdob_frames)
# The held-out protocol follows its seeds; evaluation postures are not training ones; no truth in the estimators' columns.
softdob_add_test(problems_mujoco_protocol_test SOURCES mujoco_protocol_test.cc DEPS softdob::problems)
