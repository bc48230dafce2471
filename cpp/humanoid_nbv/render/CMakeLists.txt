hnbv_add_stage(render SOURCES visibility_counter.cpp DEPS hnbv::grid)
