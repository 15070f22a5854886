find_package(GTest REQUIRED)                  # libgtest-dev
include(GoogleTest)
# One test executable per engine layer, so each builds against only what it needs.
function(gt_test_exe name lib)
  file(GLOB srcs CONFIGURE_DEPENDS ${ARGN})
  list(FILTER srcs EXCLUDE REGEX "^$")
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cpp)
  target_link_libraries(${name} PRIVATE ${lib} GTest::gtest)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    GT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" GT_SHARED_ASSETS="${CMAKE_SOURCE_DIR}/../shared/assets"
    GT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "GT_TEST_OUT=${CMAKE_BINARY_DIR}/test-out")
endfunction()

gt_test_exe(scene_tests gt_scene ${CMAKE_CURRENT_SOURCE_DIR}/scene/*_test.cpp)
gt_test_exe(accel_tests gt_accel ${CMAKE_CURRENT_SOURCE_DIR}/accel/*_test.cpp)
gt_test_exe(render_tests gt_render ${CMAKE_CURRENT_SOURCE_DIR}/render/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render/gpu_fixture.cpp)
# Numerical stability suite (docs/stability.md): CPU traversal of both grids and the
# GPU against the double-precision brute force on hard cases.
gt_test_exe(stability_tests gt_accuracy ${CMAKE_CURRENT_SOURCE_DIR}/stability/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render/gpu_fixture.cpp)

# `gridtrace accuracy`: its error metrics and the tiny sweep (tests/accuracy), on the GPU fixture.
gt_test_exe(accuracy_tests gt_accuracy ${CMAKE_CURRENT_SOURCE_DIR}/accuracy/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/render/gpu_fixture.cpp)

# The gridtrace binary on bad input (tests/cli): runs the binary, so it is built first.
gt_test_exe(cli_tests gt_scene ${CMAKE_CURRENT_SOURCE_DIR}/cli/*_test.cpp)
if(TARGET cli_tests)
  add_dependencies(cli_tests gridtrace)
  target_compile_definitions(cli_tests PRIVATE GT_GRIDTRACE="$<TARGET_FILE:gridtrace>")
endif()

# Fuzz targets (tests/fuzz): libFuzzer binaries with GT_FUZZ=ON (clang), otherwise replay
# drivers that run the seed corpus through the same entry points as ordinary tests.
add_subdirectory(fuzz)

# The window (tests/view): its logic without a window, and the built binary under a private
# Xvfb server driven by xdotool (skipped, with the reason, where either is missing).
gt_test_exe(view_tests gt_view_logic ${CMAKE_CURRENT_SOURCE_DIR}/view/*_test.cpp)
if(TARGET view_tests)
  add_dependencies(view_tests gridtrace)
  target_compile_definitions(view_tests PRIVATE GT_GRIDTRACE="$<TARGET_FILE:gridtrace>")
endif()

# A million triangles on the device (llvmpipe in CI): random:1000000's 77 M references pass
# llvmpipe's 128 MiB maxStorageBufferRange, so they are bound in chunks (docs/large-scenes.md),
# and the inline triangle copies fall back to off. Label `large` (ctest -L large; ctest -LE large
# leaves it out): 61 s with validation on two cores under load (load average 7-9).
if(TARGET gridtrace)
  add_test(NAME large_scene_random_1m
           COMMAND gridtrace render --scene random:1000000 --grid uniform --res 32x32 --frames 1 --out "")
  set_tests_properties(large_scene_random_1m PROPERTIES LABELS large TIMEOUT 900
                       PASS_REGULAR_EXPRESSION "tris=1000000 .* inline_tris=off\\(fallback\\) texel_loads=off\\(fallback\\) ref_chunks=[2-8] ")
endif()
