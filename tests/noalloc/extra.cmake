# Eigen's run-time allocation guard, made to throw instead of aborting, for
# this executable only.
target_compile_definitions(sloop_noalloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(sloop_noalloc_tests PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/noalloc/throwing_eigen_assert.hpp)
