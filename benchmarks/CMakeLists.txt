# C++ benchmark programs (HNBV_BUILD_BENCHMARKS=ON); each guarded by the stage it needs.
if(TARGET hnbv::grid)
  add_executable(carve_benchmark carve_benchmark.cpp)
  target_link_libraries(carve_benchmark PRIVATE hnbv::grid)
endif()
if(TARGET hnbv::render)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE hnbv::render)
endif()
