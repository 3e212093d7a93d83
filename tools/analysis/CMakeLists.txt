# gouge_analysis: `gouge analyze` (README.md): slip events, breakage-slip types, size and
# contact-force distributions of a run, read from its HDF5 through gouge::output.
add_library(gouge_analysis STATIC
  src/breakage_slip.cpp
  src/command.cpp
  src/distributions.cpp
  src/power_law.cpp
  src/run_analysis.cpp
  src/run_input.cpp
  src/slip_events.cpp
)
add_library(gouge::analysis ALIAS gouge_analysis)
target_include_directories(gouge_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gouge_analysis PUBLIC gouge::output gouge::config
                                      PRIVATE CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(gouge_analysis PRIVATE
  GOUGE_SOURCE_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_analysis.py"
  GOUGE_INSTALLED_PLOT_SCRIPT="${CMAKE_INSTALL_FULL_DATADIR}/gouge/plot_analysis.py")
gouge_warnings(gouge_analysis)
install(FILES ${PROJECT_SOURCE_DIR}/tools/plot_analysis.py ${PROJECT_SOURCE_DIR}/tools/plot_common.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/gouge
        OPTIONAL)
