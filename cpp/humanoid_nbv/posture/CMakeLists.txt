hnbv_add_stage(posture
  SOURCES posture_problem.cpp posture_generator.cpp
  DEPS hnbv::robot hnbv::grid hnbv::dep::ipopt)
