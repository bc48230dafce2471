#pragma once
// Textured stereo renders (issue 17, the registration stage's real-image path): the scene object
// painted with a procedural solid texture, rendered through the same off-screen GL contexts as the
// visibility counter (GLContext: OSMesa or EGL) as the left and right images of the stereo
// sensor, for a feature detector to find and match features in.
#include <cstdint>
#include <memory>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/render/gl_context.h"
#include "humanoid_nbv/scene/scene.h"

namespace hnbv {

/// An 8-bit grey image, rows top-down (row v is image row v: pixel (u, v) covers the image
/// points [u, u + 1) × [v, v + 1), CameraIntrinsics' convention).
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< height·width, row-major
  std::uint8_t at(int u, int v) const { return pixels[std::size_t(v) * std::size_t(width) + u]; }
};

/// The procedural texture of the object: a solid (3-D) texture, so that every surface of any
/// mesh is painted without texture coordinates and a surface point has the same grey in every
/// view. Two octaves of random grey cubes: cubes of edge `cell` (m) and of 0.4·cell, each cube's
/// grey a hash of its integer coordinates and the seed, grey = 0.65·coarse + 0.35·fine, mapped
/// to 20..250; the cube lattice is turned by a rotation and shifted by an offset drawn from the
/// seed, so that no face of an axis-aligned mesh lies along cube faces. Deterministic for a seed
/// (the same seed paints the same object on OSMesa and EGL alike).
struct SurfaceTexture {
  std::uint64_t seed = 1;
  double cell = 0.03;  ///< m, > 0
};

/// Intensities the renderer writes that are not the texture: nothing hit (sky) and the ground
/// plane z = 0 and the occluding obstacles (flat: no features of their own but their outlines).
inline constexpr std::uint8_t kSkyGray = 0;
inline constexpr std::uint8_t kFlatGray = 90;

struct StereoImages {
  GrayImage left, right;
};

/// Renders the scene (object textured; ground and occluding obstacles flat grey) from a camera
/// pose, and the stereo pair of the sensor: the left (reference) camera at the pose, the right one
/// `baseline` m along the head's −y axis (to its right), same rotation and intrinsics (a rectified
/// pair: a point's rows agree and its disparity u_left − u_right is f·b/Z). Each image is rendered
/// at 2×2 the resolution and averaged down (anti-aliasing: the fine cubes of a far surface would
/// otherwise alias). Depth range [0.05 m, 200 m].
///
/// Threads: one GLContext (GLContext's rules: one thread at a time; with EGL the thread that
/// created it). Not copyable. Throws std::runtime_error when the context cannot be created or the
/// shaders do not compile, std::invalid_argument on a bad texture or intrinsics.
class TexturedStereoRenderer {
 public:
  TexturedStereoRenderer(const Scene& scene, const CameraIntrinsics& intrinsics,
                         const SurfaceTexture& texture, GLBackend backend);
  ~TexturedStereoRenderer();
  TexturedStereoRenderer(const TexturedStereoRenderer&) = delete;
  TexturedStereoRenderer& operator=(const TexturedStereoRenderer&) = delete;

  /// The image of a camera at `pose` (head-to-world, CameraPose's frames).
  GrayImage render(const CameraPose& pose);
  /// The left image at `pose` and the right image `baseline` (m, > 0) to its right.
  StereoImages renderStereo(const CameraPose& pose, double baseline);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const char* backendName() const;

 private:
  CameraIntrinsics intrinsics_;
  SurfaceTexture texture_;
  std::unique_ptr<GLContext> context_;
  unsigned program_ = 0, vertexArray_ = 0, vertexBuffer_ = 0;
  int objectVertices_ = 0, flatVertices_ = 0;  // draw ranges: object first, then flat
  int uWorldToClip_ = -1, uFlat_ = -1;
};

}  // namespace hnbv
