# C++ benchmark programs (HNBV_BUILD_BENCHMARKS=ON); each guarded by the stage it needs.
if(TARGET hnbv::grid)
  add_executable(carve_benchmark carve_benchmark.cpp)
  target_link_libraries(carve_benchmark PRIVATE hnbv::grid)
endif()

# nbv: one NBV step and landscapes on the house after one view (needs the render stage's
# counter factory and the perception stages).
if(TARGET hnbv::nbv AND TARGET hnbv::scene AND TARGET hnbv::sensor
   AND EXISTS ${PROJECT_SOURCE_DIR}/cpp/humanoid_nbv/render/factory.cpp)
  foreach(_bench nbv_step nbv_landscape)
    add_executable(${_bench} ${_bench}.cpp)
    target_link_libraries(${_bench} PRIVATE hnbv::nbv hnbv::render hnbv::sensor hnbv::scene
                                            hnbv::grid hnbv::core)
  endforeach()
endif()

if(TARGET hnbv::render)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE hnbv::render hnbv::octomap_baseline)
endif()

# Information-gain metrics (issue 16): reference vs fast engine, agreement and speed.
if(TARGET hnbv::render AND TARGET hnbv::scene AND TARGET hnbv::sensor)
  add_executable(gain_bench gain_bench.cpp)
  target_link_libraries(gain_bench PRIVATE hnbv::render hnbv::sensor hnbv::scene hnbv::grid
                                           hnbv::core)
endif()
