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

add_executable(gridtrace main.cpp cli_util.cpp scene_args.cpp trace_flags.cpp timing.cpp render_cmd.cpp bench.cpp
  ${GT_BENCH_CASES_H})
target_include_directories(gridtrace PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(gridtrace PRIVATE gt_render CLI11::CLI11)
set_target_properties(gridtrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
