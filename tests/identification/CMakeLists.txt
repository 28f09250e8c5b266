softdob_add_test(identification_test SOURCES identification_test.cc DEPS softdob::identification yaml-cpp)
softdob_add_test(identification_cli_test SOURCES identify_cli_test.cc
  DEPS softdob::identification nlohmann_json::nlohmann_json)
target_compile_definitions(identification_cli_test PRIVATE
  SOFTDOB_IDENTIFY_BIN="$<TARGET_FILE:softdob_identify>")
add_dependencies(identification_cli_test softdob_identify)
softdob_add_test(identification_robust_loss_test SOURCES robust_loss_test.cc DEPS softdob::identification)
softdob_add_test(identification_nonfinite_test SOURCES nonfinite_test.cc DEPS softdob::identification)
softdob_add_test(identification_standard_errors_test SOURCES standard_errors_test.cc
  DEPS softdob::identification)
softdob_add_test(identification_sdirk_test SOURCES sdirk_test.cc DEPS softdob::identification)
