# A downstream project that uses an INSTALLED plane_ground as docs/ARCHITECTURE.md tells users to:
# find_package, with one component or none, and the namespaced target, nothing else.
# tests/consumer_test.cmake builds and runs it against a fresh install, once per layer
# (consumer_<layer>) and once for everything (consumer_installed_package), so a broken install,
# export or package config fails ctest.
cmake_minimum_required(VERSION 3.16)
# CXX only on purpose: the package config must enable what PCL's dependencies need (C for VTK/MPI).
project(plane_ground_consumer LANGUAGES CXX)

set(PLANE_GROUND_COMPONENT "" CACHE STRING "core, pcl, io, eval or sim; empty: everything")

if(PLANE_GROUND_COMPONENT)
  find_package(plane_ground REQUIRED COMPONENTS ${PLANE_GROUND_COMPONENT})
  set(library plane_ground::${PLANE_GROUND_COMPONENT})
  set(source ${PLANE_GROUND_COMPONENT}.cpp)
else()
  find_package(plane_ground REQUIRED)
  set(library plane_ground::plane_ground)
  set(source pcl.cpp)
endif()

# The PCL-free layers prove it here: nothing of PCL, VTK, yaml-cpp or libpng was looked for, and
# the interface of the layer's target, followed through every target it names, names none of them.
# (Without PCL found, this project has no PCL include path either: core.cpp includes every core
# header.)
if(PLANE_GROUND_COMPONENT STREQUAL "core" OR PLANE_GROUND_COMPONENT STREQUAL "sim")
  if(PCL_FOUND OR DEFINED PCL_INCLUDE_DIRS OR TARGET pcl_common OR VTK_FOUND OR TARGET yaml-cpp
     OR TARGET PNG::PNG)
    message(FATAL_ERROR "find_package(plane_ground COMPONENTS ${PLANE_GROUND_COMPONENT}) loaded "
                        "PCL, VTK, yaml-cpp or libpng")
  endif()
  set(pending ${library})
  set(seen "")
  while(pending)
    list(POP_FRONT pending item)
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(item MATCHES "[Pp][Cc][Ll]|[Vv][Tt][Kk]|yaml|[Pp][Nn][Gg]|[Bb]oost|[Ff][Ll][Aa][Nn][Nn]")
      message(FATAL_ERROR "${library}'s interface names ${item}")
    endif()
    if(TARGET ${item})
      foreach(property INTERFACE_LINK_LIBRARIES INTERFACE_INCLUDE_DIRECTORIES)
        get_target_property(values ${item} ${property})
        if(values)
          foreach(value ${values})
            string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" value "${value}")
            list(APPEND pending "${value}")
          endforeach()
        endif()
      endforeach()
    endif()
  endwhile()
  message(STATUS "${library}: its interface names no PCL, VTK, yaml-cpp, libpng, Boost or FLANN "
                 "(${seen})")
endif()

add_executable(app ${source})
target_link_libraries(app PRIVATE ${library})
