#pragma once
// The hot path (paper §II-A, docs/design.md §9): N_uv and landmark pixels of a pose from one
// off-screen render of the VoxelFaceMesh with unique colours, ids counted with a stamp array.
#include <memory>
#include <mutex>
#include <vector>

#include "humanoid_nbv/render/gl_context.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "humanoid_nbv/render/voxel_face_mesh.h"

namespace hnbv {

namespace detail {
/// A GL context of one backend and size with GLVisibilityCounter's program compiled, its
/// uniforms located and its fixed state set up: what a counter renders with, and what the
/// per-thread cache keeps between counters (moved in and out whole). Deletes the program, if
/// any, with its context.
struct GLCounterTarget {
  std::unique_ptr<GLContext> context;
  unsigned int program = 0;
  int uLatticeToClip = -1, uEye = -1, uMargin = -1, uLinearStride = -1;

  GLCounterTarget() = default;
  // A moved-from target has no context: its destructor deletes nothing.
  GLCounterTarget(GLCounterTarget&&) noexcept = default;
  GLCounterTarget& operator=(GLCounterTarget&&) noexcept = default;
  ~GLCounterTarget();
};
}  // namespace detail

/// GL backend of VisibilityCounter. Builds the face mesh of `snapshot` once (snapshot and
/// landmarks are not kept), owns one GL context of the render size and uploads the mesh to it.
/// Its context (with the compiled program) outlives it: a counter destroyed on the thread where
/// its context is current leaves it to the next counter of the same backend and size built on
/// that thread (at most two per thread, destroyed with the thread; HNBV_GL_REUSE=0 turns this
/// off), so a planner rebuilt for every view does not start a context each time.
///
/// Rendering (GLSL 3.30, compatibility context): lattice-unit short vertices, 24-bit depth test
/// with per-pose near/far planes (RenderOptions; far clamped to the box). Exactness: llvmpipe
/// snaps vertices to 1/256 pixel, which alone made 3 % of random poses disagree with the ray
/// cast by a voxel seen through one pixel; so the vertex stage drops back faces exactly (eye
/// against the face plane) and grows every quad by 0.1 voxel, and the fragment stage keeps a
/// pixel only if the interpolated (unsnapped) in-plane coordinates of its centre fall on the
/// true rectangle (tolerance 2e-5 voxel, which closes cracks between quads) and computes the
/// id of the voxel under it (unknown rectangles: VoxelIds' affine numbering). Measured: 99 and
/// 100 of 100 house poses identical to the ray cast; the differing pixels lie within 1/4000
/// pixel of a face edge (ties). HNBV_GL_EXACT=0 turns the test off (for measurements only).
/// Per pose, 8³ blocks outside the frustum and block/direction groups facing away are not
/// submitted, and blocks go front to back so that the depth test rejects hidden fragments
/// early. Thread-safe (calls are serialised), but see GLContext about threads: for both cores
/// use processes (ParallelCounter in Python).
class GLVisibilityCounter : public VisibilityCounter {
 public:
  /// `intrinsics`: the full sensor intrinsics, rescaled to options' resolution.
  /// Throws std::invalid_argument on bad options/intrinsics/landmarks and std::runtime_error
  /// when the GL context cannot start.
  GLVisibilityCounter(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks,
                      const CameraIntrinsics& intrinsics, RenderOptions options = {},
                      GLBackend backend = defaultGLBackend());
  ~GLVisibilityCounter() override;

  VisibilityCounts count(const CameraPose& pose) override;
  const char* backendName() const override;
  IdImage renderIds(const CameraPose& pose) override;
  std::vector<std::int64_t> visibleUnknownIds(const CameraPose& pose) override;
  const VoxelIds& voxelIds() const override { return mesh_.ids; }

  const VoxelFaceMesh& mesh() const { return mesh_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const RenderOptions& options() const { return options_; }
  GLBackend backend() const { return target_.context->backend(); }
  /// GL vendor / renderer / version of the context.
  const std::string& renderer() const { return target_.context->renderer(); }
  /// Faces submitted to GL by the last render (after block culling).
  std::int64_t lastSubmittedFaces() const { return lastSubmittedFaces_; }
  /// GL contexts that counters destroyed on this thread left for the next ones (0 … 2).
  static std::size_t cachedContextsOnThisThread();

 private:
  /// Renders `pose`; returns the colour buffer (GLContext::readPixels layout) or nullptr when
  /// nothing of the box can be in view.
  const std::uint32_t* render(const CameraPose& pose);
  void tally(const std::uint32_t* pixels);

  CameraIntrinsics intrinsics_;
  RenderOptions options_;
  VoxelFaceMesh mesh_;
  detail::GLCounterTarget target_;
  /// Lattice units each quad grows by in its plane (the exact fragment test trims it back).
  static constexpr float kMargin = 0.1f;
  unsigned int vertexBuffer_ = 0, vertexArray_ = 0;
  bool exact_ = true;
  bool frontToBack_ = true;
  std::vector<std::pair<float, int>> order_;  // (squared distance, block) of visible blocks
  IdTally tally_;
  std::vector<int> firsts_, counts_;
  std::int64_t lastSubmittedFaces_ = 0;
  std::mutex mutex_;
};

}  // namespace hnbv
