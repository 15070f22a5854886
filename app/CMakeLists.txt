# The benchmark's cases are data (assets/bench/cases.json), compiled into the binary so that
# `bench` runs from any folder; --cases FILE reads another file instead.
set(GT_BENCH_CASES ${CMAKE_SOURCE_DIR}/assets/bench/cases.json)
set(GT_BENCH_CASES_H ${CMAKE_CURRENT_BINARY_DIR}/bench_cases.json.h)
add_custom_command(
  OUTPUT ${GT_BENCH_CASES_H}
  COMMAND ${CMAKE_COMMAND} -DIN=${GT_BENCH_CASES} -DOUT=${GT_BENCH_CASES_H} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${GT_BENCH_CASES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "embed assets/bench/cases.json"
  VERBATIM)

# `gridtrace accuracy` (the sweep, its cases and error metrics) is a library, so that tests/accuracy
# runs the same code; its plot script app/accuracy_plot.py is compiled in like the bench cases.
set(GT_ACCURACY_PLOT ${CMAKE_CURRENT_SOURCE_DIR}/accuracy_plot.py)
set(GT_ACCURACY_PLOT_H ${CMAKE_CURRENT_BINARY_DIR}/accuracy_plot.py.h)
add_custom_command(
  OUTPUT ${GT_ACCURACY_PLOT_H}
  COMMAND ${CMAKE_COMMAND} -DIN=${GT_ACCURACY_PLOT} -DOUT=${GT_ACCURACY_PLOT_H} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${GT_ACCURACY_PLOT} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "embed app/accuracy_plot.py"
  VERBATIM)
# The committed accuracy reports (docs/accuracy/*/accuracy.json), compiled in so that the window
# shows what the setting in force measured (app/accuracy_figures.h).
file(GLOB GT_ACCURACY_REPORTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/docs/accuracy/*/accuracy.json)
set(GT_ACCURACY_REPORTS_H ${CMAKE_CURRENT_BINARY_DIR}/accuracy_reports.h)
add_custom_command(
  OUTPUT ${GT_ACCURACY_REPORTS_H}
  COMMAND ${CMAKE_COMMAND} "-DIN=${GT_ACCURACY_REPORTS}" -DOUT=${GT_ACCURACY_REPORTS_H} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_reports.cmake
  DEPENDS ${GT_ACCURACY_REPORTS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_reports.cmake
  COMMENT "embed docs/accuracy/*/accuracy.json"
  VERBATIM)
add_library(gt_accuracy STATIC accuracy.cpp accuracy_cases.cpp accuracy_metrics.cpp accuracy_figures.cpp cli_util.cpp
  timing.cpp ${GT_ACCURACY_PLOT_H} ${GT_ACCURACY_REPORTS_H})
target_include_directories(gt_accuracy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(gt_accuracy PUBLIC gt_render CLI11::CLI11)
target_compile_definitions(gt_accuracy PRIVATE GT_SCENES_DIR="${CMAKE_SOURCE_DIR}/assets/scenes")

# The window's parts that need no window (fly camera, camera paths, frame statistics, the
# resolution governor, output names, frame accumulation): a library of their own, so tests/view
# links them alone.
add_library(gt_view_logic STATIC view/fly_camera.cpp view/camera_path.cpp view/frame_stats.cpp
  view/resolution_governor.cpp view/output_names.cpp view/accumulation.cpp)
target_include_directories(gt_view_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gt_view_logic PUBLIC gt_render)

add_executable(gridtrace main.cpp scene_args.cpp trace_flags.cpp render_cmd.cpp bench.cpp bench_effects.cpp
  view/view_cmd.cpp view/viewer.cpp view/panel.cpp view/window.cpp view/presenter.cpp view/overlay.cpp
  view/grid_set.cpp ${GT_BENCH_CASES_H})
target_include_directories(gridtrace PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gridtrace PRIVATE gt_accuracy gt_view_logic glfw PkgConfig::IMGUI)
set_target_properties(gridtrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The grid builds alone, phase by phase, with no Vulkan (docs/build-time.md).
add_executable(build_time build_time.cpp)
target_link_libraries(build_time PRIVATE gt_accel)
set_target_properties(build_time PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# embree_peer: Embree's single-ray rate on the benchmark's cameras, measured beside gridtrace in
# one sitting (docs/benchmarks.md). Only where libembree-dev is installed; nothing needs it.
find_package(embree 3 QUIET)
if(embree_FOUND)
  add_executable(embree_peer embree_peer.cpp)
  target_link_libraries(embree_peer PRIVATE gt_scene embree)
  set_target_properties(embree_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
