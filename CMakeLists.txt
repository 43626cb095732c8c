cmake_minimum_required(VERSION 3.20)
project(sloop VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only C++20 library for statically sized feedback loops")

# Tests, examples and benchmarks are built only when sloop is the top-level
# project, so that add_subdirectory(sloop) in a user's tree stays quiet.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(SLOOP_TOP_LEVEL ON)
else()
  set(SLOOP_TOP_LEVEL OFF)
endif()

option(SLOOP_BUILD_TESTS "Build the sloop tests" ${SLOOP_TOP_LEVEL})
option(SLOOP_BUILD_EXAMPLES "Build the sloop examples" ${SLOOP_TOP_LEVEL})
option(SLOOP_BUILD_BENCHMARKS "Build the sloop benchmarks" ${SLOOP_TOP_LEVEL})
option(SLOOP_INSTALL "Generate the install target" ${SLOOP_TOP_LEVEL})
set(SLOOP_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH
    "Folder of the real data sets (shipped in data/, see data/README.md)")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
include(GNUInstallDirs)

add_library(sloop INTERFACE)
add_library(sloop::sloop ALIAS sloop)
target_compile_features(sloop INTERFACE cxx_std_20)
target_link_libraries(sloop INTERFACE Eigen3::Eigen)
target_include_directories(sloop INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# Optional component sloop::mpi: distributed sweeps (sloop/parallel/mpi.hpp).
# Created only when MPI is found, so that sloop itself never needs MPI.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_library(sloop_mpi INTERFACE)
  add_library(sloop::mpi ALIAS sloop_mpi)
  set_target_properties(sloop_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(sloop_mpi INTERFACE sloop MPI::MPI_CXX)
  message(STATUS "sloop: MPI ${MPI_CXX_VERSION} found, component sloop::mpi available")
else()
  message(STATUS "sloop: MPI not found, no component sloop::mpi (install libopenmpi-dev openmpi-bin)")
endif()

# Optional component sloop::openmp: batched costs on threads
# (sloop/parallel/batch.hpp, batch_options::threads). Without it a batch
# runs in the calling thread and asking for more threads is an error.
find_package(OpenMP COMPONENTS CXX QUIET)
if(OpenMP_CXX_FOUND)
  add_library(sloop_openmp INTERFACE)
  add_library(sloop::openmp ALIAS sloop_openmp)
  set_target_properties(sloop_openmp PROPERTIES EXPORT_NAME openmp)
  target_link_libraries(sloop_openmp INTERFACE sloop OpenMP::OpenMP_CXX)
  message(STATUS "sloop: OpenMP ${OpenMP_CXX_VERSION} found, component sloop::openmp available")
else()
  message(STATUS "sloop: OpenMP not found, no component sloop::openmp (batches run on one thread)")
endif()

if(SLOOP_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS sloop EXPORT sloopTargets)
  install(EXPORT sloopTargets NAMESPACE sloop::
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/sloop)
  # A targets file of its own, loaded by sloopConfig.cmake only when the
  # component mpi is asked for: a plain find_package(sloop) never meets MPI.
  if(TARGET sloop_mpi)
    install(TARGETS sloop_mpi EXPORT sloopMpiTargets)
    install(EXPORT sloopMpiTargets NAMESPACE sloop::
            DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/sloop)
  endif()
  if(TARGET sloop_openmp)
    install(TARGETS sloop_openmp EXPORT sloopOpenmpTargets)
    install(EXPORT sloopOpenmpTargets NAMESPACE sloop::
            DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/sloop)
  endif()
  configure_package_config_file(cmake/sloopConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/sloopConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/sloop)
  # Header-only: any architecture may consume it.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sloopConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sloopConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/sloopConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/sloop)
endif()

# Examples first: a test runs the main job when its target exists.
if(SLOOP_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SLOOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLOOP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
