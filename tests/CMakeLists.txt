# GoogleTest physics suite of the kernel: every test checks the kernel against
# theory (Hertz, an independently integrated ODE, impulse balances) or against
# an independent reference (the scalar kernel for SIMD, one thread for two).

add_executable(gouge-unit-tests
  unit/test_hertz_normal.cpp
  unit/test_restitution.cpp
  unit/test_wall_normal.cpp
  unit/test_wall_oblique.cpp
  unit/test_grazing_energy.cpp
  unit/test_conservation.cpp
  unit/test_periodic_history.cpp
  unit/test_simd_scalar.cpp
  unit/test_threads.cpp
  unit/test_pair_sums.cpp
  unit/test_wall_candidates.cpp
  unit/test_state.cpp
  unit/test_energy_budget.cpp
  unit/test_remove.cpp
  unit/test_history_ids.cpp
  unit/test_step_ahead.cpp
  unit/test_thread_balance.cpp
  unit/test_neighbour_list.cpp
)
# The shear8k reference run takes ~15 s; it is an integration test, left out of
# the sanitizer run (which takes the label "unit").
add_executable(gouge-integration-tests unit/test_shear8k_reference.cpp)
target_link_libraries(gouge-integration-tests PRIVATE GTest::gtest_main gouge::kernel gouge_bench_cases)
gouge_warnings(gouge-integration-tests)
target_link_libraries(gouge-unit-tests PRIVATE GTest::gtest_main gouge::kernel gouge_bench_cases)
# kernel/src for the thread balancer, a unit of its own (test_thread_balance.cpp).
target_include_directories(gouge-unit-tests PRIVATE unit ${PROJECT_SOURCE_DIR}/kernel/src)
gouge_warnings(gouge-unit-tests)

include(GoogleTest)
gtest_discover_tests(gouge-unit-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
gtest_discover_tests(gouge-integration-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
add_subdirectory(output)
add_subdirectory(config)
add_subdirectory(sample)
add_subdirectory(breakage)
add_subdirectory(run)
add_subdirectory(analysis)
add_subdirectory(jobs)
add_subdirectory(slurm)

# The programs behind the tests labelled "unit": what the sanitizer run builds
# (`cmake --build <dir> --target gouge-unit-test-programs`), leaving out the
# `gouge` command and the integration tests it never runs.
add_custom_target(gouge-unit-test-programs)
add_dependencies(gouge-unit-test-programs gouge-unit-tests gouge-output-tests gouge-config-tests
  gouge-sample-tests gouge-breakage-tests gouge-run-tests gouge-analysis-tests gouge-jobs-tests)
