# hnbv_add_stage(<stage> SOURCES <files...> [DEPS <targets...>])
#
# One static library per pipeline stage: target hnbv_<stage>, alias hnbv::<stage>, headers
# beside the sources under cpp/humanoid_nbv/<stage>/ and included as <humanoid_nbv/<stage>/x.h>.
function(hnbv_add_stage stage)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(hnbv_${stage} STATIC ${ARG_SOURCES})
  add_library(hnbv::${stage} ALIAS hnbv_${stage})
  target_link_libraries(hnbv_${stage} PUBLIC hnbv::options ${ARG_DEPS})
  set_property(GLOBAL APPEND PROPERTY HNBV_BUILT_STAGES ${stage})
endfunction()

# hnbv_add_stage_tests(<stage> [DEPS <targets...>]): one GoogleTest executable per stage from
# tests/cpp/<stage>/test_*.cpp, registered with ctest (label = stage).
function(hnbv_add_stage_tests stage)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/test_*.cpp)
  if(NOT _sources)
    return()
  endif()
  add_executable(test_${stage} ${_sources})
  target_link_libraries(test_${stage} PRIVATE hnbv::${stage} ${ARG_DEPS} GTest::gtest_main)
  target_compile_definitions(test_${stage}
                             PRIVATE HNBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # testing::TempDir() is this build tree's own scratch folder (TEST_TMPDIR), not /tmp: the
  # suites of two checkouts, or the plain and sanitizer builds, run beside each other and write
  # files of the same names.
  set(_scratch ${CMAKE_BINARY_DIR}/test_scratch)
  file(MAKE_DIRECTORY ${_scratch})
  gtest_discover_tests(test_${stage}
                       PROPERTIES LABELS ${stage} ENVIRONMENT "TEST_TMPDIR=${_scratch}/"
                       DISCOVERY_TIMEOUT 60)
endfunction()
