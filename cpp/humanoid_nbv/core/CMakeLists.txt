hnbv_add_stage(core SOURCES pose.cpp DEPS hnbv::dep::eigen)
