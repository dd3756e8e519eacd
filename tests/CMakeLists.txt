find_package(GTest REQUIRED)
include(GoogleTest)

# Real labelled scans live beside the repository (../shared/data), never inside it. Tests that need
# them skip, saying so, when the folder is absent.
set(PLANE_GROUND_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of the real labelled scans (shared/data)")

# Grouped as the libraries are (docs/ARCHITECTURE.md, "Layers"): core/, pcl/ (the filters), io/,
# eval/, sim/; real_data/ on the labelled scans; robustness/ across the layers; tools/ the CLIs and
# examples; support/ the helpers they share ("test_helpers.h" and the like).
function(plane_ground_layer_test name source)
  plane_ground_add_test(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
endfunction()
# Tests of internal headers ("core/kernels/kernels.h" and the like) see src/.
function(plane_ground_internal_test name source)
  plane_ground_layer_test(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
endfunction()

# core: plane_ground::core
plane_ground_internal_test(test_area_grid core/test_area_grid.cpp)
plane_ground_layer_test(test_plane_fit core/test_plane_fit.cpp)
plane_ground_internal_test(test_ground_segmenter core/test_ground_segmenter.cpp)
plane_ground_layer_test(test_mount core/test_mount.cpp)
plane_ground_internal_test(test_parallel core/test_parallel.cpp)
plane_ground_internal_test(test_kernels core/test_kernels.cpp)
plane_ground_layer_test(test_presets core/test_presets.cpp)
target_link_libraries(test_presets PRIVATE plane_ground_sim)
target_compile_definitions(test_presets PRIVATE
  PLANE_GROUND_PRESETS_DIR="${PROJECT_SOURCE_DIR}/presets")
foreach(t test_area_grid test_plane_fit test_ground_segmenter test_mount)
  target_link_libraries(${t} PRIVATE plane_ground_sim)  # test_helpers.h
endforeach()

# pcl: plane_ground::pcl, the filters
plane_ground_layer_test(test_plane_fit_ground_filter pcl/test_plane_fit_ground_filter.cpp)
plane_ground_layer_test(test_ransac_ground_filter pcl/test_ransac_ground_filter.cpp)
plane_ground_layer_test(test_gpf_ground_filter pcl/test_gpf_ground_filter.cpp)
plane_ground_layer_test(test_ransac_matches_pcl pcl/test_ransac_matches_pcl.cpp)
target_link_libraries(test_ransac_matches_pcl PRIVATE ${PCL_SAMPLE_CONSENSUS_LIBRARIES}
  ${PCL_SEGMENTATION_LIBRARIES})  # PCL's RANSAC, the reference
plane_ground_layer_test(test_ground_filters pcl/test_ground_filters.cpp)
foreach(t test_plane_fit_ground_filter test_ransac_ground_filter test_gpf_ground_filter
          test_ground_filters test_ransac_matches_pcl)
  target_link_libraries(${t} PRIVATE plane_ground_sim)
endforeach()

# io: plane_ground::io
plane_ground_layer_test(test_cloud_io io/test_cloud_io.cpp)
plane_ground_internal_test(test_pcd_reader io/test_pcd_reader.cpp)  # io/pcd_reader.h
plane_ground_layer_test(test_params_yaml io/test_params_yaml.cpp)
plane_ground_layer_test(test_bad_files io/test_bad_files.cpp)

# eval: plane_ground::eval
plane_ground_layer_test(test_metrics eval/test_metrics.cpp)
plane_ground_layer_test(test_perturb eval/test_perturb.cpp)
plane_ground_layer_test(test_bev eval/test_bev.cpp)

# sim: plane_ground::sim
plane_ground_layer_test(test_simulator sim/test_simulator.cpp)
plane_ground_layer_test(test_scenarios sim/test_scenarios.cpp)
target_link_libraries(test_simulator PRIVATE plane_ground_sim)
target_link_libraries(test_scenarios PRIVATE plane_ground_sim)
plane_ground_layer_test(test_merged_clouds sim/test_merged_clouds.cpp)
target_link_libraries(test_merged_clouds PRIVATE plane_ground_sim)

# real_data: the labelled scans of ../shared/data (skipped, saying so, without them)
plane_ground_layer_test(test_real_data real_data/test_real_data.cpp)
plane_ground_layer_test(test_mount_real_data real_data/test_mount_real_data.cpp)
plane_ground_layer_test(test_baselines_real_data real_data/test_baselines_real_data.cpp)

# robustness (issue 7): bad input to every filter and core; filters used concurrently
plane_ground_layer_test(test_bad_input robustness/test_bad_input.cpp)
plane_ground_layer_test(test_concurrency robustness/test_concurrency.cpp)
target_link_libraries(test_bad_input PRIVATE plane_ground_sim)
target_link_libraries(test_concurrency PRIVATE plane_ground_sim)

# Installs this build into a scratch prefix and builds + runs tests/consumer against it, so a broken
# install() rule or package config fails here (consumer_test.cmake).
set(_consumer_linker_flags "")
if(PLANE_GROUND_SANITIZE)
  set(_consumer_linker_flags "-fsanitize=${PLANE_GROUND_SANITIZE}")
endif()
# consumer_installed_package: everything (find_package without COMPONENTS); consumer_<layer>: one
# layer alone, consumer_core and consumer_sim also proving that nothing of PCL is needed.
foreach(component "" core pcl io eval sim)
  if(component)
    set(test_name consumer_${component})
  else()
    set(test_name consumer_installed_package)
  endif()
  add_test(NAME ${test_name}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DSCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/${test_name}
                   -DGENERATOR=${CMAKE_GENERATOR} -DCONFIG=$<CONFIG>
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DC_COMPILER=${CMAKE_C_COMPILER}
                   -DLINKER_FLAGS=${_consumer_linker_flags} -DCOMPONENT=${component}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 900)
endforeach()

# CLI smoke tests of the tools (exit codes, outputs, shard + merge = one run): test_tools_cli.cmake.
if(PLANE_GROUND_BUILD_TOOLS)  # the tools are defined later (tools/), known at generate time
  add_executable(json_metrics_close tools/json_metrics_close.cpp)
  target_link_libraries(json_metrics_close PRIVATE yaml-cpp)
  foreach(mode errors config_round_trip demo simulate presets real_pcd eval shard_merge perturb)
    add_test(NAME tools_cli_${mode}
             COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSEGMENT=$<TARGET_FILE:plane_ground_segment>
                     -DEVAL=$<TARGET_FILE:plane_ground_eval>
                     -DCOMPARE=$<TARGET_FILE:json_metrics_close> -DDATA=${PLANE_GROUND_DATA_DIR}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tools_cli_${mode}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_tools_cli.cmake)
    set_tests_properties(tools_cli_${mode} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: real scans")
  endforeach()
endif()

# The tools on bad files (issue 7).
if(PLANE_GROUND_BUILD_TOOLS)
  add_test(NAME tools_bad_files
           COMMAND ${CMAKE_COMMAND} -DSEGMENT=$<TARGET_FILE:plane_ground_segment>
                   -DEVAL=$<TARGET_FILE:plane_ground_eval>
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/tools_bad_files
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_bad_files_cli.cmake)
endif()
# The examples, run as their comments say (tools/test_examples.cmake); the .pcd one reads the tool's
# built-in scan, the KITTI one a real scan (skipped without ../shared/data).
if(PLANE_GROUND_BUILD_EXAMPLES AND PLANE_GROUND_BUILD_TOOLS)
  foreach(example remove_ground_pcd core_kitti_bin custom_point_type)
    add_test(NAME example_${example}
             COMMAND ${CMAKE_COMMAND} -DMODE=${example} -DEXAMPLE=$<TARGET_FILE:example_${example}>
                     -DSEGMENT=$<TARGET_FILE:plane_ground_segment> -DDATA=${PLANE_GROUND_DATA_DIR}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/example_${example}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_examples.cmake)
    set_tests_properties(example_${example} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: real scans")
  endforeach()
endif()
if(PLANE_GROUND_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# bench/compare_builds.py end to end: one benchmark binary on both sides, two short rounds; the
# report must carry the benchmark's row (times and ratios). No speed is asserted.
if(PLANE_GROUND_BUILD_BENCHMARKS)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME bench_compare_builds
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/compare_builds.py
                     $<TARGET_FILE:plane_ground_bench> $<TARGET_FILE:plane_ground_bench>
                     --filter planefit_filter/sim_30k/threads:1 --rounds 2 --repetitions 1
                     --min-time 0.05)
    set_tests_properties(bench_compare_builds PROPERTIES PASS_REGULAR_EXPRESSION
      "planefit_filter/sim_30k/threads:1/real_time +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+")
  endif()
endif()
