# gouge-bench and the shear8k case it (and the tests) build on.
add_library(gouge_bench_cases STATIC src/shear8k.cpp)
target_link_libraries(gouge_bench_cases PUBLIC gouge::kernel)
target_include_directories(gouge_bench_cases PUBLIC src)
target_compile_definitions(gouge_bench_cases PRIVATE GOUGE_SHEAR8K_PATH="${CMAKE_CURRENT_SOURCE_DIR}/data/shear8k.csv")
gouge_warnings(gouge_bench_cases)

if(NOT GOUGE_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
add_executable(gouge-bench src/main.cpp src/core_to_core.cpp src/interruptions.cpp)
target_link_libraries(gouge-bench PRIVATE gouge_bench_cases gouge_run benchmark::benchmark
                                          Threads::Threads)
gouge_warnings(gouge-bench)
