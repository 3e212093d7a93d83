# Tests of the configuration layer (runtime/src/config): units, presets, TOML loading, --set
# overrides, validation rules, rendering and its round trip, and runtime/paper.toml.
add_executable(gouge-config-tests test_units.cpp test_load.cpp test_validate.cpp)
target_link_libraries(gouge-config-tests PRIVATE GTest::gtest_main gouge::config)
target_compile_definitions(gouge-config-tests PRIVATE
  GOUGE_PAPER_TOML="${PROJECT_SOURCE_DIR}/runtime/paper.toml"
  GOUGE_SHEAR8K_CSV="${PROJECT_SOURCE_DIR}/bench/data/shear8k.csv")
target_include_directories(gouge-config-tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
gouge_warnings(gouge-config-tests)

# Labels "unit" (so the sanitizer run takes them) and "config". They are set on the directory:
# CMake 3.25's gtest_discover_tests splits `PROPERTIES LABELS "unit;config"` into LABELS unit
# plus a stray argument "config", so ctest -L config would find nothing.
set_property(DIRECTORY PROPERTY LABELS unit config)
include(GoogleTest)
gtest_discover_tests(gouge-config-tests DISCOVERY_TIMEOUT 60)
