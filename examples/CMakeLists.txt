# Every examples/*.cpp is one program, sloop_<name>. Examples may use CLI11
# for options (a Debian package); the library itself needs only Eigen.
find_package(CLI11 CONFIG QUIET)
file(GLOB SLOOP_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS SLOOP_EXAMPLES)
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "paper_reproduction" AND NOT CLI11_FOUND)
    message(STATUS "sloop: CLI11 not found (libcli11-dev), the main job sloop_paper_reproduction is not built")
    continue()
  endif()
  add_executable(sloop_${name} ${src})
  if(name STREQUAL "paper_reproduction")
    # the main job's stages, one translation unit each (built in parallel)
    file(GLOB stages CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/paper_reproduction/*.cpp)
    target_sources(sloop_${name} PRIVATE ${stages})
  endif()
  target_link_libraries(sloop_${name} PRIVATE sloop::sloop)
  if(name STREQUAL "robust_tuning" AND TARGET sloop::openmp)
    target_link_libraries(sloop_${name} PRIVATE sloop::openmp)  # its Monte Carlo on every core
  endif()
  target_compile_definitions(sloop_${name} PRIVATE SLOOP_DATA_DIR="${SLOOP_DATA_DIR}"
                                                  SLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(CLI11_FOUND)
    target_link_libraries(sloop_${name} PRIVATE CLI11::CLI11)
    target_compile_definitions(sloop_${name} PRIVATE SLOOP_HAVE_CLI11=1)
  endif()
endforeach()

# The tutorial (docs/tutorial.md) runs on the real piezo record: it must
# print its checks as PASS (the record ships in data/; a missing file is an error).
if(SLOOP_BUILD_TESTS AND TARGET sloop_tutorial)
  enable_testing()
  add_test(NAME "example: tutorial, data to a tuned loop" COMMAND sloop_tutorial)
  set_tests_properties("example: tutorial, data to a tuned loop" PROPERTIES
    PASS_REGULAR_EXPRESSION "checks: validation fit >= 90 % PASS, order 2 >= order 1 \\+ 2 points PASS, tuning PASS"
    TIMEOUT 120)
endif()

# The robust tuning example (docs/parallel.md): its worst case must beat the
# nominal tuning's on the Monte Carlo plants.
if(SLOOP_BUILD_TESTS AND TARGET sloop_robust_tuning)
  add_test(NAME "example: robust tuning beats the nominal tuning's worst case"
           COMMAND sloop_robust_tuning ${CMAKE_CURRENT_BINARY_DIR}/robust_tuning 1000)
  set_tests_properties("example: robust tuning beats the nominal tuning's worst case" PROPERTIES
    PASS_REGULAR_EXPRESSION "checks: worst-case tuning's worst ISE <= the nominal tuning's PASS, within 5 % on the nominal plant PASS"
    TIMEOUT 120)
endif()
