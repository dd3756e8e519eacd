# plane_ground_sim: the LiDAR simulator (scenes with exact per-point labels). PCL-free, std only, so
# tests, the demo and the benchmarks link it without pulling in anything else.
add_library(plane_ground_sim
  scenarios.cpp
  scene.cpp
  sensors.cpp
  simulate.cpp
)
add_library(plane_ground::sim ALIAS plane_ground_sim)
add_library(plane_ground::plane_ground_sim ALIAS plane_ground_sim)  # the name before the layers
target_include_directories(plane_ground_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(plane_ground_sim PUBLIC cxx_std_17)
set_target_properties(plane_ground_sim PROPERTIES POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME sim)
plane_ground_set_warnings(plane_ground_sim)

# Dev-only viewer: `cmake --build build --target plane_ground_sim_render`, then
# `build/bin/plane_ground_sim_render urban_flat /tmp/urban` writes /tmp/urban_{top,side}.png.
# Not built by default, never installed.
add_executable(plane_ground_sim_render EXCLUDE_FROM_ALL sim_render_main.cpp)
target_link_libraries(plane_ground_sim_render PRIVATE plane_ground_sim)
plane_ground_set_warnings(plane_ground_sim_render)
