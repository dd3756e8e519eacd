# plane_ground_bench: the Google Benchmark suite (Debian's libbenchmark-dev). One binary, one file per
# group; the counting allocator replaces the global allocation functions, so it is linked here only.
find_package(benchmark REQUIRED)

if(NOT DEFINED PLANE_GROUND_DATA_DIR)
  set(PLANE_GROUND_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
      "Folder of the real labelled scans (shared/data)")
endif()

plane_ground_add_benchmark(plane_ground_bench
  bench_main.cpp
  bench_support.cpp
  bench_methods.cpp
  bench_scaling.cpp
  counting_allocator.cpp
)
target_link_libraries(plane_ground_bench PRIVATE plane_ground::plane_ground_sim)
# The default data folder; $PLANE_GROUND_DATA_DIR overrides it at run time.
target_compile_definitions(plane_ground_bench PRIVATE
  PLANE_GROUND_BENCH_DATA_DIR="${PLANE_GROUND_DATA_DIR}")
