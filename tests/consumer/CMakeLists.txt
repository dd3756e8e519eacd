# A downstream project that uses an INSTALLED plane_ground exactly as docs/ARCHITECTURE.md tells users to:
# find_package + the namespaced target, nothing else. tests/consumer_test.cmake builds and runs it
# against a fresh install, so a broken install or export fails ctest (consumer_installed_package).
cmake_minimum_required(VERSION 3.16)
# CXX only on purpose: the package config must enable what PCL's dependencies need (C for VTK/MPI).
project(plane_ground_consumer LANGUAGES CXX)

find_package(plane_ground REQUIRED)

add_executable(app main.cpp)
target_link_libraries(app PRIVATE plane_ground::plane_ground)
