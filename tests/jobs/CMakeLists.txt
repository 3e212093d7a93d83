# Tests of gouge_jobs (jobs/): `gouge sweep`.
#   gouge-jobs-tests: sweep files read from a temporary directory (the product of the axes, its
#     order, names and values, the default q_crit axis, the base file and inline base, the
#     refusals naming the key), the local backend's sizing, the manifest's round trip and the
#     status table. Label "unit".
#   gouge-sweep-tests: `gouge sweep` as a user runs it, in child processes, on a tiny sweep of
#     300-grain runs (about 10 s each on 2 cores): a finished sweep's manifest, table and status;
#     a sweep killed with SIGTERM and run again (done runs untouched, the interrupted one bitwise
#     identical to an uninterrupted run); a failing run retried once while the others finish; bad
#     sweeps refused with exit code 2 before any run starts. Label "integration". Registered as
#     one test, not per case: gtest_discover_tests would start the executable once per case, and
#     each start would repeat the shared sweep.
add_executable(gouge-jobs-tests test_sweep_file.cpp)
target_link_libraries(gouge-jobs-tests PRIVATE GTest::gtest_main gouge_jobs)
target_include_directories(gouge-jobs-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
gouge_warnings(gouge-jobs-tests)

include(GoogleTest)
gtest_discover_tests(gouge-jobs-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

add_executable(gouge-sweep-tests test_sweep_command.cpp)
target_link_libraries(gouge-sweep-tests PRIVATE GTest::gtest_main gouge::output
                                                nlohmann_json::nlohmann_json)
target_include_directories(gouge-sweep-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
target_compile_definitions(gouge-sweep-tests PRIVATE GOUGE_EXECUTABLE="$<TARGET_FILE:gouge>")
add_dependencies(gouge-sweep-tests gouge)
gouge_warnings(gouge-sweep-tests)
add_test(NAME gouge-sweep-tests COMMAND gouge-sweep-tests)
set_tests_properties(gouge-sweep-tests PROPERTIES LABELS integration TIMEOUT 900 COST 500)
