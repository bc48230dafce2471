hnbv_add_stage(nbv SOURCES parameters.cpp evaluation.cpp search.cpp landscape.cpp
               DEPS hnbv::render hnbv::grid hnbv::core hnbv::dep::nlopt)
