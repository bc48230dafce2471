#include "humanoid_nbv/render/gl_visibility_counter.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/render/gl_program.h"
#include "humanoid_nbv/render/view_geometry.h"

namespace hnbv {

namespace {

using detail::Matrix4dCol;

// Vertex stage: drops back faces exactly (the eye must lie on the free side of the quad's
// plane), grows each quad by `margin` lattice units in its plane, so that the rasteriser's
// sub-pixel vertex snapping (1/256 pixel in llvmpipe) cannot lose a pixel centre that the true
// rectangle covers, and passes on the in-plane coordinates in voxels from the rectangle's
// first voxel, the rectangle's extents, and how ids advance across it.
const char* kVertexShader = R"glsl(
#version 330
layout(location = 0) in ivec4 corner;  // lattice xyz, w = info (voxel_face_mesh.h)
layout(location = 1) in uint id;
uniform mat4 latticeToClip;
uniform vec3 eye;  // lattice units
uniform float margin;
uniform ivec3 linearStride;  // id step per voxel along x, y, z (unknown rectangles)
out vec2 square;  // voxels from the rectangle's corner, perspective-correct
flat out uint faceId;
flat out ivec2 extent;
flat out ivec2 stride;  // id steps along the two in-plane axes, 0 for a single-id quad
void main() {
  int info = corner.w;
  int d = info & 7;
  int a = d >> 1;
  int b = a == 0 ? 1 : (a == 1 ? 2 : 0);
  int c = a == 0 ? 2 : (a == 1 ? 0 : 1);
  ivec3 bits = ivec3((info >> 3) & 1, (info >> 4) & 1, (info >> 5) & 1);
  extent = ivec2(((info >> 7) & 15) + 1, ((info >> 11) & 15) + 1);
  stride = ((info >> 6) & 1) != 0 ? ivec2(linearStride[b], linearStride[c]) : ivec2(0);
  float plane = float(corner[a]);
  bool front = (d & 1) == 0 ? eye[a] > plane : eye[a] < plane;
  vec3 grow = margin * vec3(2 * bits - 1);
  grow[a] = 0.0;
  square = vec2(float(bits[b] * extent.x) + grow[b], float(bits[c] * extent.y) + grow[c]);
  faceId = id;
  gl_Position = front ? latticeToClip * vec4(vec3(corner.xyz) + grow, 1.0)
                      : vec4(2.0, 2.0, 2.0, 1.0);  // outside the clip volume: dropped
}
)glsl";

// Fragment stage: keeps the pixel only if its centre lies on the true rectangle (within
// 2e-5 voxel), from the interpolated plane coordinates (float, from unsnapped positions): the
// ray cast's own test; the voxel under the centre gives the id. Inside the tolerance band both
// faces of an edge may claim a pixel; the depth test keeps the nearer (or, coplanar, the first
// drawn).
const char* kFragmentShader = R"glsl(
#version 330
in vec2 square;
flat in uint faceId;
flat in ivec2 extent;
flat in ivec2 stride;
layout(location = 0) out uint colour;
void main() {
  // The tolerance closes cracks where two quads meet: their interpolations round
  // independently, so a centre on the shared edge could fall outside both.
  const float eps = 2e-5;
  if (any(lessThan(square, vec2(-eps))) || any(greaterThanEqual(square, vec2(extent) + eps)))
    discard;
  ivec2 cell = clamp(ivec2(floor(square)), ivec2(0), extent - 1);
  uint id = faceId + uint(cell.x * stride.x + cell.y * stride.y);
  colour = id;
}
)glsl";

/// HNBV_GL_EXACT=0 turns the exact per-fragment test off (plain rasterisation), to measure its
/// cost; default on.
bool exactFromEnv() {
  const char* env = std::getenv("HNBV_GL_EXACT");
  return !(env && std::string(env) == "0");
}

}  // namespace

