find_package(GTest REQUIRED)
include(GoogleTest)

# Real labelled scans live beside the repository (../shared/data), never inside it. Tests that need
# them skip, saying so, when the folder is absent.
set(PLANE_GROUND_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of the real labelled scans (shared/data)")

plane_ground_add_test(test_area_grid test_area_grid.cpp)
plane_ground_add_test(test_plane_fit test_plane_fit.cpp)
plane_ground_add_test(test_plane_fit_ground_filter test_plane_fit_ground_filter.cpp)
plane_ground_add_test(test_real_data test_real_data.cpp)
