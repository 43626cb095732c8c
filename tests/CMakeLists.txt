# One test executable per layer folder (tests/<layer>/*_test.cpp), so that a
# new test file needs no edit here. tests/static holds static_assert-only
# translation units, tests/compile_fail programs that must not compile, and
# tests/consumer the two projects that consume sloop as a package.

find_package(Catch2 2.13 REQUIRED)
include(Catch)

set(SLOOP_TEST_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

function(sloop_test_target name)
  target_link_libraries(${name} PRIVATE sloop::sloop)
  target_compile_options(${name} PRIVATE ${SLOOP_TEST_WARNINGS})
  target_compile_definitions(${name} PRIVATE SLOOP_DATA_DIR="${SLOOP_DATA_DIR}"
                                             SLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# scripts/test --sanitize (CI) turns this off in build/release and builds the
# Catch2 executables only in build/sanitize, so that each test is compiled
# once and runs under ASan and UBSan; the compiler-only tests, the examples
# and the main job stay in the release build.
option(SLOOP_BUILD_UNIT_TESTS "build the Catch2 test executables of tests/<layer>/" ON)
# A layer's test files share most of their instantiations (Eigen's solvers, the
# analysis internals, Catch2): compiled together in batches of a few files,
# each instantiation is compiled once per batch instead of once per file.
# Measured on tests/ident under ASan and UBSan: 188 s of CPU as one unit
# against 290 s as five (docs/performance.md).
option(SLOOP_UNITY_TESTS "compile each layer's tests in batches of a few files" ON)
set(SLOOP_UNITY_TESTS_BATCH 6 CACHE STRING "test files per unity batch (0: the whole layer)")
file(GLOB SLOOP_TEST_LAYERS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
if(NOT SLOOP_BUILD_UNIT_TESTS)
  set(SLOOP_TEST_LAYERS "")
endif()
foreach(dir IN LISTS SLOOP_TEST_LAYERS)
  get_filename_component(layer ${dir} NAME)
  if(NOT IS_DIRECTORY ${dir} OR layer MATCHES "^(static|compile_fail|consumer|support|fuzz|layers|main_job|mpi)$")
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(sloop_${layer}_tests ${sources})
  # A file that replaces the global operator new is a unit of its own: the
  # replacement must not meet the other files' inlined allocations.
  foreach(src IN LISTS sources)
    file(STRINGS ${src} replaces_new REGEX "^void\\* operator new\\(")
    if(replaces_new)
      set_source_files_properties(${src} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endforeach()
  list(APPEND SLOOP_UNIT_TEST_TARGETS sloop_${layer}_tests)
  sloop_test_target(sloop_${layer}_tests)
  if(SLOOP_UNITY_TESTS)
    set_target_properties(sloop_${layer}_tests PROPERTIES UNITY_BUILD ON
                          UNITY_BUILD_BATCH_SIZE ${SLOOP_UNITY_TESTS_BATCH})
  endif()
  target_include_directories(sloop_${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(sloop_${layer}_tests PRIVATE Catch2::Catch2WithMain)
  if(EXISTS ${dir}/extra.cmake)
    include(${dir}/extra.cmake)  # extra links (MPFR, NLopt) for that layer
  endif()
  catch_discover_tests(sloop_${layer}_tests TEST_PREFIX "${layer}: "
                       PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
endforeach()

# One target for every layer's executable: `cmake --build --target
# sloop_unit_tests` builds them in parallel (a list of targets on the command
# line is built one target after the other by the Makefile generator, and a
# layer in unity batches has only one to three files to spread over the jobs).
if(SLOOP_UNIT_TEST_TARGETS)
  add_custom_target(sloop_unit_tests)
  add_dependencies(sloop_unit_tests ${SLOOP_UNIT_TEST_TARGETS})
endif()

# The fuzz harnesses replay their seed corpus as tests (tests/fuzz/run-fuzz fuzzes).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)

# static_assert-only tests: compiling them is the test; the program does nothing.
file(GLOB SLOOP_STATIC_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/static/*_test.cpp)
if(SLOOP_STATIC_TESTS)
  add_executable(sloop_static_tests ${SLOOP_STATIC_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/static/main.cpp)
  sloop_test_target(sloop_static_tests)
  add_test(NAME "static: concept checks compile" COMMAND sloop_static_tests)
endif()

# Each compile_fail/*.cpp names its expected diagnostic on a first line
# `// expect: <regex>`. Built with SLOOP_FAILTEST_OK it must compile; without
# it the compiler must fail with that message.
get_target_property(SLOOP_EIGEN_INC Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(SLOOP_SYNTAX_CMD ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include)
foreach(inc IN LISTS SLOOP_EIGEN_INC)
  list(APPEND SLOOP_SYNTAX_CMD -I${inc})
endforeach()
file(GLOB SLOOP_FAIL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
foreach(src IN LISTS SLOOP_FAIL_TESTS)
  get_filename_component(name ${src} NAME_WE)
  file(STRINGS ${src} expect_line REGEX "^// expect: " LIMIT_COUNT 1)
  string(REGEX REPLACE "^// expect: " "" expect "${expect_line}")
  set(cmd ${SLOOP_SYNTAX_CMD})
  add_test(NAME "compile_fail: ${name}_ok" COMMAND ${cmd} -DSLOOP_FAILTEST_OK ${src})
  add_test(NAME "compile_fail: ${name}_ko" COMMAND ${cmd} ${src})
  set_tests_properties("compile_fail: ${name}_ko" PROPERTIES PASS_REGULAR_EXPRESSION "${expect}")
endforeach()

# Each public header compiles on its own (it includes what it uses). A header
# of an optional component needs its dependency on the path: tests/mpi/mpi.cmake
# checks parallel/mpi.hpp with MPI's include folders.
file(GLOB_RECURSE SLOOP_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/sloop/*.hpp)
list(FILTER SLOOP_PUBLIC_HEADERS EXCLUDE REGEX "/include/sloop/parallel/mpi\\.hpp$")
foreach(header IN LISTS SLOOP_PUBLIC_HEADERS)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/include ${header})
  add_test(NAME "headers: ${rel} compiles alone" COMMAND ${SLOOP_SYNTAX_CMD} -x c++ ${header})
endforeach()

# Distributed sweeps (component sloop::mpi): a program run under mpirun.
if(TARGET sloop::mpi)
  include(${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi.cmake)
else()
  add_test(NAME "mpi: 2 ranks give the single-process answer"
           COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: MPI not found (install libopenmpi-dev openmpi-bin)")
  set_tests_properties("mpi: 2 ranks give the single-process answer" PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
endif()

# The include lines of include/sloop/ follow the layer order of docs/layers.md.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "layers: includes follow docs/layers.md"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py ${PROJECT_SOURCE_DIR})
  add_test(NAME "layers: the check fails on an include against the order"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py --self-test
                   ${PROJECT_SOURCE_DIR})
endif()

# Consumers: install into the build tree and build a project that uses
# find_package(sloop); build another that uses add_subdirectory.
set(SLOOP_CONSUMER_DIR ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME "consumer: find_package"
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${SLOOP_CONSUMER_DIR}/package
                 -DMODE=package -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
add_test(NAME "consumer: add_subdirectory"
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${SLOOP_CONSUMER_DIR}/subdir
                 -DMODE=subdirectory -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties("consumer: find_package" "consumer: add_subdirectory"
                     PROPERTIES PASS_REGULAR_EXPRESSION "consumer output: [0-9.e+-]+ 20000")

# The main job at a reduced size: its report, figures' data and key numbers.
if(TARGET sloop_paper_reproduction)
  add_test(NAME "main job: paper reproduction (quick)"
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:sloop_paper_reproduction>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/main_job_report
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/main_job/check_report.cmake)
  if(Python3_Interpreter_FOUND)
    add_test(NAME "main job: an interrupted run leaves the earlier report whole"
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/main_job/interrupt_test.py
                     $<TARGET_FILE:sloop_paper_reproduction> ${CMAKE_CURRENT_BINARY_DIR}/main_job_interrupt)
    set_tests_properties("main job: an interrupted run leaves the earlier report whole"
                         PROPERTIES PASS_REGULAR_EXPRESSION "interrupt: ok")
  endif()
endif()

# The tutorial's code blocks are the program's code (scripts/tutorial-snippets).
if(Python3_Interpreter_FOUND)
  add_test(NAME "docs: tutorial code blocks match examples/tutorial.cpp"
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/tutorial-snippets --check)
endif()
