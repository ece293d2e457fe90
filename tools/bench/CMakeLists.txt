# Benchmarks: every tools/bench/*_bench.cpp becomes one program linked against all modules
# (and Google Benchmark, for those that use it). Built only with -DSLIPGUARD_BENCH=ON.
find_package(benchmark QUIET)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE SLIPGUARD_SHARED_DATA_DIR="${SLIPGUARD_SHARED_DATA}"
                                             SLIPGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  foreach(module graph factors sim ins imu gnss io core)
    if(TARGET slipguard_${module})
      target_link_libraries(${name} PRIVATE slipguard_${module})
    endif()
  endforeach()
  if(benchmark_FOUND)
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
endforeach()

# solve_bench runs the slipguard program itself (and rnx2rtkp) as child processes.
if(TARGET solve_bench AND TARGET slipguard)
  target_compile_definitions(solve_bench PRIVATE SLIPGUARD_BINARY="$<TARGET_FILE:slipguard>")
  add_dependencies(solve_bench slipguard)
endif()

# slip_bench runs slipguard (solve, inject-slips) and rnx2rtkp as child processes, as solve_bench.
if(TARGET slip_bench AND TARGET slipguard)
  target_compile_definitions(slip_bench PRIVATE SLIPGUARD_BINARY="$<TARGET_FILE:slipguard>")
  add_dependencies(slip_bench slipguard)
endif()

# window_bench runs slipguard (simulate, solve --mode window) and rnx2rtkp as child processes.
if(TARGET window_bench AND TARGET slipguard)
  target_compile_definitions(window_bench PRIVATE SLIPGUARD_BINARY="$<TARGET_FILE:slipguard>")
  add_dependencies(window_bench slipguard)
endif()

# campaign_bench runs slipguard (simulate, campaign -j 1 / -j 2) as child processes.
if(TARGET campaign_bench AND TARGET slipguard)
  target_compile_definitions(campaign_bench PRIVATE SLIPGUARD_BINARY="$<TARGET_FILE:slipguard>")
  add_dependencies(campaign_bench slipguard)
endif()

# stream_latency_bench runs str2str casters and slipguard solve on their streams as child processes.
if(TARGET stream_latency_bench AND TARGET slipguard)
  target_compile_definitions(stream_latency_bench PRIVATE SLIPGUARD_BINARY="$<TARGET_FILE:slipguard>")
  add_dependencies(stream_latency_bench slipguard)
endif()

# chunked_bench runs slipguard (simulate, solve) and rnx2rtkp as child processes.
if(TARGET chunked_bench AND TARGET slipguard)
  target_compile_definitions(chunked_bench PRIVATE SLIPGUARD_BINARY="$<TARGET_FILE:slipguard>")
  add_dependencies(chunked_bench slipguard)
endif()
