# Included from tests/CMakeLists.txt when sloop::mpi exists (MPI found). The
# check is a plain program, not Catch2: it runs under mpirun, every rank
# taking part in each collective call, and rank 0 prints "mpi sweep: ok".
add_executable(sloop_mpi_sweep_check ${CMAKE_CURRENT_LIST_DIR}/mpi_sweep_check.cpp)
target_link_libraries(sloop_mpi_sweep_check PRIVATE sloop::mpi)
target_compile_options(sloop_mpi_sweep_check PRIVATE ${SLOOP_TEST_WARNINGS})
target_include_directories(sloop_mpi_sweep_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)

# Open MPI refuses root (CI containers) and more ranks than cores unless told;
# other launchers do not know these flags.
execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE mpiexec_version ERROR_QUIET)
set(SLOOP_MPIEXEC_FLAGS "")
if(mpiexec_version MATCHES "Open MPI|OpenRTE")
  set(SLOOP_MPIEXEC_FLAGS --allow-run-as-root --oversubscribe)
endif()
foreach(ranks 2 1)
  if(ranks EQUAL 1)
    set(name "mpi: 1 rank gives the single-process answer")
  else()
    set(name "mpi: ${ranks} ranks give the single-process answer")
  endif()
  add_test(NAME "${name}"
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${SLOOP_MPIEXEC_FLAGS} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:sloop_mpi_sweep_check> ${MPIEXEC_POSTFLAGS})
  # TIMEOUT: a rank that fails alone must not leave the others waiting.
  set_tests_properties("${name}" PROPERTIES PASS_REGULAR_EXPRESSION "mpi sweep: ok" TIMEOUT 60)
endforeach()

# The header check of tests/CMakeLists.txt, with MPI's include folders.
get_target_property(SLOOP_MPI_INC MPI::MPI_CXX INTERFACE_INCLUDE_DIRECTORIES)
set(cmd ${SLOOP_SYNTAX_CMD})
foreach(inc IN LISTS SLOOP_MPI_INC)
  list(APPEND cmd -I${inc})
endforeach()
add_test(NAME "headers: sloop/parallel/mpi.hpp compiles alone (with MPI)"
         COMMAND ${cmd} -x c++ ${PROJECT_SOURCE_DIR}/include/sloop/parallel/mpi.hpp)
