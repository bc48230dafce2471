# The visibility counter. GL functions are loaded per context through OSMesaGetProcAddress /
# eglGetProcAddress (gl_context.h), so neither libGL nor libOpenGL is linked: only the context
# libraries, whichever were found (at least one: cmake/Dependencies.cmake).
set(_render_deps hnbv::grid)
set(_render_defs)
if(HNBV_HAVE_OSMESA)
  list(APPEND _render_deps hnbv::dep::osmesa)
  list(APPEND _render_defs HNBV_HAVE_OSMESA=1)
endif()
if(HNBV_WITH_EGL)
  list(APPEND _render_deps hnbv::dep::egl)
  list(APPEND _render_defs HNBV_HAVE_EGL=1)
endif()
hnbv_add_stage(render
  SOURCES visibility_counter.cpp gl_context.cpp voxel_face_mesh.cpp gl_visibility_counter.cpp
          raycast_visibility_counter.cpp factory.cpp information_gain.cpp gl_program.cpp
          textured_stereo.cpp
  DEPS ${_render_deps})
target_compile_definitions(hnbv_render PRIVATE ${_render_defs})
