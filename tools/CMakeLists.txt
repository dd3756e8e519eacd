# The tools: plane_ground_segment (one scan in, labelled scan out) and plane_ground_eval (datasets).
# methods.cpp is the one method dispatch both use, so they run identical configurations.
add_library(plane_ground_tools STATIC methods.cpp)
target_include_directories(plane_ground_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plane_ground_tools PUBLIC plane_ground::plane_ground)
plane_ground_set_warnings(plane_ground_tools)

add_executable(plane_ground_segment plane_ground_segment.cpp)
target_link_libraries(plane_ground_segment PRIVATE plane_ground_tools)
# --demo and --simulate need the LiDAR simulator; the tool still builds (and says so) without it.
if(TARGET plane_ground_sim)
  target_link_libraries(plane_ground_segment PRIVATE plane_ground_sim)
  target_compile_definitions(plane_ground_segment PRIVATE PLANE_GROUND_HAVE_SIM)
endif()
plane_ground_set_warnings(plane_ground_segment)

add_executable(plane_ground_eval plane_ground_eval.cpp)
# yaml-cpp reads --merge's JSON back (JSON is YAML 1.2).
target_link_libraries(plane_ground_eval PRIVATE plane_ground_tools yaml-cpp)
plane_ground_set_warnings(plane_ground_eval)

install(TARGETS plane_ground_segment plane_ground_eval RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
