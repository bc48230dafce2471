hnbv_add_stage(grid SOURCES snapshot.cpp distance_field.cpp occupancy_grid.cpp ground_truth.cpp
               landmark_picking.cpp observable_surface.cpp
               silence_streams.cpp
               DEPS hnbv::core hnbv::scene hnbv::sensor hnbv::dep::octomap)
