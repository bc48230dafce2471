#include "humanoid_nbv/render/gl_visibility_counter.h"

#include <cstring>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/render/view_geometry.h"

namespace hnbv {

namespace {

using Matrix4dCol = Eigen::Matrix<double, 4, 4, Eigen::ColMajor>;

/// Head frame (x optical axis, y left, z up) → GL eye frame (x right, y up, looking along −z).
Eigen::Matrix3d headToEye() {
  Eigen::Matrix3d e;
  e << 0, -1, 0,  //
      0, 0, 1,    //
      -1, 0, 0;
  return e;
}

/// Projection such that NDC x = 2u/W − 1 and NDC y = 1 − 2v/H for the image point (u, v) of
/// CameraIntrinsics::project: GL window pixel (i, j) has its centre at image point
/// (i + 0.5, H − j − 0.5), i.e. the window's row j is image row H − 1 − j.
Matrix4dCol projection(const CameraIntrinsics& k, double n, double f) {
  const double W = k.width, H = k.height;
  Matrix4dCol p = Matrix4dCol::Zero();
  p(0, 0) = 2.0 * k.fx / W;
  p(0, 2) = 1.0 - 2.0 * k.cx / W;
  p(1, 1) = 2.0 * k.fy / H;
  p(1, 2) = 2.0 * k.cy / H - 1.0;
  p(2, 2) = -(f + n) / (f - n);
  p(2, 3) = -2.0 * f * n / (f - n);
  p(3, 2) = -1.0;
  return p;
}

}  // namespace

GLVisibilityCounter::GLVisibilityCounter(const GridSnapshot& snapshot,
                                         const std::vector<Landmark>& landmarks,
                                         const CameraIntrinsics& intrinsics, RenderOptions options,
                                         GLBackend backend)
    : intrinsics_(options.renderIntrinsics(intrinsics)),
      options_(options),
      mesh_(snapshot, landmarks) {
  context_ = std::make_unique<GLContext>(backend, intrinsics_.width, intrinsics_.height);
  tally_.reset(&mesh_.ids);
  context_->makeCurrent();
  const GLFunctions& gl = context_->gl();
  gl.glViewport(0, 0, intrinsics_.width, intrinsics_.height);
  gl.glClearColor(0.f, 0.f, 0.f, 0.f);
  gl.glClearDepth(1.0);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LESS);
  gl.glDepthMask(GL_TRUE);
  gl.glEnable(GL_CULL_FACE);
  gl.glCullFace(GL_BACK);
  gl.glFrontFace(GL_CCW);
  gl.glDisable(GL_DITHER);
  gl.glDisable(GL_BLEND);
  gl.glDisable(GL_LIGHTING);
  gl.glDisable(GL_MULTISAMPLE);
  gl.glShadeModel(GL_FLAT);
  gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  gl.glGenBuffers(1, &vertexBuffer_);
  gl.glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
  gl.glBufferData(GL_ARRAY_BUFFER,
                  static_cast<GLsizeiptr>(mesh_.vertices.size() * sizeof(VoxelFaceMesh::Vertex)),
                  mesh_.vertices.empty() ? nullptr : mesh_.vertices.data(), GL_STATIC_DRAW);
  gl.glEnableClientState(GL_VERTEX_ARRAY);
  gl.glEnableClientState(GL_COLOR_ARRAY);
  gl.glVertexPointer(3, GL_SHORT, sizeof(VoxelFaceMesh::Vertex), nullptr);
  gl.glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(VoxelFaceMesh::Vertex),
                    reinterpret_cast<const void*>(offsetof(VoxelFaceMesh::Vertex, id)));
  const GLenum error = gl.glGetError();
  if (error != GL_NO_ERROR)
    throw std::runtime_error(concat(toString(backend), ": GL error 0x", std::hex, error,
                                    " while uploading the face mesh"));
  firsts_.reserve(mesh_.blocks.size() * VoxelFaceMesh::kDirections);
  counts_.reserve(mesh_.blocks.size() * VoxelFaceMesh::kDirections);
}

GLVisibilityCounter::~GLVisibilityCounter() {
  if (context_ && vertexBuffer_) {
    try {
      context_->makeCurrent();
      context_->gl().glDeleteBuffers(1, &vertexBuffer_);
    } catch (...) {  // the context goes away anyway
    }
  }
}

const char* GLVisibilityCounter::backendName() const { return toString(context_->backend()); }

const std::uint32_t* GLVisibilityCounter::render(const CameraPose& pose) {
  const detail::ViewGeometry view =
      detail::makeViewGeometry(mesh_.origin, mesh_.resolution, mesh_.dims, pose, options_);
  lastSubmittedFaces_ = 0;
  if (view.empty || mesh_.blocks.empty()) return nullptr;
  context_->makeCurrent();
  const GLFunctions& gl = context_->gl();

  // Lattice → eye: p_eye = E·Rᵀ·(origin + r·g − C).
  const Eigen::Matrix3d er = headToEye() * view.rotation.transpose();
  Matrix4dCol modelView = Matrix4dCol::Identity();
  modelView.topLeftCorner<3, 3>() = mesh_.resolution * er;
  modelView.topRightCorner<3, 1>() = er * (mesh_.origin - pose.position());
  const Matrix4dCol proj = projection(intrinsics_, view.nearPlane, view.farPlane);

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
  const Eigen::Vector3d& eye = view.eye;
  for (const VoxelFaceMesh::Block& b : mesh_.blocks) {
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

  gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!firsts_.empty()) {
    gl.glMatrixMode(GL_PROJECTION);
    gl.glLoadMatrixd(proj.data());
    gl.glMatrixMode(GL_MODELVIEW);
    gl.glLoadMatrixd(modelView.data());
    gl.glMultiDrawArrays(GL_QUADS, firsts_.data(), counts_.data(),
                         static_cast<GLsizei>(firsts_.size()));
  }
  return context_->readPixels();
}

void GLVisibilityCounter::tally(const std::uint32_t* pixels) {
  tally_.begin();
  if (!pixels) return;
  const std::size_t n = static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height;
  for (std::size_t i = 0; i < n; ++i) tally_.add(pixels[i]);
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
