# Included from benchmarks/CMakeLists.txt when sloop::mpi exists. A plain
# program, not Google Benchmark: it runs under mpirun (benchmarks/parallel/run-mpi).
add_executable(sloop_mpi_sweep ${CMAKE_CURRENT_LIST_DIR}/mpi_sweep.cpp)
target_link_libraries(sloop_mpi_sweep PRIVATE sloop::mpi)
if(SLOOP_BENCH_NATIVE AND SLOOP_HAVE_MARCH_NATIVE)
  target_compile_options(sloop_mpi_sweep PRIVATE -march=native -ffp-contract=off)
endif()
