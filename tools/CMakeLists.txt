# Developer tools (not installed): build_time times the grid builds (docs/build-time.md).
add_executable(build_time build_time.cpp)
target_link_libraries(build_time PRIVATE gt_accel)
set_target_properties(build_time PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
