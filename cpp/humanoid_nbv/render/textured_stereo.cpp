#include "humanoid_nbv/render/textured_stereo.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/render/gl_program.h"

namespace hnbv {

namespace {

constexpr int kSupersample = 2;  // per axis (render() averages 2×2)
constexpr double kNear = 0.05, kFar = 200.0;
constexpr double kGroundHalfSize = 150.0;  // m around the object's centre

const char* kVertexShader = R"glsl(
#version 330
layout(location = 0) in vec3 position;  // world, m
uniform mat4 worldToClip;
out vec3 world;
void main() {
  world = position;
  gl_Position = worldToClip * vec4(position, 1.0);
}
)glsl";

// The solid texture of SurfaceTexture (textured_stereo.h). Cube coordinates are shifted by 2^20
// so that they are positive before the conversion to uint (±12 km at the finest 1.2 cm cubes).
const char* kFragmentShader = R"glsl(
#version 330
in vec3 world;
uniform int flatGray;  // > 0: this grey, no texture (ground, obstacles)
uniform mat3 textureRotation;
uniform vec3 textureOffset;
uniform float cell;
uniform int seed;
layout(location = 0) out uint colour;
uint mixBits(uint h) {
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}
float cubeGray(vec3 p, float edge, uint s) {
  uvec3 c = uvec3(ivec3(floor(p / edge)) + ivec3(1048576));
  uint h = mixBits(c.x * 0x8da6b343u ^ mixBits(c.y * 0xd8163841u ^ mixBits(c.z * 0xcb1ab31fu ^ s)));
  return float(h & 0xffffu) / 65535.0;
}
void main() {
  if (flatGray > 0) {
    colour = uint(flatGray);
    return;
  }
  vec3 p = textureRotation * world + textureOffset;
  uint s = uint(seed);
  float g = 0.65 * cubeGray(p, cell, s) + 0.35 * cubeGray(p, 0.4 * cell, s ^ 0x9e3779b9u);
  colour = uint(20.0 + 230.0 * g + 0.5);
}
)glsl";

void appendTriangles(std::vector<float>& out, const TriangleMesh& mesh) {
  for (int f = 0; f < mesh.numFaces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d p = mesh.corner(f, c);
      out.push_back(float(p.x()));
      out.push_back(float(p.y()));
      out.push_back(float(p.z()));
    }
}

}  // namespace

TexturedStereoRenderer::TexturedStereoRenderer(const Scene& scene,
                                               const CameraIntrinsics& intrinsics,
                                               const SurfaceTexture& texture, GLBackend backend)
    : intrinsics_(intrinsics), texture_(texture) {
  intrinsics_.validate();
  requireArg(std::isfinite(texture.cell) && texture.cell > 0,
             "texture cell must be a positive length (m), got ", texture.cell);
  scene.validate();
  context_ = std::make_unique<GLContext>(backend, kSupersample * intrinsics_.width,
                                         kSupersample * intrinsics_.height);
  context_->makeCurrent();
  const GLFunctions& gl = context_->gl();
  gl.glViewport(0, 0, context_->width(), context_->height());
  detail::setOpaqueDepthState(gl);
  program_ = detail::compileProgram(gl, toString(backend), kVertexShader, kFragmentShader);
  gl.glUseProgram(program_);
  uWorldToClip_ = gl.glGetUniformLocation(program_, "worldToClip");
  uFlat_ = gl.glGetUniformLocation(program_, "flatGray");

  // The texture lattice's rotation (a uniform random unit quaternion, Shoemake) and offset.
  std::mt19937_64 rng(texture.seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double a = u01(rng), b = u01(rng), c = u01(rng);
  const Eigen::Quaterniond q(
      std::sqrt(a) * std::cos(2 * kPi * c), std::sqrt(1 - a) * std::sin(2 * kPi * b),
      std::sqrt(1 - a) * std::cos(2 * kPi * b), std::sqrt(a) * std::sin(2 * kPi * c));
  const Eigen::Matrix3f rotation = q.normalized().toRotationMatrix().cast<float>();
  const Eigen::Vector3f offset(float(texture.cell * u01(rng)), float(texture.cell * u01(rng)),
                               float(texture.cell * u01(rng)));
  gl.glUniformMatrix3fv(gl.glGetUniformLocation(program_, "textureRotation"), 1, GL_FALSE,
                        rotation.data());
  gl.glUniform3f(gl.glGetUniformLocation(program_, "textureOffset"), offset.x(), offset.y(),
                 offset.z());
  gl.glUniform1f(gl.glGetUniformLocation(program_, "cell"), float(texture.cell));
  gl.glUniform1i(
      gl.glGetUniformLocation(program_, "seed"),
      static_cast<GLint>(static_cast<std::uint32_t>(texture.seed ^ (texture.seed >> 32))));

  // Object triangles, then the flat ones: the ground (a square around the object) and the
  // occluding obstacles.
  std::vector<float> vertices;
  appendTriangles(vertices, scene.object);
  objectVertices_ = int(vertices.size() / 3);
  const Eigen::Vector3d centre = scene.objectBounds().center();
  const double h = kGroundHalfSize;
  TriangleMesh ground;
  ground.vertices.resize(4, 3);
  ground.vertices << centre.x() - h, centre.y() - h, 0, centre.x() + h, centre.y() - h, 0,
      centre.x() + h, centre.y() + h, 0, centre.x() - h, centre.y() + h, 0;
  ground.faces.resize(2, 3);
  ground.faces << 0, 1, 2, 0, 2, 3;
  appendTriangles(vertices, ground);
  for (const ObstacleBox& o : scene.obstacles)
    if (o.occludesView) appendTriangles(vertices, TriangleMesh::box(o.box));
  flatVertices_ = int(vertices.size() / 3) - objectVertices_;

  gl.glGenVertexArrays(1, &vertexArray_);
  gl.glBindVertexArray(vertexArray_);
  gl.glGenBuffers(1, &vertexBuffer_);
  gl.glBindBuffer(GL_ARRAY_BUFFER, vertexBuffer_);
  gl.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                  vertices.data(), GL_STATIC_DRAW);
  gl.glEnableVertexAttribArray(0);
  gl.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  const GLenum error = gl.glGetError();
  if (error != GL_NO_ERROR)
    throw std::runtime_error(concat(toString(backend), ": GL error 0x", std::hex, error,
                                    " while setting up the textured renderer"));
}

