# The thread tests run on OpenMP when it is there (sloop::openmp); without it
# they check the sentence that asks for it.
if(TARGET sloop::openmp)
  target_link_libraries(sloop_${layer}_tests PRIVATE sloop::openmp)
endif()
