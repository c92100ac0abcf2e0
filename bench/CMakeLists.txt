# bench/: micro-benchmarks (Google Benchmark) and whole-run benches; results in RESULTS.md.
if(NOT COPILOT_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)

function(copilot_bench source)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  copilot_defaults(${name})
endfunction()

copilot_bench(physics_rtf_bench.cpp DEPS copilot_sim)
copilot_bench(depth_render_bench.cpp DEPS copilot_sim)
copilot_bench(depth_realism.cpp DEPS copilot_sim)
copilot_bench(perception_bench.cpp DEPS copilot_sim copilot_perception)
