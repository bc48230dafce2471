hnbv_add_stage(registration SOURCES registration_options.cpp odometry.cpp rigid_ransac.cpp
               landmark_tracks.cpp model_quality.cpp view_registration.cpp
               DEPS hnbv::nbv hnbv::grid hnbv::sensor hnbv::scene hnbv::core)
