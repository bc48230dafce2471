hnbv_add_stage(registration SOURCES registration_options.cpp odometry.cpp rigid_ransac.cpp
               landmark_tracks.cpp model_quality.cpp view_registration.cpp stereo_features.cpp
               DEPS hnbv::nbv hnbv::render hnbv::grid hnbv::sensor hnbv::scene hnbv::core)
# OpenCV (the feature path) only inside the stage's sources: its headers are not part of the
# stage's interface, so it is linked privately.
target_link_libraries(hnbv_registration PRIVATE hnbv::dep::opencv)
