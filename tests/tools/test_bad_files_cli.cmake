# The tools on bad files (issue 7), run by ctest as
#   cmake -DSEGMENT=... -DEVAL=... -DWORK=... -P this file
# Each bad input exits 1 with one line from the tool naming the file and the problem, and leaves
# no output file and no temporary file behind (writes go to a temporary, then rename).

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# Runs a command that must fail with exit 1; `err` holds its stderr.
function(expect_failure tool_regex)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "expected exit 1, got '${rc}': ${ARGN}\n${out}\n${err}")
  endif()
  # One line from the tool itself (PCL's own readers may log theirs before it).
  # (';' would split the matches as a CMake list: count them without it.)
  string(REPLACE ";" "," plain "${err}")
  string(REGEX MATCHALL "(^|\n)${tool_regex}: [^\n]*" lines "${plain}")
  list(LENGTH lines n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "expected one '${tool_regex}:' line, got ${n}: ${ARGN}\n${err}")
  endif()
  set(err "${err}" PARENT_SCOPE)
endfunction()

function(expect_match text regex)
  if(NOT text MATCHES "${regex}")
    message(FATAL_ERROR "expected output matching '${regex}', got:\n${text}")
  endif()
endfunction()

# Nothing but the inputs is left in WORK: no output, no .NAME.tmpPID.
function(expect_only)
  file(GLOB left RELATIVE ${WORK} ${WORK}/* ${WORK}/.*)
  list(SORT left)
  set(want ${ARGN})
  list(SORT want)
  if(NOT "${left}" STREQUAL "${want}")
    message(FATAL_ERROR "files left in ${WORK}: '${left}', expected '${want}'")
  endif()
endfunction()

set(seg plane_ground_segment)
# One valid KITTI point (16 bytes of ASCII read as floats: finite, small).
file(WRITE ${WORK}/one.bin "0123456789abcdef")
file(WRITE ${WORK}/odd.bin "0123456789abcdefg")
file(WRITE ${WORK}/zero.bin "")
file(WRITE ${WORK}/short.pcd "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
           "COUNT 1 1 1\nWIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary\n"
           "0123456789ab")
file(WRITE ${WORK}/kind.pcd "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
           "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA weird\n1 2 3\n")
# ascii, POINTS 10 but two lines: a well-formed header whose body cannot hold its points (late).
file(WRITE ${WORK}/late.pcd "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
           "COUNT 1 1 1\nWIDTH 10\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10\nDATA ascii\n"
           "1 2 3\n4 5 6\n")
file(WRITE ${WORK}/no_x.ply "ply\nformat ascii 1.0\nelement vertex 2\nproperty float y\n"
           "property float z\nend_header\n1 2\n3 4\n")
file(MAKE_DIRECTORY ${WORK}/folder.pcd)
set(inputs one.bin odd.bin zero.bin short.pcd kind.pcd late.pcd no_x.ply folder.pcd)

expect_failure(${seg} ${SEGMENT} odd.bin -o OUT.pcd)
expect_match("${err}" "odd.bin: size 17 bytes is not a multiple of 16")
expect_failure(${seg} ${SEGMENT} zero.bin -o OUT.pcd)
expect_match("${err}" "zero.bin: file is empty")
expect_failure(${seg} ${SEGMENT} short.pcd -o OUT.pcd)
expect_match("${err}" "short.pcd: truncated")
expect_failure(${seg} ${SEGMENT} kind.pcd -o OUT.pcd)
expect_match("${err}" "kind.pcd: not a valid PCD file")
# The input fails late (the header is fine, the body is not): still no output.
expect_failure(${seg} ${SEGMENT} late.pcd -o OUT.pcd)
expect_match("${err}" "late.pcd: not a valid PCD file")
expect_failure(${seg} ${SEGMENT} no_x.ply -o OUT.pcd)
expect_match("${err}" "no_x.ply: has no 'x' field")
expect_failure(${seg} ${SEGMENT} folder.pcd -o OUT.pcd)
expect_match("${err}" "folder.pcd: is a directory")
expect_failure(${seg} ${SEGMENT} missing.pcd -o OUT.pcd)
expect_match("${err}" "missing.pcd: no such file")
expect_failure(${seg} ${SEGMENT} one.bin/under.bin -o OUT.pcd)
expect_match("${err}" "one.bin/under.bin: no such file")
expect_only(${inputs})

# A good input whose output cannot be written: under a regular file, into a missing folder, over
# a directory (the last fails at the rename, after the temporary was written).
expect_failure(${seg} ${SEGMENT} one.bin -o one.bin/OUT.pcd)
expect_match("${err}" "one.bin/OUT.pcd: cannot write")
expect_failure(${seg} ${SEGMENT} one.bin -o nowhere/OUT.pcd)
expect_match("${err}" "nowhere/OUT.pcd: cannot write")
expect_failure(${seg} ${SEGMENT} one.bin -o folder.pcd)
expect_match("${err}" "folder.pcd: cannot move the written file into place")
expect_only(${inputs})

# plane_ground_eval: label files shorter and longer than their scans name the label file.
foreach(case short long)
  set(root ${WORK}/eval_${case})
  file(MAKE_DIRECTORY ${root}/nuscenes/seq/velodyne ${root}/nuscenes/seq/labels)
  file(WRITE ${root}/nuscenes/seq/velodyne/000000.bin "0123456789abcdef0123456789abcdef")
  if(case STREQUAL "short")
    file(WRITE ${root}/nuscenes/seq/labels/000000.label "a")
  else()
    file(WRITE ${root}/nuscenes/seq/labels/000000.label "abcde")
  endif()
  expect_failure(plane_ground_eval ${EVAL} ${root} --json ${root}/out.json)
  if(case STREQUAL "short")
    expect_match("${err}" "000000.label: 1 labels for the 2 points")
  else()
    expect_match("${err}" "000000.label: 5 labels for the 2 points")
  endif()
  if(EXISTS ${root}/out.json)
    message(FATAL_ERROR "plane_ground_eval left ${root}/out.json after failing")
  endif()
  # A truncated scan names the scan.
  file(WRITE ${root}/nuscenes/seq/velodyne/000000.bin "0123456789abcdef0123")
  expect_failure(plane_ground_eval ${EVAL} ${root})
  expect_match("${err}" "000000.bin: size 20 bytes is not a multiple of 16")
endforeach()
message(STATUS "bad-file CLI checks passed")
