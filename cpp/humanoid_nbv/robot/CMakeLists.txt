# The default HRP-2-like URDF is embedded into the library (hrp2Default() needs no path); the
# file itself ships in the Python package.
set(HNBV_HRP2_URDF ${PROJECT_SOURCE_DIR}/python/humanoid_nbv/data/hrp2_like.urdf)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HNBV_HRP2_URDF})
file(READ ${HNBV_HRP2_URDF} HNBV_HRP2_URDF_TEXT)
configure_file(hrp2_urdf.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/hrp2_urdf.cpp @ONLY)

hnbv_add_stage(robot
  SOURCES robot_model.cpp geometry.cpp mesh_bounds.cpp capsule_fit.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/hrp2_urdf.cpp
  DEPS hnbv::core hnbv::dep::urdfdom hnbv::dep::assimp hnbv::dep::eigen)
target_compile_definitions(hnbv_robot PRIVATE HNBV_HRP2_URDF_FILE_NAME="hrp2_like.urdf")