TexturedStereoRenderer::~TexturedStereoRenderer() {
  if (context_ && vertexBuffer_) {
    try {
      context_->makeCurrent();
      context_->gl().glDeleteBuffers(1, &vertexBuffer_);
      context_->gl().glDeleteVertexArrays(1, &vertexArray_);
      context_->gl().glDeleteProgram(program_);
    } catch (...) {  // the context goes away anyway
    }
  }
}

const char* TexturedStereoRenderer::backendName() const { return toString(context_->backend()); }

GrayImage TexturedStereoRenderer::render(const CameraPose& pose) {
  context_->makeCurrent();
  const GLFunctions& gl = context_->gl();
  const CameraIntrinsics big =
      intrinsics_.scaled(kSupersample * intrinsics_.width, kSupersample * intrinsics_.height);
  // World → eye: p_eye = E·Rᵀ·(p − C).
  const Eigen::Matrix3d er = detail::headToEye() * pose.rotation().transpose();
  detail::Matrix4dCol modelView = detail::Matrix4dCol::Identity();
  modelView.topLeftCorner<3, 3>() = er;
  modelView.topRightCorner<3, 1>() = -er * pose.position();
  const Eigen::Matrix4f clip = (detail::glProjection(big, kNear, kFar) * modelView).cast<float>();
  const GLuint zero[4] = {0, 0, 0, 0};
  gl.glClearBufferuiv(GL_COLOR, 0, zero);
  gl.glClear(GL_DEPTH_BUFFER_BIT);
  gl.glUseProgram(program_);
  gl.glBindVertexArray(vertexArray_);
  gl.glUniformMatrix4fv(uWorldToClip_, 1, GL_FALSE, clip.data());
  gl.glUniform1i(uFlat_, 0);
  if (objectVertices_ > 0) gl.glDrawArrays(GL_TRIANGLES, 0, objectVertices_);
  gl.glUniform1i(uFlat_, kFlatGray);
  if (flatVertices_ > 0) gl.glDrawArrays(GL_TRIANGLES, objectVertices_, flatVertices_);
  const std::uint32_t* pixels = context_->readPixels();

  GrayImage image;
  image.width = intrinsics_.width;
  image.height = intrinsics_.height;
  image.pixels.assign(std::size_t(image.width) * std::size_t(image.height), 0);
  const int W = context_->width(), H = context_->height();
  for (int v = 0; v < image.height; ++v) {
    // Image rows 2v and 2v + 1 of the big render are GL rows H − 1 − 2v and H − 2 − 2v.
    const std::uint32_t* r0 = pixels + std::size_t(H - 1 - kSupersample * v) * std::size_t(W);
    const std::uint32_t* r1 = r0 - W;
    for (int u = 0; u < image.width; ++u) {
      const int i = kSupersample * u;
      const std::uint32_t sum = r0[i] + r0[i + 1] + r1[i] + r1[i + 1];
      image.pixels[std::size_t(v) * std::size_t(image.width) + u] =
          static_cast<std::uint8_t>((sum + 2) / 4);
    }
  }
  return image;
}

StereoImages TexturedStereoRenderer::renderStereo(const CameraPose& pose, double baseline) {
  requireArg(std::isfinite(baseline) && baseline > 0, "stereo baseline must be positive (m), got ",
             baseline);
  StereoImages out;
  out.left = render(pose);
  const Eigen::Vector3d right =
      pose.position() + pose.rotation() * Eigen::Vector3d(0, -baseline, 0);
  out.right = render(CameraPose::fromRotation(right, pose.rotation()));
  return out;
}

}  // namespace hnbv
