# gouge_sample: the initial packing of a run. Random non-overlapping insertion of spheres in the
# shear cell's periodic box, and the CSV particle files a packing is read from or written to. Plain
# data (Eigen vectors and strings): no kernel, no configuration; the caller converts.
add_library(gouge_sample STATIC
  insertion.cpp
  particle_file.cpp
  random.cpp
)
add_library(gouge::sample ALIAS gouge_sample)
target_include_directories(gouge_sample PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(gouge_sample PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
# The same seed must give the same bits on every machine: no fused multiply-adds, whatever -march.
target_compile_options(gouge_sample PRIVATE -ffp-contract=off)
gouge_warnings(gouge_sample)
