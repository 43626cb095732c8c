target_link_libraries(sloop_sim_tests PRIVATE mpfr gmp)
