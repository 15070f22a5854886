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
add_library(gt_accuracy STATIC accuracy.cpp accuracy_cases.cpp accuracy_metrics.cpp cli_util.cpp timing.cpp
  ${GT_ACCURACY_PLOT_H})
target_include_directories(gt_accuracy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(gt_accuracy PUBLIC gt_render CLI11::CLI11)

add_executable(gridtrace main.cpp scene_args.cpp trace_flags.cpp render_cmd.cpp bench.cpp ${GT_BENCH_CASES_H})
target_include_directories(gridtrace PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(gridtrace PRIVATE gt_accuracy)
set_target_properties(gridtrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
