# Tests of gouge_analysis (tools/analysis/): slip events, microslips and
# recurrence on hand-built friction series (a noisy sawtooth with known teeth,
# merge and threshold boundaries), the breakage–slip types on hand-made
# events at the edges of their windows, and the power-law fit of the size
# distribution against closed-form least squares and Pareto samples.
add_executable(gouge-analysis-tests
  test_slip_events.cpp
  test_breakage_slip.cpp
  test_power_law.cpp
)
target_link_libraries(gouge-analysis-tests PRIVATE GTest::gtest_main gouge_analysis)
gouge_warnings(gouge-analysis-tests)

include(GoogleTest)
gtest_discover_tests(gouge-analysis-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# `gouge analyze` run as a user runs it, in child processes (the pattern of tests/run): one
# short real run with breakage (about 35 s on 2 cores), made once for the whole executable and
# analysed again with plots, other thresholds and bad windows; its files checked against the
# README's layout, against run.h5 (read with gouge::output and the HDF5 C API) and against a
# friction fall recomputed from the series; and the refusals of bad input (exit 2). Label
# "integration". Registered as one test, not per case: gtest_discover_tests would start the
# executable once per case, and each start would repeat the run.
add_executable(gouge-analyze-tests test_analyze_command.cpp)
target_link_libraries(gouge-analyze-tests PRIVATE GTest::gtest_main gouge::output HDF5::HDF5
                                                  nlohmann_json::nlohmann_json)
target_include_directories(gouge-analyze-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(gouge-analyze-tests PRIVATE GOUGE_EXECUTABLE="$<TARGET_FILE:gouge>")
add_dependencies(gouge-analyze-tests gouge)
gouge_warnings(gouge-analyze-tests)
add_test(NAME gouge-analyze-tests COMMAND gouge-analyze-tests)
set_tests_properties(gouge-analyze-tests PROPERTIES LABELS integration TIMEOUT 900 COST 500)
