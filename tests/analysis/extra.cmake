# The stiff-case ISE is checked against an MPFR high-precision computation.
target_link_libraries(sloop_${layer}_tests PRIVATE mpfr gmp)
