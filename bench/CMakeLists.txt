# bench/: the regression runner (copilot-bench), micro-benchmarks (Google Benchmark) and
# whole-run benches; results in RESULTS.md.
find_package(nlohmann_json 3.10 REQUIRED)
copilot_library(copilot_regression SOURCES regression.cpp report.cpp DEPS copilot_sim nlohmann_json::nlohmann_json)
copilot_executable(copilot-bench SOURCES copilot_bench_main.cpp DEPS copilot_regression CLI11::CLI11)
target_compile_definitions(copilot-bench PRIVATE COPILOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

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
copilot_bench(planning_bench.cpp DEPS copilot_planning copilot_core)
