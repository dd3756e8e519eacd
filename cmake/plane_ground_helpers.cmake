# Small helpers shared by the project's CMake files.

# Warnings per target, never global (docs/ARCHITECTURE.md "Style", kiss-icp).
function(plane_ground_set_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-Wall -Wextra -Wpedantic -Wno-unknown-pragmas>)
endfunction()

# One GoogleTest executable per component, registered with ctest.
function(plane_ground_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE plane_ground::plane_ground GTest::gtest_main)
  plane_ground_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "PLANE_GROUND_DATA_DIR=${PLANE_GROUND_DATA_DIR}")
endfunction()

# One Google Benchmark executable (manif's pattern): linked to the library and benchmark::benchmark,
# with the project's warnings. Not a test: run it by hand (bench/bench_main.cpp says how).
function(plane_ground_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE plane_ground::plane_ground benchmark::benchmark)
  plane_ground_set_warnings(${name})
endfunction()
