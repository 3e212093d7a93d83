# gouge::breakage — the fragmentation pass on the kernel's state (DESIGN §5).
# Particle stress and octahedral shear stress (paper Eq. 2–3), potential energy, the Weibull
# strength law (Eq. 1), Apollonian fragments, the overlap relaxation and the pass joining them.

add_library(gouge_breakage STATIC
  src/fragments.cpp
  src/octahedral_shear.cpp
  src/particle_stress.cpp
  src/pass.cpp
  src/potential_energy.cpp
  src/relaxation.cpp
  src/weibull.cpp
)
add_library(gouge::breakage ALIAS gouge_breakage)
set_target_properties(gouge_breakage PROPERTIES EXPORT_NAME breakage OUTPUT_NAME gouge_breakage)
target_include_directories(gouge_breakage PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(gouge_breakage PUBLIC cxx_std_20)
target_link_libraries(gouge_breakage PUBLIC gouge::kernel Eigen3::Eigen PRIVATE TBB::tbb)
gouge_warnings(gouge_breakage)
# As in the kernel: no FMA contraction, so the energies written with the
# kernel's expressions give the kernel's bits even under GOUGE_NATIVE.
target_compile_options(gouge_breakage PRIVATE -ffp-contract=off)
