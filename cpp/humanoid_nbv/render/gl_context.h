#pragma once
// Off-screen OpenGL contexts for the visibility renderer: OSMesa (the default) or EGL on Mesa's
// surfaceless platform (llvmpipe; or a GPU's EGL device where one exists), chosen at run time.
//
// Symbol resolution: libOSMesa exports its own gl* entry points and so does glvnd's libOpenGL;
// linking both and calling gl* directly would bind every call to whichever library the dynamic
// linker saw first. Nothing here calls a gl* symbol directly: each context loads the ~40 GL
// functions it uses into its own GLFunctions table through OSMesaGetProcAddress or
// eglGetProcAddress, so the two backends coexist in one library (and one process). Both Mesa
// backends dispatch through the same libglapi, so a context must be current on the calling
// thread before its table is used: GLContext::makeCurrent() does that, skipping the call when
// this context is already current on this thread.
#define GL_GLEXT_PROTOTYPES 1  // prototypes only feed decltype below; no gl* symbol is linked
#include <GL/gl.h>
#include <GL/glext.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace hnbv {

enum class GLBackend { OSMesa, EGL };

const char* toString(GLBackend backend);
/// "osmesa" or "egl" (case-insensitive) → backend; anything else → std::invalid_argument.
GLBackend parseGLBackend(const std::string& name);
/// Whether the backend was compiled in (HNBV_HAVE_OSMESA / HNBV_HAVE_EGL).
bool isGLBackendCompiled(GLBackend backend);

/// Switches `backend` off for the rest of the process (or until enableGLBackend): a GLContext of
/// it then throws std::runtime_error "<name> disabled: <why>", and defaultGLBackend() skips it.
/// The Python package does this for a backend whose driver failed (or crashed) a probe in a
/// child process (humanoid_nbv.render.isolate_gl); tests use it to take the "no GL" paths.
/// Thread-safe.
void disableGLBackend(GLBackend backend, const std::string& why);
/// Undoes disableGLBackend (tests). Thread-safe.
void enableGLBackend(GLBackend backend);
/// Why `backend` is switched off ("" when it is not).
std::string glBackendDisabledReason(GLBackend backend);

/// The backend named by the environment variable HNBV_GL ("osmesa" | "egl"). Unset or empty:
/// OSMesa if it is compiled in and a context starts, else EGL (the probe runs once per process).
/// An invalid value → std::invalid_argument; no backend able to start → std::runtime_error
/// naming what was tried and why.
GLBackend defaultGLBackend();

// Every GL function the renderer calls, loaded per context (see the header comment).
// clang-format off
#define HNBV_GL_FUNCTIONS(X)                                                                 \
  X(glGetError) X(glGetString) X(glGetIntegerv) X(glViewport) X(glClearColor)                \
  X(glClearDepth) X(glClear) X(glEnable) X(glDisable) X(glCullFace) X(glFrontFace)           \
  X(glDepthFunc) X(glDepthMask) X(glColorMask) X(glDrawArrays) X(glMultiDrawArrays)          \
  X(glFinish) X(glFlush) X(glReadPixels) X(glPixelStorei) X(glReadBuffer) X(glDrawBuffer)    \
  X(glGenBuffers) X(glDeleteBuffers) X(glBindBuffer) X(glBufferData)                         \
  X(glGenFramebuffers) X(glDeleteFramebuffers) X(glBindFramebuffer) X(glGenRenderbuffers)    \
  X(glDeleteRenderbuffers) X(glBindRenderbuffer) X(glRenderbufferStorage)                    \
  X(glFramebufferRenderbuffer) X(glCheckFramebufferStatus)                                   \
  X(glCreateShader) X(glShaderSource) X(glCompileShader) X(glGetShaderiv)                    \
  X(glGetShaderInfoLog) X(glDeleteShader) X(glCreateProgram) X(glAttachShader)               \
  X(glLinkProgram) X(glGetProgramiv) X(glGetProgramInfoLog) X(glUseProgram)                  \
  X(glDeleteProgram) X(glGetUniformLocation) X(glUniform1f) X(glUniform1i) X(glUniform3i) X(glUniform3f)                 \
  X(glUniformMatrix3fv) X(glUniformMatrix4fv) X(glVertexAttribIPointer)                      \
  X(glEnableVertexAttribArray) X(glGenVertexArrays) X(glBindVertexArray)                     \
  X(glVertexAttribPointer)                                                                   \
  X(glDeleteVertexArrays) X(glClearBufferuiv)
// clang-format on

struct GLFunctions {
#define HNBV_GL_DECLARE(name) decltype(&::name) name = nullptr;
  HNBV_GL_FUNCTIONS(HNBV_GL_DECLARE)
#undef HNBV_GL_DECLARE
};

/// One off-screen GL context with a width×height GL_R32UI colour buffer and a 24-bit depth
/// buffer, a framebuffer object for both backends (OSMesa's own RGBA8 client buffer is only
/// made current, not drawn). RAII; not copyable.
///
/// Threads: a context may be used by one thread at a time. llvmpipe's rasteriser threads are
/// Mesa's choice (LP_NUM_THREADS, read when the driver loads): the CLI, the benchmarks and the
/// package's worker processes set it to 0 (render on the calling thread), which at 160×120
/// beats llvmpipe's threads and leaves the other core to a second process; parallelism comes
/// from processes, one context each (measured: BENCHMARKS.md, render section).
class GLContext {
 public:
  /// Throws std::runtime_error saying which calls failed (and std::invalid_argument on a
  /// non-positive size).
  GLContext(GLBackend backend, int width, int height);
  ~GLContext();
  GLContext(const GLContext&) = delete;
  GLContext& operator=(const GLContext&) = delete;

  GLBackend backend() const { return backend_; }
  int width() const { return width_; }
  int height() const { return height_; }
  /// GL_VENDOR / GL_RENDERER / GL_VERSION strings of the context.
  const std::string& renderer() const { return renderer_; }

  /// Whether this context is current on the calling thread (made current here last, and for
  /// EGL still EGL's current context here): only then may this thread reuse it without another
  /// thread holding it (GLVisibilityCounter's per-thread context cache).
  bool currentOnThisThread() const;
  /// Makes this context current on the calling thread (no-op when it already is). Throws
  /// std::runtime_error if the backend refuses (e.g. EGL context current in another thread).
  void makeCurrent();
  /// The GL functions of this context; valid while it is current.
  const GLFunctions& gl() const { return gl_; }

  /// Waits for rendering and returns the colour buffer (GL_R32UI): width×height uint32
  /// values, rows bottom-up (row 0 is the image's last row).
  /// The pointer stays valid until the next call.
  const std::uint32_t* readPixels();

 private:
  struct Impl;
  GLBackend backend_;
  int width_, height_;
  std::uint64_t serial_;
  std::string renderer_;
  GLFunctions gl_;
  std::vector<std::uint32_t> pixels_;
  std::vector<std::uint32_t> osmesaBuffer_;  // OSMesa's own RGBA8 buffer (needed, not drawn)
  std::unique_ptr<Impl> impl_;
};

}  // namespace hnbv
