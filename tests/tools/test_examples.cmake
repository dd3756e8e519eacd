# ctest example_<name>: runs one of examples/ the way its header comment says, and fails on a
# non-zero exit or an output without its summary line.
#
#   cmake -DMODE=<remove_ground_pcd|core_kitti_bin|custom_point_type> -DEXAMPLE=<program>
#         [-DSEGMENT=<plane_ground_segment>] [-DDATA=<shared/data>] -DWORK=<scratch>
#         -P test_examples.cmake
cmake_minimum_required(VERSION 3.16)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run expect)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${ARGN}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "exit ${rc}")
  endif()
  if(NOT out MATCHES "${expect}")
    message(FATAL_ERROR "the output does not match '${expect}'")
  endif()
endfunction()

if(MODE STREQUAL "remove_ground_pcd")
  # The built-in scan (the tool's --demo street) as the input .pcd.
  run("ground" "${SEGMENT}" --demo -o "${WORK}/demo.pcd" --bev "${WORK}/demo.png")
  run("points: [0-9]+ ground, [0-9]+ written" "${EXAMPLE}" "${WORK}/demo.pcd"
      "${WORK}/obstacles.pcd")
  if(NOT EXISTS "${WORK}/obstacles.pcd")
    message(FATAL_ERROR "no obstacles.pcd written")
  endif()
elseif(MODE STREQUAL "core_kitti_bin")
  set(scan "${DATA}/semantickitti/00/velodyne/000000.bin")
  if(NOT EXISTS "${scan}")
    message(STATUS "SKIPPED: real scans absent (${scan})")
    return()
  endif()
  run("124668 points, [0-9]+ ground" "${EXAMPLE}" "${scan}" 1.73)
elseif(MODE STREQUAL "custom_point_type")
  run("points are ground" "${EXAMPLE}")
else()
  message(FATAL_ERROR "unknown MODE ${MODE}")
endif()
