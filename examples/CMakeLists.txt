# Three small programs to copy from, each linking only the layer it needs; CI builds them and runs
# them (tests/CMakeLists.txt: example_*).
add_executable(example_remove_ground_pcd remove_ground_pcd.cpp)
target_link_libraries(example_remove_ground_pcd PRIVATE plane_ground::pcl ${PCL_IO_LIBRARIES})
plane_ground_set_warnings(example_remove_ground_pcd)

add_executable(example_core_kitti_bin core_kitti_bin.cpp)
target_link_libraries(example_core_kitti_bin PRIVATE plane_ground::core)
plane_ground_set_warnings(example_core_kitti_bin)

add_executable(example_custom_point_type custom_point_type.cpp)
target_link_libraries(example_custom_point_type PRIVATE plane_ground::pcl)
plane_ground_set_warnings(example_custom_point_type)
