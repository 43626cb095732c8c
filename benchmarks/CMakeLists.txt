# Every benchmarks/<layer>/bench_<thing>.cpp is one Google Benchmark program.
find_package(benchmark REQUIRED)
# The peers' BLAS (OpenBLAS under Octave and NumPy) picks the CPU's vector
# instructions at run time; a header-only library gets them only from its
# user's flags. SLOOP_BENCH_NATIVE=ON builds the benchmarks for this CPU,
# with -ffp-contract=off: FMA contraction of the hand-written baselines
# would move the saturation's switching by a sample and J by 2e-5.
option(SLOOP_BENCH_NATIVE "Build the benchmarks with -march=native" OFF)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native SLOOP_HAVE_MARCH_NATIVE)
file(GLOB_RECURSE SLOOP_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/bench_*.cpp)
foreach(src IN LISTS SLOOP_BENCHES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(sloop_${name} ${src})
  target_link_libraries(sloop_${name} PRIVATE sloop::sloop benchmark::benchmark_main)
  if(TARGET sloop::openmp)  # the thread rows of bench_ise_batch
    target_link_libraries(sloop_${name} PRIVATE sloop::openmp)
  endif()
  target_compile_definitions(sloop_${name} PRIVATE SLOOP_DATA_DIR="${SLOOP_DATA_DIR}")
  if(SLOOP_BENCH_NATIVE AND SLOOP_HAVE_MARCH_NATIVE)
    target_compile_options(sloop_${name} PRIVATE -march=native -ffp-contract=off)
  endif()
endforeach()
# Distributed sweeps (component sloop::mpi): a plain program run under mpirun.
if(TARGET sloop::mpi)
  include(${CMAKE_CURRENT_SOURCE_DIR}/parallel/mpi.cmake)
endif()
