hnbv_add_stage(nbv SOURCES parameters.cpp evaluation.cpp search.cpp landscape.cpp
               start_patterns.cpp planner.cpp parallel_starts.cpp
               coarse_to_fine.cpp
               DEPS hnbv::render hnbv::grid hnbv::core hnbv::dep::nlopt)
