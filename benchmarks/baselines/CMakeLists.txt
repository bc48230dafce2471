# Baselines that the tests and benchmarks compare against but users are not offered (issue 14):
# the OctoMap castRay visibility counters.
add_library(hnbv_octomap_baseline STATIC octomap_visibility_counter.cpp)
add_library(hnbv::octomap_baseline ALIAS hnbv_octomap_baseline)
target_include_directories(hnbv_octomap_baseline PUBLIC ${PROJECT_SOURCE_DIR}/benchmarks)
target_link_libraries(hnbv_octomap_baseline PUBLIC hnbv::render hnbv::grid hnbv::core
                                                   hnbv::dep::octomap)
