# gouge_jobs: `gouge sweep` (README.md): sweep files, the manifest, the local and Slurm
# backends and the aggregate table. Runs are `gouge run` processes; nothing here links the
# kernel.
add_library(gouge_jobs STATIC
  src/aggregate.cpp
  src/command.cpp
  src/local_backend.cpp
  src/manifest.cpp
  src/slurm_backend.cpp
  src/sweep.cpp
)
add_library(gouge::jobs ALIAS gouge_jobs)
target_include_directories(gouge_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gouge_jobs PUBLIC gouge::config
                                 PRIVATE gouge::output CLI11::CLI11 fmt::fmt
                                         nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_compile_definitions(gouge_jobs PRIVATE
  GOUGE_SOURCE_SWEEP_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_sweep.py"
  GOUGE_INSTALLED_SWEEP_SCRIPT="${CMAKE_INSTALL_FULL_DATADIR}/gouge/plot_sweep.py")
gouge_warnings(gouge_jobs)
install(FILES ${PROJECT_SOURCE_DIR}/tools/plot_sweep.py DESTINATION ${CMAKE_INSTALL_DATADIR}/gouge
        OPTIONAL)
