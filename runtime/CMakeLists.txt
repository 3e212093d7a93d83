# The gouge command. (The shear cell, config and HDF5 output will live here.)
add_executable(gouge src/main.cpp src/demo.cpp src/info.cpp)
target_compile_definitions(gouge PRIVATE GOUGE_VERSION="${PROJECT_VERSION}")
target_link_libraries(gouge PRIVATE gouge::kernel gouge_config CLI11::CLI11 fmt::fmt)
gouge_warnings(gouge)
install(TARGETS gouge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---------------------------------------------------------------------------
# gouge_output: the run file (HDF5 series, snapshots, events), its XDMF
# sidecar, checkpoints and atomic file replacement (DESIGN §4). It takes plain
# arrays and knows nothing of the kernel, so the analysis tools can link it
# too. HDF5 stays private: the public headers do not include hdf5.h.
add_library(gouge_output STATIC
  src/output/analysis_file.cpp
  src/output/atomic_replace.cpp
  src/output/checkpoint.cpp
  src/output/hdf5_support.cpp
  src/output/output_error.cpp
  src/output/run_file.cpp
  src/output/xdmf.cpp
)
add_library(gouge::output ALIAS gouge_output)
target_include_directories(gouge_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gouge_output PRIVATE HDF5::HDF5)
gouge_warnings(gouge_output)
# ---------------------------------------------------------------------------

# The configuration layer: schema, presets, TOML loading, --set overrides, validation, rendering.
find_package(tomlplusplus REQUIRED)
add_library(gouge_config STATIC
  src/config/units.cpp
  src/config/schema.cpp
  src/config/config.cpp
  src/config/validate.cpp
  src/config/command.cpp
)
add_library(gouge::config ALIAS gouge_config)
target_include_directories(gouge_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gouge_config PUBLIC fmt::fmt PRIVATE tomlplusplus::tomlplusplus)
gouge_warnings(gouge_config)

# The sample: random non-overlapping insertion and CSV particle files (src/sample).
add_subdirectory(src/sample)

# The shear-cell driver of `gouge run` (src/run): sample, plates, servo, phases, series, snapshots,
# checkpoints, blow-up detection, progress and summary. A library so the tests can drive it.
add_library(gouge_run STATIC
  src/run/command.cpp
  src/run/driver.cpp
  src/run/fragmentation.cpp
  src/run/health.cpp
  src/run/interrupt.cpp
  src/run/kernel_checkpoint.cpp
  src/run/progress.cpp
  src/run/run_state.cpp
  src/run/sample_setup.cpp
  src/run/series.cpp
  src/run/servo.cpp
  src/run/shear_cell.cpp
  src/run/snapshot.cpp
  src/run/snapshot_stress.cpp
  src/run/summary.cpp
)
add_library(gouge::run ALIAS gouge_run)
target_include_directories(gouge_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gouge_run PUBLIC gouge::kernel gouge::breakage gouge::config gouge::output
                                       gouge::sample fmt::fmt)
gouge_warnings(gouge_run)
target_link_libraries(gouge PRIVATE gouge_run gouge_analysis gouge_jobs)
