# `gouge sweep --backend slurm` against a real single-node Slurm on localhost, installed (where
# missing) and started by start_slurm.sh inside the test's own set-up and stopped by
# stop_slurm.sh; its results are compared bitwise with the local backend's. Where Slurm cannot
# be started (not root, no packages, GOUGE_SLURM_FORCE_SKIP=1) the tests are skipped with the
# reason, and SKIP_REGULAR_EXPRESSION makes ctest report them as skipped, not passed. It
# matches a line the test prints only then (not gtest's "[  SKIPPED ]": ctest takes a match
# for a skip whatever the exit code, and a GTEST_SKIP added elsewhere would hide failures).
# Labels "integration" and "slurm". One registered test: gtest_discover_tests would start the
# executable once per case, and each start would start Slurm and repeat the sweeps.
add_executable(gouge-slurm-tests test_slurm_sweep.cpp)
target_link_libraries(gouge-slurm-tests PRIVATE GTest::gtest_main gouge::output
                                                nlohmann_json::nlohmann_json)
target_include_directories(gouge-slurm-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(gouge-slurm-tests PRIVATE
  GOUGE_EXECUTABLE="$<TARGET_FILE:gouge>"
  GOUGE_START_SLURM_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/start_slurm.sh"
  GOUGE_STOP_SLURM_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/stop_slurm.sh")
add_dependencies(gouge-slurm-tests gouge)
gouge_warnings(gouge-slurm-tests)
add_test(NAME gouge-slurm-tests COMMAND gouge-slurm-tests)
set_tests_properties(gouge-slurm-tests PROPERTIES
  LABELS "integration;slurm"
  TIMEOUT 1500
  COST 500
  SKIP_REGULAR_EXPRESSION "gouge-slurm-tests: every test skipped: ")