namespace {

/// Contexts left by the counters destroyed on this thread, for the next counters built here
/// (at most kCachedTargets; destroyed with the thread). A planner is rebuilt for every view
/// (NbvPlanner): a fresh OSMesa context, its framebuffer and the shaders' compilation and
/// first JIT cost about 25 ms per build (BENCHMARKS.md "NBV worker pool").
constexpr std::size_t kCachedTargets = 2;
thread_local std::vector<detail::GLCounterTarget> tCachedTargets;

/// HNBV_GL_REUSE=0: every counter starts its own context (to measure what the cache saves).
bool reuseFromEnv() {
  const char* env = std::getenv("HNBV_GL_REUSE");
  return !(env && std::string(env) == "0");
}

/// A cached target of this thread for `backend` at width × height, or an empty one.
detail::GLCounterTarget takeCachedTarget(GLBackend backend, int width, int height) {
  if (!reuseFromEnv() || !glBackendDisabledReason(backend).empty()) return {};
  for (auto it = tCachedTargets.begin(); it != tCachedTargets.end(); ++it) {
    if (it->context->backend() == backend && it->context->width() == width &&
        it->context->height() == height && it->context->currentOnThisThread()) {
      detail::GLCounterTarget target = std::move(*it);
      tCachedTargets.erase(it);
      return target;
    }
  }
  return {};
}

}  // namespace

detail::GLCounterTarget::~GLCounterTarget() {
  if (!context || !program) return;
  try {
    context->makeCurrent();
    context->gl().glDeleteProgram(program);
  } catch (...) {  // the context goes away anyway
  }
}

GLVisibilityCounter::GLVisibilityCounter(const GridSnapshot& snapshot,
                                         const std::vector<Landmark>& landmarks,
                                         const CameraIntrinsics& intrinsics, RenderOptions options,
                                         GLBackend backend)
    : intrinsics_(options.renderIntrinsics(intrinsics)),
      options_(options),
      mesh_(snapshot, landmarks),
      // A context of this thread left by an earlier counter: its state is as set up below
      // then, its program compiled; only the mesh and the per-mesh uniforms are new.
      target_(takeCachedTarget(backend, intrinsics_.width, intrinsics_.height)) {
  exact_ = exactFromEnv();
  frontToBack_ =
      !(std::getenv("HNBV_GL_ORDER") && std::string(std::getenv("HNBV_GL_ORDER")) == "0");
  if (target_.context) {
    target_.context->makeCurrent();
  } else {
    target_.context = std::make_unique<GLContext>(backend, intrinsics_.width, intrinsics_.height);
    target_.context->makeCurrent();
    const GLFunctions& gl = target_.context->gl();
    gl.glViewport(0, 0, intrinsics_.width, intrinsics_.height);
    gl.glClearColor(0.f, 0.f, 0.f, 0.f);
    detail::setOpaqueDepthState(gl);
    target_.program = detail::compileProgram(gl, toString(backend), kVertexShader, kFragmentShader);
    gl.glUseProgram(target_.program);
    target_.uLatticeToClip = gl.glGetUniformLocation(target_.program, "latticeToClip");
    target_.uEye = gl.glGetUniformLocation(target_.program, "eye");
    target_.uMargin = gl.glGetUniformLocation(target_.program, "margin");
    target_.uLinearStride = gl.glGetUniformLocation(target_.program, "linearStride");
  }
  tally_.reset(&mesh_.ids);
  const GLFunctions& gl = target_.context->gl();
  gl.glUniform1f(target_.uMargin, exact_ ? kMargin : 0.0f);
  gl.glUniform3i(target_.uLinearStride, mesh_.dims.y() * mesh_.dims.z(), mesh_.dims.z(), 1);
  gl.glGenVertexArrays(1, &vertexArray_);
  gl.glBindVertexArray(vertexArray_);
  gl.glGenBuffers(1, &vertexBuffer_);
  gl.glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
  gl.glBufferData(GL_ARRAY_BUFFER,
                  static_cast<GLsizeiptr>(mesh_.vertices.size() * sizeof(VoxelFaceMesh::Vertex)),
                  mesh_.vertices.empty() ? nullptr : mesh_.vertices.data(), GL_STATIC_DRAW);
  gl.glEnableVertexAttribArray(0);
  gl.glVertexAttribIPointer(0, 4, GL_SHORT, sizeof(VoxelFaceMesh::Vertex), nullptr);
  gl.glEnableVertexAttribArray(1);
  gl.glVertexAttribIPointer(1, 1, GL_UNSIGNED_INT, sizeof(VoxelFaceMesh::Vertex),
                            reinterpret_cast<const void*>(offsetof(VoxelFaceMesh::Vertex, id)));
  const GLenum error = gl.glGetError();
  if (error != GL_NO_ERROR)
    throw std::runtime_error(concat(toString(backend), ": GL error 0x", std::hex, error,
                                    " while uploading the face mesh"));
  firsts_.reserve(mesh_.blocks.size() * VoxelFaceMesh::kDirections);
  counts_.reserve(mesh_.blocks.size() * VoxelFaceMesh::kDirections);
}

