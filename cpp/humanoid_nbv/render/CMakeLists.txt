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

# The fast gain engine's vectorised traversal (information_gain_simd.h): its own translation
# unit with the AVX-512 flags, called only where the CPU has them (runtime dispatch; the rest
# of the library targets baseline x86-64). No fused multiply-add: it must take the scalar
# traversal's decisions, term by term.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx512f -mavx512dq -mavx512vl" HNBV_CXX_HAS_AVX512)
target_sources(hnbv_render PRIVATE information_gain_avx512.cpp)
if(HNBV_CXX_HAS_AVX512 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(information_gain_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-ffp-contract=off;-Wno-uninitialized;-Wno-maybe-uninitialized")
  target_compile_definitions(hnbv_render PRIVATE HNBV_HAVE_AVX512_GAIN=1)
endif()
set_source_files_properties(information_gain.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
