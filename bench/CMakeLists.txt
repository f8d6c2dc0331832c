# Benchmarks against Orocos KDL, measured in the same run. Not part of ctest (timing is never
# asserted); run build/bench/bench_vs_kdl.
find_package(orocos_kdl QUIET)
find_package(benchmark QUIET)
if(NOT orocos_kdl_FOUND OR NOT benchmark_FOUND)
  message(STATUS "bench: Orocos KDL or Google Benchmark missing, benchmarks not built")
  return()
endif()
add_library(wb_kdl_peer INTERFACE)
target_include_directories(wb_kdl_peer INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(wb_kdl_peer INTERFACE ${orocos_kdl_LIBRARIES} wb_core)

add_executable(bench_vs_kdl bench_vs_kdl.cpp)
target_link_libraries(bench_vs_kdl PRIVATE wb_kdl_peer benchmark::benchmark)
wb_warnings(bench_vs_kdl)
