# The embeddable DEM kernel: gouge::kernel. No I/O, no configuration, no global state.

add_library(gouge_kernel STATIC
  src/coefficients.cpp
  src/gather.cpp
  src/gather_avx512.cpp
  src/integrate.cpp
  src/material.cpp
  src/neighbour.cpp
  src/observables.cpp
  src/pair_pass_scalar.cpp
  src/pair_pass_sse4_2.cpp
  src/pair_pass_avx2.cpp
  src/pair_pass_avx512.cpp
  src/pairs.cpp
  src/particles.cpp
  src/simd.cpp
  src/simulation.cpp
  src/slices.cpp
  src/thread_balance.cpp
  src/state.cpp
  src/wall_candidates.cpp
  src/wall_contacts.cpp
)
add_library(gouge::kernel ALIAS gouge_kernel)
set_target_properties(gouge_kernel PROPERTIES EXPORT_NAME kernel OUTPUT_NAME gouge_kernel POSITION_INDEPENDENT_CODE ON)
target_include_directories(gouge_kernel PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(gouge_kernel PUBLIC cxx_std_20)
# xsimd is used inside the kernel only; consumers never see it.
target_link_libraries(gouge_kernel PUBLIC Eigen3::Eigen TBB::tbb PRIVATE $<BUILD_INTERFACE:xsimd>)
gouge_warnings(gouge_kernel)
# Value-preserving flags that let sqrt and comparisons vectorise (DESIGN §8):
# no errno from sqrt, no trapping floating-point exceptions. No FMA
# contraction anywhere: then every SIMD kernel computes what the scalar
# reference computes, lane for lane (measured: contraction gained nothing here).
target_compile_options(gouge_kernel PRIVATE -fno-math-errno -fno-trapping-math -ffp-contract=off)

# One translation unit per instruction set; the best one is chosen at start-up.
if(NOT GOUGE_NATIVE)
  set_source_files_properties(src/pair_pass_sse4_2.cpp PROPERTIES COMPILE_OPTIONS "-msse4.2")
  set_source_files_properties(src/pair_pass_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(src/pair_pass_avx512.cpp src/gather_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512cd;-mavx512bw;-mavx512vl;-mfma")
endif()
# GCC 12 warns inside its own avx512fintrin.h (_mm512_undefined_pd; GCC bug 105593).
set_property(SOURCE src/pair_pass_avx512.cpp src/gather_avx512.cpp APPEND PROPERTY COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")

install(TARGETS gouge_kernel EXPORT gougeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gouge DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT gougeTargets NAMESPACE gouge:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gouge)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gougeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gougeConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gouge)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gougeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gougeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/gougeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gouge)
