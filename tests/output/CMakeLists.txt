# Tests of the HDF5 output layer (runtime/src/output): run file, XDMF sidecar,
# checkpoints, atomic replacement and the errors for files that are not ours.
# They write to the system's temporary directory. The h5py and XML checks use
# a Python found at run time and skip themselves without one.
add_executable(gouge-output-tests
  test_atomic_replace.cpp
  test_checkpoint.cpp
  test_errors.cpp
  test_h5py.cpp
  test_series.cpp
  test_snapshots.cpp
  test_xdmf.cpp
)
# HDF5 directly too: the tests build foreign files and inspect what was
# written without going through the library under test.
target_link_libraries(gouge-output-tests PRIVATE GTest::gtest_main gouge_output HDF5::HDF5)
gouge_warnings(gouge-output-tests)
include(GoogleTest)
# Labels "unit" and "output". gtest_discover_tests (CMake 3.25) splits a
# PROPERTIES value "unit;output" into two arguments and keeps only "unit", so
# "output" comes from this directory's LABELS, which CTest adds to every test
# here.
gtest_discover_tests(gouge-output-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
set_property(DIRECTORY PROPERTY LABELS output)

# Timings of the output layer, run by hand (not a test).
add_executable(gouge-output-speed output_speed.cpp)
target_link_libraries(gouge-output-speed PRIVATE gouge_output)
gouge_warnings(gouge-output-speed)
