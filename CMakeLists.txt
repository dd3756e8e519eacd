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
option(PLANE_GROUND_BUILD_EXAMPLES "Build plane_ground_segment and plane_ground_eval"
       ${PLANE_GROUND_TOP_LEVEL})
option(PLANE_GROUND_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${PLANE_GROUND_TOP_LEVEL})
option(PLANE_GROUND_BUILD_FUZZERS "Build libFuzzer harnesses (needs clang)" OFF)
set(PLANE_GROUND_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined or thread")

if(PLANE_GROUND_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # A default only when the caller said nothing; never forced over the caller's choice.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
include(cmake/plane_ground_helpers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PCL 1.10 REQUIRED COMPONENTS common filters sample_consensus segmentation io)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)  # parameter files (src/params_yaml.cpp only)
find_package(PNG REQUIRED)  # bird's-eye images (src/bev.cpp only)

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
# The library: PCL-free core + PCL filters, explicit instantiations for common point types.
add_library(plane_ground
  src/area_grid.cpp
  src/plane.cpp
  src/plane_fit_params.cpp
  src/ground_segmenter.cpp
  src/io.cpp
  src/metrics.cpp
  src/plane_fit_ground_filter.cpp
  src/cloud_io.cpp
  src/pcd_reader.cpp
  src/params_yaml.cpp
  src/bev.cpp
  src/baseline_params.cpp
  src/gpf_segmenter.cpp
  src/ransac_ground_filter.cpp
  src/gpf_ground_filter.cpp
  src/select_entries.cpp
  src/mount.cpp
  src/perturb.cpp
)
add_library(plane_ground::plane_ground ALIAS plane_ground)
# The core's per-point loops vectorise only when the compiler may drop errno for sqrt and evaluate
# a select's float operations on lanes whose result is unused. Neither changes a computed value
# (no FMA contraction, no reassociation): results stay bit-identical to the scalar code.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/ground_segmenter.cpp src/plane.cpp src/mount.cpp
    PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
endif()
target_include_directories(plane_ground PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(plane_ground PUBLIC cxx_std_17)
target_link_libraries(plane_ground PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX ${PCL_LIBRARIES})
# PCL 1.13 exports no imported targets for its include dirs and definitions: pass them on here.
target_include_directories(plane_ground SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(plane_ground PUBLIC ${PCL_DEFINITIONS})
set_target_properties(plane_ground PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME plane_ground)
plane_ground_set_warnings(plane_ground)
# Implementation details of the tools' I/O: no public header includes them.
target_link_libraries(plane_ground PRIVATE yaml-cpp PNG::PNG)

# The LiDAR simulator (scenes with exact per-point labels): used by the tests, the demo, the benchmarks.
if(EXISTS ${PROJECT_SOURCE_DIR}/src/sim/CMakeLists.txt)
  add_subdirectory(src/sim)
endif()

# ---------------------------------------------------------------------------------------------
if(PLANE_GROUND_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLANE_GROUND_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PLANE_GROUND_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------------------------
# Install and export: find_package(plane_ground) + plane_ground::plane_ground.
include(CMakePackageConfigHelpers)
install(TARGETS plane_ground EXPORT plane_groundTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/plane_ground DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT plane_groundTargets NAMESPACE plane_ground::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plane_ground)
configure_package_config_file(cmake/plane_groundConfig.cmake.in
  ${PROJECT_BINARY_DIR}/plane_groundConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plane_ground)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/plane_groundConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/plane_groundConfig.cmake
  ${PROJECT_BINARY_DIR}/plane_groundConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/plane_ground)