std::size_t GLVisibilityCounter::cachedContextsOnThisThread() { return tCachedTargets.size(); }

GLVisibilityCounter::~GLVisibilityCounter() {
  GLContext* context = target_.context.get();
  if (!context) return;
  try {
    context->makeCurrent();
    const GLFunctions& gl = context->gl();
    if (vertexBuffer_) gl.glDeleteBuffers(1, &vertexBuffer_);
    if (vertexArray_) {
      gl.glBindVertexArray(0);
      gl.glDeleteVertexArrays(1, &vertexArray_);
    }
    // Kept for the next counter of this thread when it could be made current here (EGL refuses
    // a context current in another thread) and nothing went wrong with it; otherwise it goes
    // away with its program (target_'s destructor).
    if (target_.program && reuseFromEnv() && gl.glGetError() == GL_NO_ERROR &&
        context->currentOnThisThread() && glBackendDisabledReason(context->backend()).empty()) {
      if (tCachedTargets.size() >= kCachedTargets) tCachedTargets.erase(tCachedTargets.begin());
      tCachedTargets.push_back(std::move(target_));
    }
  } catch (...) {  // the context goes away anyway
  }
}

const char* GLVisibilityCounter::backendName() const {
  return toString(target_.context->backend());
}

const std::uint32_t* GLVisibilityCounter::render(const CameraPose& pose) {
  const detail::ViewGeometry view =
      detail::makeViewGeometry(mesh_.origin, mesh_.resolution, mesh_.dims, pose, options_);
  lastSubmittedFaces_ = 0;
  if (view.empty || mesh_.blocks.empty()) return nullptr;
  target_.context->makeCurrent();
  const GLFunctions& gl = target_.context->gl();

  // Lattice → eye: p_eye = E·Rᵀ·(origin + r·g − C).
  const Eigen::Matrix3d er = detail::headToEye() * view.rotation.transpose();
  Matrix4dCol modelView = Matrix4dCol::Identity();
  modelView.topLeftCorner<3, 3>() = mesh_.resolution * er;
  modelView.topRightCorner<3, 1>() = er * (mesh_.origin - pose.position());
  const Matrix4dCol proj = detail::glProjection(intrinsics_, view.nearPlane, view.farPlane);

  // Frustum planes in lattice coordinates (Gribb–Hartmann): a block is skipped when its box
  // is wholly outside one plane.
  const Matrix4dCol clip = proj * modelView;
  Eigen::Vector4d planes[6];
  for (int a = 0; a < 3; ++a) {
    planes[2 * a] = (clip.row(3) + clip.row(a)).transpose();
    planes[2 * a + 1] = (clip.row(3) - clip.row(a)).transpose();
  }
  firsts_.clear();
  counts_.clear();
  order_.clear();
  const Eigen::Vector3d& eye = view.eye;
  for (std::size_t n = 0; n < mesh_.blocks.size(); ++n) {
    const VoxelFaceMesh::Block& b = mesh_.blocks[n];
    bool outside = false;
    for (const Eigen::Vector4d& p : planes) {
      const double x = p.x() > 0 ? b.hi[0] : b.lo[0];
      const double y = p.y() > 0 ? b.hi[1] : b.lo[1];
      const double z = p.z() > 0 ? b.hi[2] : b.lo[2];
      if (p.x() * x + p.y() * y + p.z() * z + p.w() < 0.0) {
        outside = true;
        break;
      }
    }
    if (outside) continue;
    double d2 = 0.0;  // squared distance from the eye to the block's box
    for (int a = 0; a < 3; ++a) {
      const double gap = std::max({b.lo[a] - eye[a], eye[a] - b.hi[a], 0.0});
      d2 += gap * gap;
    }
    order_.emplace_back(static_cast<float>(d2), static_cast<int>(n));
  }
  // Front to back: the depth test then rejects hidden fragments before they are shaded.
  if (frontToBack_) std::sort(order_.begin(), order_.end());
  for (const auto& entry : order_) {
    const VoxelFaceMesh::Block& b = mesh_.blocks[entry.second];
    for (int d = 0; d < VoxelFaceMesh::kDirections; ++d) {
      const int first = b.first[d], n = b.first[d + 1] - first;
      if (n == 0) continue;
      // Faces of direction +a lie on planes lo+1 … hi and face the eye only if it is beyond
      // the lowest; faces −a lie on lo … hi−1.
      const int a = d / 2;
      if (d % 2 == 0 ? eye[a] <= b.lo[a] + 1 : eye[a] >= b.hi[a] - 1) continue;
      if (!firsts_.empty() && firsts_.back() + counts_.back() == first) {
        counts_.back() += n;  // contiguous with the previous group: one draw range
      } else {
        firsts_.push_back(first);
        counts_.push_back(n);
      }
      lastSubmittedFaces_ += n / 4;
    }
  }

  const GLuint zero[4] = {0, 0, 0, 0};
  gl.glClearBufferuiv(GL_COLOR, 0, zero);
  gl.glClear(GL_DEPTH_BUFFER_BIT);
  if (!firsts_.empty()) {
    const Eigen::Matrix4f clipF = clip.cast<float>();
    gl.glUniformMatrix4fv(target_.uLatticeToClip, 1, GL_FALSE, clipF.data());
    const Eigen::Vector3f eyeF = view.eye.cast<float>();
    gl.glUniform3f(target_.uEye, eyeF.x(), eyeF.y(), eyeF.z());
    gl.glMultiDrawArrays(GL_QUADS, firsts_.data(), counts_.data(),
                         static_cast<GLsizei>(firsts_.size()));
  }
  return target_.context->readPixels();
}

