cmake_minimum_required(VERSION 3.16)
# C is enabled on purpose: on Debian 12, PCL's io component pulls in VTK, whose config looks for
# MPI::MPI_C and fails unless the C language is enabled (see docs/ARCHITECTURE.md, "Known pitfall").
project(plane_ground VERSION 0.1.0 LANGUAGES C CXX)

if(CMAKE_PROJECT_NAME STREQUAL PROJECT_NAME)
  set(PLANE_GROUND_TOP_LEVEL ON)
else()
  set(PLANE_GROUND_TOP_LEVEL OFF)
endif()

option(PLANE_GROUND_BUILD_TESTS "Build the GoogleTest suite" ${PLANE_GROUND_TOP_LEVEL})
option(PLANE_GROUND_BUILD_TOOLS "Build the tools plane_ground_segment and plane_ground_eval"
       ${PLANE_GROUND_TOP_LEVEL})
option(PLANE_GROUND_BUILD_EXAMPLES "Build the small example programs (examples/)"
       ${PLANE_GROUND_TOP_LEVEL})
option(PLANE_GROUND_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${PLANE_GROUND_TOP_LEVEL})
option(PLANE_GROUND_BUILD_FUZZERS "Build libFuzzer harnesses (needs clang)" OFF)
# The Python package (pyproject.toml, python/): plane_ground::core and the module alone, so that
# `pip install .` needs a compiler, CMake and Eigen, and no PCL, yaml-cpp or libpng.
if(DEFINED SKBUILD)
  set(_plane_ground_python_default ON)
else()
  set(_plane_ground_python_default OFF)
endif()
option(PLANE_GROUND_BUILD_PYTHON "Build the Python module (plane_ground::core only; no PCL)"
       ${_plane_ground_python_default})
if(PLANE_GROUND_BUILD_PYTHON)
  foreach(part TESTS TOOLS EXAMPLES BENCHMARKS FUZZERS)
    set(PLANE_GROUND_BUILD_${part} OFF)
  endforeach()
