#include "humanoid_nbv/render/gl_program.h"

#include <stdexcept>

#include "humanoid_nbv/core/check.h"

namespace hnbv::detail {

Eigen::Matrix3d headToEye() {
  Eigen::Matrix3d e;
  e << 0, -1, 0,  //
      0, 0, 1,    //
      -1, 0, 0;
  return e;
}

Matrix4dCol glProjection(const CameraIntrinsics& k, double n, double f) {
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

void setOpaqueDepthState(const GLFunctions& gl) {
  gl.glClearDepth(1.0);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LESS);
  gl.glDepthMask(GL_TRUE);
  gl.glDisable(GL_CULL_FACE);
  gl.glDisable(GL_DITHER);
  gl.glDisable(GL_BLEND);
  gl.glDisable(GL_MULTISAMPLE);
  gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

unsigned compileProgram(const GLFunctions& gl, const char* backend, const char* vertexSource,
                        const char* fragmentSource) {
  auto compile = [&](GLenum type, const char* source, const char* what) {
    const GLuint shader = gl.glCreateShader(type);
    gl.glShaderSource(shader, 1, &source, nullptr);
    gl.glCompileShader(shader);
    GLint ok = 0;
    gl.glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {0};
      gl.glGetShaderInfoLog(shader, sizeof(log) - 1, nullptr, log);
      gl.glDeleteShader(shader);
      throw std::runtime_error(concat(backend, ": the ", what, " shader does not compile: ", log));
    }
    return shader;
  };
  const GLuint vs = compile(GL_VERTEX_SHADER, vertexSource, "vertex");
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragmentSource, "fragment");
  const GLuint program = gl.glCreateProgram();
  gl.glAttachShader(program, vs);
  gl.glAttachShader(program, fs);
  gl.glLinkProgram(program);
  gl.glDeleteShader(vs);
  gl.glDeleteShader(fs);
  GLint ok = 0;
  gl.glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {0};
    gl.glGetProgramInfoLog(program, sizeof(log) - 1, nullptr, log);
    gl.glDeleteProgram(program);
    throw std::runtime_error(concat(backend, ": the shader program does not link: ", log));
  }
  return program;
}

}  // namespace hnbv::detail
