# The stiff plant's response is checked against MPFR (response_mpfr_test.cpp);
# the per-frequency evaluation is checked heap-free under Eigen's guard.
target_link_libraries(sloop_${layer}_tests PRIVATE mpfr gmp)
target_compile_definitions(sloop_${layer}_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