void GLVisibilityCounter::tally(const std::uint32_t* pixels) {
  tally_.begin();
  if (!pixels) return;
  const std::size_t n = static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height;
  // Runs of equal ids (a face covers neighbouring pixels, the background is 0): one stamp
  // check per run; the same counts as add() per pixel.
  std::uint32_t id = n > 0 ? pixels[0] : 0u;
  std::size_t start = 0;
  for (std::size_t i = 1; i < n; ++i) {
    if (pixels[i] == id) continue;
    tally_.addRun(id, static_cast<std::int64_t>(i - start));
    id = pixels[i];
    start = i;
  }
  tally_.addRun(id, static_cast<std::int64_t>(n - start));
}

VisibilityCounts GLVisibilityCounter::count(const CameraPose& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  tally(render(pose));
  return tally_.result();
}

std::vector<std::int64_t> GLVisibilityCounter::visibleUnknownIds(const CameraPose& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  tally(render(pose));
  return tally_.visibleUnknownIds();
}

IdImage GLVisibilityCounter::renderIds(const CameraPose& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint32_t* pixels = render(pose);
  IdImage image;
  image.width = intrinsics_.width;
  image.height = intrinsics_.height;
  image.ids.assign(static_cast<std::size_t>(image.width) * image.height, 0u);
  if (pixels) {
    for (int v = 0; v < image.height; ++v)  // GL rows are bottom-up
      std::memcpy(&image.ids[static_cast<std::size_t>(v) * image.width],
                  pixels + static_cast<std::size_t>(image.height - 1 - v) * image.width,
                  sizeof(std::uint32_t) * image.width);
  }
  return image;
}

}  // namespace hnbv
