# The Python module plane_ground._plane_ground (nanobind), on plane_ground::core alone. Built by
# scikit-build-core through pyproject.toml; installed into the wheel's plane_ground package with
# its type stubs.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

# The scan, label and .pcd readers and the metrics are PCL-free sources of the io and eval layers:
# the module compiles them in rather than linking those layers (which need PCL).
nanobind_add_module(_plane_ground NB_STATIC
  src/module.cpp
  ${PROJECT_SOURCE_DIR}/src/io/scans.cpp
  ${PROJECT_SOURCE_DIR}/src/io/pcd_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/eval/metrics.cpp)
target_link_libraries(_plane_ground PRIVATE plane_ground_core)
target_include_directories(_plane_ground PRIVATE ${PROJECT_SOURCE_DIR}/src)
install(TARGETS _plane_ground LIBRARY DESTINATION plane_ground)

nanobind_add_stub(_plane_ground_stub
  MODULE _plane_ground
  OUTPUT _plane_ground.pyi
  PYTHON_PATH $<TARGET_FILE_DIR:_plane_ground>
  DEPENDS _plane_ground)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_plane_ground.pyi DESTINATION plane_ground)
