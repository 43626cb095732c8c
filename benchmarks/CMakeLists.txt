# Every benchmarks/<layer>/bench_<thing>.cpp is one Google Benchmark program.
find_package(benchmark REQUIRED)
file(GLOB_RECURSE SLOOP_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/bench_*.cpp)
foreach(src IN LISTS SLOOP_BENCHES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(sloop_${name} ${src})
  target_link_libraries(sloop_${name} PRIVATE sloop::sloop benchmark::benchmark_main)
  target_compile_definitions(sloop_${name} PRIVATE SLOOP_DATA_DIR="${SLOOP_DATA_DIR}")
endforeach()