endif()
set(PLANE_GROUND_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread")

if(PLANE_GROUND_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # A default only when the caller said nothing; never forced over the caller's choice.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
include(cmake/plane_ground_helpers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Each layer's PCL modules (docs/ARCHITECTURE.md, "Layers"): the filters need common and filters;
# only the readers and writers need io (and VTK). sample_consensus and segmentation serve the tests
# alone (PCL's RANSAC is the reference the core's RANSAC is checked against).
if(NOT PLANE_GROUND_BUILD_PYTHON)
  find_package(PCL 1.10 REQUIRED COMPONENTS common filters sample_consensus segmentation io)
  find_package(yaml-cpp REQUIRED)  # parameter files (plane_ground::io only)
  find_package(PNG REQUIRED)  # bird's-eye images (plane_ground::eval only)
endif()

if(PLANE_GROUND_SANITIZE)
  add_compile_options(-fsanitize=${PLANE_GROUND_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${PLANE_GROUND_SANITIZE})
  # Eigen stops trusting glibc's malloc alignment when __SANITIZE_ADDRESS__ is set and then frees
  # with its own aligned_free: memory that (uninstrumented) PCL allocates and we free, or the
  # reverse, would be a bad free. Keep the layout PCL was built with.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# ---------------------------------------------------------------------------------------------
# The libraries, one per dependency layer (docs/ARCHITECTURE.md, "Layers"):
#   plane_ground::core     steps 1-5 and the PCL-free baselines core; Eigen and OpenMP only
#   plane_ground::pcl      the PCL filters (PCL common, filters)
#   plane_ground::io       readers and writers (.pcd, .ply, KITTI .bin, labels), YAML parameters
#   plane_ground::eval     metrics, perturbations, bird's-eye pictures
#   plane_ground::sim      the LiDAR simulator (std only)
#   plane_ground::plane_ground  all of them
# plane_ground_layer(<layer> <target> sources...): the library `target`, exported and aliased as
# plane_ground::<layer>, built as lib<target>.a.
function(plane_ground_layer layer target)
  add_library(${target} ${ARGN})
  add_library(plane_ground::${layer} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # The layers' internal headers, as "core/fast_math.h" and the like; never installed.
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_17)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${layer})
  plane_ground_set_warnings(${target})
endfunction()

# The core: segment_ground()'s steps one file each (src/core/ground_segmenter.cpp lists them), the
# SIMD kernels beside their portable copies (src/core/kernels/), the GPF baselines' core.
set(PLANE_GROUND_CORE_STEPS
  src/core/ground_segmenter.cpp
  src/core/working_frame.cpp
  src/core/mount.cpp
  src/core/polar_pass.cpp
  src/core/area_sort.cpp
  src/core/beam_spacing.cpp
  src/core/area_fit.cpp
  src/core/classify.cpp
  src/core/slope_following.cpp
  src/core/surface_feet.cpp
  src/core/plane.cpp
)
plane_ground_layer(core plane_ground_core
  ${PLANE_GROUND_CORE_STEPS}
  src/core/area_grid.cpp
  src/core/plane_fit_params.cpp
  src/core/baseline_params.cpp
  src/core/gpf_segmenter.cpp
  src/core/labels.cpp
  src/core/ransac_segmenter.cpp
  src/core/sensor_presets.cpp
  src/core/kernels/cpu.cpp
  src/core/kernels/portable.cpp
  src/core/kernels/avx2.cpp
)
target_link_libraries(plane_ground_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# The core's per-point loops vectorise only when the compiler may drop errno for sqrt and evaluate
# a select's float operations on lanes whose result is unused. Neither changes a computed value
# (no FMA contraction, no reassociation): results stay bit-identical to the scalar code.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${PLANE_GROUND_CORE_STEPS}
    PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
endif()

if(PLANE_GROUND_BUILD_PYTHON)
  # The module binds the core; the other layers (and their dependencies) stay out.
  add_subdirectory(python)
  return()
endif()

plane_ground_layer(pcl plane_ground_pcl
  src/filters/plane_fit_ground_filter.cpp
  src/filters/ransac_ground_filter.cpp
  src/filters/gpf_ground_filter.cpp
)
target_link_libraries(plane_ground_pcl PUBLIC plane_ground_core ${PCL_COMMON_LIBRARIES}
  ${PCL_FILTERS_LIBRARIES})

plane_ground_layer(io plane_ground_io
  src/io/scans.cpp
  src/io/clouds.cpp
  src/io/pcd_reader.cpp
  src/io/params_yaml.cpp
)
target_link_libraries(plane_ground_io PUBLIC plane_ground_core ${PCL_COMMON_LIBRARIES}
  ${PCL_IO_LIBRARIES})
target_link_libraries(plane_ground_io PRIVATE yaml-cpp)  # no public header includes it

# Not plane_ground_eval: that is the evaluation tool.
plane_ground_layer(eval plane_ground_evaluation
  src/eval/metrics.cpp
  src/eval/perturb.cpp
  src/eval/bev.cpp
)
target_link_libraries(plane_ground_evaluation PUBLIC plane_ground_core plane_ground_io)
target_link_libraries(plane_ground_evaluation PRIVATE PNG::PNG)  # no public header includes it

# Everything, as before the layers: what the tools, tests and benchmarks link.
add_library(plane_ground INTERFACE)
add_library(plane_ground::plane_ground ALIAS plane_ground)
target_link_libraries(plane_ground INTERFACE plane_ground_core plane_ground_pcl plane_ground_io
  plane_ground_evaluation)
set_target_properties(plane_ground PROPERTIES EXPORT_NAME plane_ground)

# The LiDAR simulator (scenes with exact per-point labels): used by the tests, the demo, the benchmarks.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/sim/CMakeLists.txt)
  add_subdirectory(src/sim)
endif()

if(TARGET plane_ground_sim)
  target_link_libraries(plane_ground INTERFACE plane_ground_sim)
endif()

# ---------------------------------------------------------------------------------------------
if(PLANE_GROUND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLANE_GROUND_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(PLANE_GROUND_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PLANE_GROUND_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------------------------
# Install and export: find_package(plane_ground [COMPONENTS core pcl io eval sim]); one export
# set per layer, so that a consumer of plane_ground::core loads no target that names PCL.
include(CMakePackageConfigHelpers)
set(_plane_ground_layers core pcl io eval)
if(TARGET plane_ground_sim)
  list(APPEND _plane_ground_layers sim)
endif()
foreach(layer ${_plane_ground_layers})
  get_target_property(target plane_ground::${layer} ALIASED_TARGET)
  install(TARGETS ${target} EXPORT plane_ground_${layer}Targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT plane_ground_${layer}Targets NAMESPACE plane_ground::
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plane_ground)
endforeach()
install(TARGETS plane_ground EXPORT plane_groundTargets)
install(EXPORT plane_groundTargets NAMESPACE plane_ground::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plane_ground)
install(DIRECTORY include/plane_ground DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The sensor presets as --config files (sensor_presets.h; scripts/write_presets.sh writes them).
install(DIRECTORY presets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/plane_ground/presets
  FILES_MATCHING PATTERN "*.yaml")
set(PLANE_GROUND_INSTALLED_LAYERS ${_plane_ground_layers})
configure_package_config_file(cmake/plane_groundConfig.cmake.in
  ${PROJECT_BINARY_DIR}/plane_groundConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plane_ground)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/plane_groundConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/plane_groundConfig.cmake
  ${PROJECT_BINARY_DIR}/plane_groundConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plane_ground)
