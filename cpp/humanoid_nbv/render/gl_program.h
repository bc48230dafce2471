#pragma once
// Internal: what the GL renderers share (the visibility counter, gl_visibility_counter.h, and the
// textured stereo renderer, textured_stereo.h): the head → GL eye frame, the projection of a
// CameraIntrinsics image and the shader program build.
#include <Eigen/Core>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/render/gl_context.h"

namespace hnbv::detail {

using Matrix4dCol = Eigen::Matrix<double, 4, 4, Eigen::ColMajor>;

/// Head frame (x optical axis, y left, z up) → GL eye frame (x right, y up, looking along −z).
Eigen::Matrix3d headToEye();

/// Projection such that NDC x = 2u/W − 1 and NDC y = 1 − 2v/H for the image point (u, v) of
/// CameraIntrinsics::project: GL window pixel (i, j) has its centre at image point
/// (i + 0.5, H − j − 0.5), i.e. the window's row j is image row H − 1 − j. Depth range
/// [nearPlane, farPlane] (m along the optical axis).
Matrix4dCol glProjection(const CameraIntrinsics& k, double nearPlane, double farPlane);

/// The fixed-function state both renderers draw with, in the current context of `gl`: depth
/// test (less, cleared to 1), writes to depth and every colour channel, and no face culling,
/// dithering, blending or multisampling — each pixel holds exactly one fragment's colour (an id
/// or a texture value), never a mix. No culling: the visibility counter's vertex stage drops
/// back faces exactly (the rasteriser would decide from snapped positions and could drop an
/// almost edge-on front face), and user meshes need not be wound consistently.
void setOpaqueDepthState(const GLFunctions& gl);

/// Compiles and links a vertex + fragment shader pair in the current context of `gl`; throws
/// std::runtime_error naming `backend` and the compiler's or linker's log on failure.
unsigned compileProgram(const GLFunctions& gl, const char* backend, const char* vertexSource,
                        const char* fragmentSource);

}  // namespace hnbv::detail
