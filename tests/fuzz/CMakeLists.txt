# libFuzzer harnesses (issue 7): built with clang when PLANE_GROUND_BUILD_FUZZERS is ON, run by
# scripts/fuzz.sh for a bounded time each, from the small seed corpora in corpus/<fuzzer>/.
# Configure with -DPLANE_GROUND_SANITIZE=address,undefined so that a finding is an error, not a
# silent corruption.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PLANE_GROUND_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()

# Coverage feedback from the library too, not only from the harnesses: in this build only.
foreach(layer plane_ground_core plane_ground_pcl plane_ground_io plane_ground_evaluation)
  target_compile_options(${layer} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

foreach(name fuzz_kitti_bin fuzz_labels fuzz_pcd fuzz_core)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE plane_ground::plane_ground)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  plane_ground_set_warnings(${name})
endforeach()
