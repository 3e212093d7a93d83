# Tests of the shear-cell driver (runtime/src/run).
#   gouge-run-tests: in-process pieces (checkpoint round trip of the kernel
#     state, series and summary arithmetic), label "unit" (the sanitizer run takes them).
#   gouge-run-integration: the `gouge run` command as a user runs it, in child
#     processes: kill -9 and resume, SIGTERM, bad input, blow-up, the physics
#     of a sheared layer and its energy balance. Label "run"; too slow for the
#     sanitizer build.
add_executable(gouge-run-tests test_kernel_checkpoint.cpp test_summary.cpp)
target_link_libraries(gouge-run-tests PRIVATE GTest::gtest_main gouge_run gouge_bench_cases)
target_include_directories(gouge-run-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
gouge_warnings(gouge-run-tests)

add_executable(gouge-run-integration test_resume.cpp test_errors.cpp test_physics.cpp
  test_breakage_run.cpp test_breakage_physics.cpp test_observers.cpp test_phase_changes.cpp)
target_link_libraries(gouge-run-integration PRIVATE GTest::gtest_main gouge_run)
target_include_directories(gouge-run-integration PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(gouge-run-integration PRIVATE
  GOUGE_EXECUTABLE="$<TARGET_FILE:gouge>"
  GOUGE_SHEAR8K_CSV="${PROJECT_SOURCE_DIR}/bench/data/shear8k.csv")
add_dependencies(gouge-run-integration gouge)
gouge_warnings(gouge-run-integration)

include(GoogleTest)
gtest_discover_tests(gouge-run-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
# COST: ctest -j starts the costliest tests first; two of these take minutes (the sheared layer's
# physics and breakage against q_crit = inf), and started last they were the suite's tail.
gtest_discover_tests(gouge-run-integration DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS run TIMEOUT 900 COST 1000)
