hnbv_add_stage(modeling SOURCES session.cpp view_planner.cpp records.cpp
               DEPS hnbv::registration hnbv::posture hnbv::robot hnbv::nbv hnbv::render hnbv::grid hnbv::sensor
                    hnbv::scene hnbv::core)
