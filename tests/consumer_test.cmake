# ctest consumer_installed_package: installs a build of plane_ground into a scratch prefix, then
# configures, builds and runs tests/consumer against it, so that a broken install() rule or package
# config fails CI rather than the first user.
#
#   cmake -DBUILD_DIR=<plane_ground build> -DSOURCE_DIR=<tests/consumer> -DSCRATCH_DIR=<scratch>
#         [-DGENERATOR=<generator>] [-DCONFIG=<build type>] [-DCXX_COMPILER=<path>]
#         [-DC_COMPILER=<path>] [-DLINKER_FLAGS=<flags>] [-DCOMPONENT=<layer>]
#         -P consumer_test.cmake
# COMPONENT (core, pcl, io, eval, sim) makes the consumer ask for that layer alone.
cmake_minimum_required(VERSION 3.16)

foreach(var BUILD_DIR SOURCE_DIR SCRATCH_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "consumer_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()

# Runs a command; stops the test with its output when it fails.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test: ${what} failed (${rc})\n${out}\n${err}")
  endif()
  message(STATUS "consumer test: ${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${SCRATCH_DIR}/prefix")
set(build "${SCRATCH_DIR}/build")
# A fresh prefix each run: files left over from an earlier install must not hide a missing one.
file(REMOVE_RECURSE "${SCRATCH_DIR}")
file(MAKE_DIRECTORY "${SCRATCH_DIR}")

run_step("install into ${prefix}"
         ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}" --config "${CONFIG}")

set(configure_args -S "${SOURCE_DIR}" -B "${build}" "-DCMAKE_PREFIX_PATH=${prefix}"
                   "-DCMAKE_BUILD_TYPE=${CONFIG}")
if(GENERATOR)
  list(APPEND configure_args -G "${GENERATOR}")
endif()
if(CXX_COMPILER)
  list(APPEND configure_args "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
if(C_COMPILER)
  list(APPEND configure_args "-DCMAKE_C_COMPILER=${C_COMPILER}")
endif()
if(LINKER_FLAGS)
  list(APPEND configure_args "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
endif()
list(APPEND configure_args "-DPLANE_GROUND_COMPONENT=${COMPONENT}")
run_step("configure the consumer against the installed package" ${CMAKE_COMMAND} ${configure_args})
run_step("build the consumer" ${CMAKE_COMMAND} --build "${build}" --config "${CONFIG}")

find_program(app NAMES app PATHS "${build}" "${build}/${CONFIG}" NO_DEFAULT_PATH)
if(NOT app)
  message(FATAL_ERROR "consumer test: the consumer's executable was not found under ${build}")
endif()
run_step("run the consumer" "${app}" "${build}")
message(STATUS "${last_output}")
