# Tests of the sample (runtime/src/sample): the platform-independent uniform draw, random
# sequential insertion (checked by brute force against overlaps and the region, and statistically
# against the uniform diameter law) and CSV particle files (shear8k, exact round trip, every error).
add_executable(gouge-sample-tests test_random.cpp test_insertion.cpp test_particle_file.cpp)
target_link_libraries(gouge-sample-tests PRIVATE GTest::gtest_main gouge::sample)
target_compile_definitions(gouge-sample-tests PRIVATE
  GOUGE_SHEAR8K_CSV="${PROJECT_SOURCE_DIR}/bench/data/shear8k.csv")
target_include_directories(gouge-sample-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
gouge_warnings(gouge-sample-tests)

# Labels "unit" (so the sanitizer run takes them) and "sample". They are set on the directory:
# CMake 3.25's gtest_discover_tests splits `PROPERTIES LABELS "unit;sample"` into LABELS unit
# plus a stray argument "sample", so ctest -L sample would find nothing.
set_property(DIRECTORY PROPERTY LABELS unit sample)
include(GoogleTest)
gtest_discover_tests(gouge-sample-tests DISCOVERY_TIMEOUT 60)
