hnbv_add_stage(sensor SOURCES ray_caster.cpp stereo.cpp DEPS hnbv::scene)
find_package(Threads REQUIRED)
target_link_libraries(hnbv_sensor PUBLIC Threads::Threads)
