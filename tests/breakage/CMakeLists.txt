# Tests of gouge::breakage (breakage/): each particle's stress tensor, its
# octahedral shear stress and its potential energy, against theory (Hertz
# forces on known geometry, tensor rotation, the tensor invariants, the
# kernel's total elastic energy) and against themselves at other thread counts;
# the Weibull law (Kolmogorov–Smirnov), the Apollonian fragments (closed form)
# the relaxation's energy descent (closed-form Hertz minimum) and the
# invariants of the pass on a layer at 10 MPa.
add_executable(gouge-breakage-tests
  test_octahedral_shear.cpp
  test_particle_stress.cpp
  test_stress_symmetries.cpp
  test_potential_energy.cpp
  test_breakage_threads.cpp
  test_weibull.cpp
  test_fragments.cpp
  test_pass.cpp
  test_relaxation.cpp
)
target_link_libraries(gouge-breakage-tests PRIVATE GTest::gtest_main gouge::breakage gouge_bench_cases)
# physics.hpp (reference formulas) and sheared_packing.hpp are shared with the kernel's tests.
target_include_directories(gouge-breakage-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
gouge_warnings(gouge-breakage-tests)

# Labels "unit" (so the sanitizer run takes them) and "breakage". They are set on the directory:
# CMake 3.25's gtest_discover_tests splits `PROPERTIES LABELS "unit;breakage"` into LABELS unit
# plus a stray argument "breakage", so ctest -L breakage would find nothing.
set_property(DIRECTORY PROPERTY LABELS unit breakage)
include(GoogleTest)
gtest_discover_tests(gouge-breakage-tests DISCOVERY_TIMEOUT 60)
