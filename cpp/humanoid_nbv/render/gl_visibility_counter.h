#pragma once
// The hot path (paper §II-A, design.md §9): N_uv and landmark pixels of a pose from one
// off-screen render of the VoxelFaceMesh with unique colours, ids counted with a stamp array.
#include <memory>
#include <mutex>
#include <vector>

#include "humanoid_nbv/render/gl_context.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "humanoid_nbv/render/voxel_face_mesh.h"

namespace hnbv {

/// GL backend of VisibilityCounter. Builds the face mesh of `snapshot` once (snapshot and
/// landmarks are not kept), owns one GL context of the render size and uploads the mesh to it.
///
/// Rendering: lattice-unit short vertices, flat RGBA8 id colours, depth test (24 bits, near
/// and far planes per pose: RenderOptions, far clamped to the box), back faces culled, no
/// dithering/blending/multisampling, so every pixel holds exactly the id of the face whose
/// interior covers its centre. Per pose, 8³ blocks outside the frustum and block/direction
/// groups facing away are not submitted. Thread-safe (calls are serialised), but see
/// GLContext about threads: for both cores use processes (ParallelCounter in Python).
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
  GLBackend backend() const { return context_->backend(); }
  /// GL vendor / renderer / version of the context.
  const std::string& renderer() const { return context_->renderer(); }
  /// Faces submitted to GL by the last render (after block culling).
  std::int64_t lastSubmittedFaces() const { return lastSubmittedFaces_; }

 private:
  /// Renders `pose`; returns the colour buffer (GLContext::readPixels layout) or nullptr when
  /// nothing of the box can be in view.
  const std::uint32_t* render(const CameraPose& pose);
  void tally(const std::uint32_t* pixels);

  CameraIntrinsics intrinsics_;
  RenderOptions options_;
  VoxelFaceMesh mesh_;
  std::unique_ptr<GLContext> context_;
  unsigned int vertexBuffer_ = 0;
  IdTally tally_;
  std::vector<int> firsts_, counts_;
  std::int64_t lastSubmittedFaces_ = 0;
  std::mutex mutex_;
};

}  // namespace hnbv
