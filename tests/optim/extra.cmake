# The NLopt adapter test (nlopt_adapter_test.cpp) shows an external optimizer
# behind the Optimizer concept; only the tests link NLopt, never the library.
target_link_libraries(sloop_${layer}_tests PRIVATE nlopt)
