# The fuzz targets of tests/fuzz in the ordinary build (any compiler): each
# harness is linked with replay_main.cpp and replays its seed corpus as a
# test, so every input that once crashed stays a regression test. Fuzzing
# itself needs clang's libFuzzer and is tests/fuzz/run-fuzz (CI), which
# replays the same corpus under ASan and UBSan first.
# Included from tests/CMakeLists.txt after sloop_test_target() is defined.
option(SLOOP_FUZZ_REPLAY "replay the fuzz seed corpus (tests/fuzz/corpus) as tests" ON)
if(SLOOP_FUZZ_REPLAY)
  set(SLOOP_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})
  foreach(target csv id_data)
    add_executable(sloop_fuzz_${target}_replay ${SLOOP_FUZZ_DIR}/fuzz_${target}.cpp ${SLOOP_FUZZ_DIR}/replay_main.cpp)
    sloop_test_target(sloop_fuzz_${target}_replay)
    set(corpora ${SLOOP_FUZZ_DIR}/corpus/${target})
    if(target STREQUAL "id_data")
      list(APPEND corpora ${SLOOP_FUZZ_DIR}/corpus/csv)  # the identification path reads every CSV seed too
    endif()
    add_test(NAME "fuzz: replay the ${target} corpus" COMMAND sloop_fuzz_${target}_replay ${corpora})
    set_tests_properties("fuzz: replay the ${target} corpus" PROPERTIES PASS_REGULAR_EXPRESSION "replayed [0-9]+ inputs")
  endforeach()
endif()
