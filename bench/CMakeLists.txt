# Google Benchmark executable: the vortex-sum kernels (direct, FMM), one full time step and a
# long case. Run it on an otherwise idle machine if possible; every case reports the best of
# its iterations in its counters (docs/performance.md).
add_executable(wakesweep_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench_vortex_sums.cpp
                               ${CMAKE_CURRENT_SOURCE_DIR}/bench_case.cpp
                               ${CMAKE_CURRENT_SOURCE_DIR}/bench_analysis.cpp)
target_link_libraries(wakesweep_bench PRIVATE wakesweep benchmark::benchmark wakesweep_warnings)
set_target_properties(wakesweep_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
