hnbv_add_stage(grid SOURCES snapshot.cpp distance_field.cpp DEPS hnbv::core)
