#include "humanoid_nbv/render/gl_context.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include "humanoid_nbv/core/check.h"

#ifdef HNBV_HAVE_OSMESA
#include <GL/osmesa.h>
#endif
#ifdef HNBV_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#endif

namespace hnbv {

namespace {

std::atomic<std::uint64_t> gNextSerial{1};
thread_local std::uint64_t tCurrentSerial = 0;  // the GLContext current on this thread

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::mutex gDisabledMutex;
std::string gDisabled[2];  // why each backend is switched off ("" = usable), by GLBackend

std::string disabledReason(GLBackend backend) {
  std::lock_guard<std::mutex> lock(gDisabledMutex);
  return gDisabled[static_cast<int>(backend)];
}

template <typename Loader>
void loadFunctions(GLFunctions& gl, Loader load, const char* loaderName) {
  std::string missing;
#define HNBV_GL_LOAD(name)                                    \
  gl.name = reinterpret_cast<decltype(gl.name)>(load(#name)); \
  if (!gl.name) missing += (missing.empty() ? "" : ", ") + std::string(#name);
  HNBV_GL_FUNCTIONS(HNBV_GL_LOAD)
#undef HNBV_GL_LOAD
  if (!missing.empty()) throw std::runtime_error(concat(loaderName, " did not provide: ", missing));
}

std::string glString(const GLFunctions& gl, GLenum name) {
  const GLubyte* s = gl.glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

#ifdef HNBV_HAVE_EGL
// One EGLDisplay per process (eglGetPlatformDisplay returns the same handle for the same
// arguments, and eglTerminate would end every context on it), initialised by the first EGL
// context and never terminated: re-initialising loads the driver (and llvmpipe's LLVM) again,
// about 21 ms per new counter instead of 11-12 ms when the display is kept (one counter per
// modeling view), and a driver unloaded before exit turns its one-time allocations into
// LeakSanitizer reports without module names. The process's exit reclaims it.
std::mutex gEglMutex;
EGLDisplay gEglDisplay = EGL_NO_DISPLAY;
int gEglUsers = 0;  // contexts on gEglDisplay now (for the record; the display outlives them)
std::string gEglPlatform;

const char* eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error";
  }
}

std::string eglError() {
  const EGLint e = eglGetError();
  return concat(eglErrorName(e), " (0x", std::hex, e, ")");
}

/// A hardware EGL device first (EGL_EXT_platform_device: NVIDIA's driver, Mesa's DRM devices),
/// then the surfaceless Mesa platform (llvmpipe or Mesa's GPU drivers), then Mesa's software
/// device, then the default display.
EGLDisplay acquireEglDisplay(std::string& why) {
  std::lock_guard<std::mutex> lock(gEglMutex);
  if (gEglDisplay != EGL_NO_DISPLAY) {
    ++gEglUsers;
    return gEglDisplay;
  }
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto queryDevices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto tryDisplay = [&](EGLDisplay d, const std::string& name) {
    if (d == EGL_NO_DISPLAY) {
      why += concat(name, ": no display (", eglError(), "); ");
      return false;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(d, &major, &minor)) {
      why += concat(name, ": eglInitialize failed (", eglError(), "); ");
      return false;
    }
    gEglDisplay = d;
    gEglPlatform = name;
    return true;
  };
  auto queryDeviceString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  bool ok = false;
  if (getPlatformDisplay) {
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    const bool listed = queryDevices && queryDevices(16, devices, &n);
    if (queryDevices && !listed) why += concat("eglQueryDevicesEXT failed (", eglError(), "); ");
    // A GPU first (issue 20): the EGL devices that are not Mesa's software renderer
    // (EGL_MESA_device_software: llvmpipe), in the driver's order; then the surfaceless Mesa
    // platform (llvmpipe or Mesa's GPU drivers), then any device.
    auto software = [&](EGLDeviceEXT d) {
      const char* ext = queryDeviceString ? queryDeviceString(d, EGL_EXTENSIONS) : nullptr;
      return ext != nullptr && std::strstr(ext, "EGL_MESA_device_software") != nullptr;
    };
    for (EGLint i = 0; listed && i < n && !ok; ++i)
      if (!software(devices[i]))
        ok = tryDisplay(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                        concat("EGL_PLATFORM_DEVICE_EXT device ", i));
    if (!ok)
      ok = tryDisplay(
          getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
          "EGL_PLATFORM_SURFACELESS_MESA");
    for (EGLint i = 0; listed && i < n && !ok; ++i)
      if (software(devices[i]))
        ok = tryDisplay(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr),
                        concat("EGL_PLATFORM_DEVICE_EXT device ", i, " (software)"));
  } else {
    why += "eglGetPlatformDisplayEXT unavailable; ";
  }
  if (!ok)
    ok = tryDisplay(eglGetDisplay(EGL_DEFAULT_DISPLAY), "eglGetDisplay(EGL_DEFAULT_DISPLAY)");
  if (!ok) return EGL_NO_DISPLAY;
  gEglUsers = 1;
  return gEglDisplay;
}

void releaseEglDisplay() {
  std::lock_guard<std::mutex> lock(gEglMutex);
  --gEglUsers;
}
#endif

}  // namespace

const char* toString(GLBackend backend) { return backend == GLBackend::OSMesa ? "osmesa" : "egl"; }

GLBackend parseGLBackend(const std::string& name) {
  const std::string n = lower(name);
  if (n == "osmesa") return GLBackend::OSMesa;
  if (n == "egl") return GLBackend::EGL;
  throw std::invalid_argument(
      concat("unknown GL backend '", name, "': valid names are 'osmesa' and 'egl'"));
}

bool isGLBackendCompiled(GLBackend backend) {
#ifdef HNBV_HAVE_OSMESA
  if (backend == GLBackend::OSMesa) return true;
#endif
#ifdef HNBV_HAVE_EGL
  if (backend == GLBackend::EGL) return true;
#endif
  return false;
}

void disableGLBackend(GLBackend backend, const std::string& why) {
  std::lock_guard<std::mutex> lock(gDisabledMutex);
  gDisabled[static_cast<int>(backend)] = why.empty() ? "switched off (disableGLBackend)" : why;
}

void enableGLBackend(GLBackend backend) {
  std::lock_guard<std::mutex> lock(gDisabledMutex);
  gDisabled[static_cast<int>(backend)].clear();
}

std::string glBackendDisabledReason(GLBackend backend) { return disabledReason(backend); }

GLBackend defaultGLBackend() {
  const char* env = std::getenv("HNBV_GL");
  if (env && *env) {
    try {
      return parseGLBackend(env);
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(
          concat("environment variable HNBV_GL='", env, "': valid values are 'osmesa' and 'egl'"));
    }
  }
  // Probe once per process (a 1×1 OSMesa context costs about a millisecond); only a success is
  // remembered, and only while disableGLBackend has not switched it off.
  static std::mutex mutex;
  static int cached = -1;
  std::lock_guard<std::mutex> lock(mutex);
  if (cached >= 0 && disabledReason(static_cast<GLBackend>(cached)).empty())
    return static_cast<GLBackend>(cached);
  std::string why;
  for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL}) {
    try {
      GLContext probe(b, 1, 1);
      cached = static_cast<int>(b);
      return b;
    } catch (const std::exception& e) {
      why += concat(toString(b), ": ", e.what(), "; ");
    }
  }
  throw std::runtime_error(
      concat("no off-screen GL context could be created (tried OSMesa, then EGL): ", why));
}

struct GLContext::Impl {
#ifdef HNBV_HAVE_OSMESA
  OSMesaContext osmesa = nullptr;
#endif
#ifdef HNBV_HAVE_EGL
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
#endif
  // The render target of both backends: ids as GL_R32UI (the fragment shader writes the id as
  // an unsigned integer: no float → unorm8 conversion and packing per fragment; on llvmpipe
  // up to 11 % more evaluations per second than RGBA8 at 160×120, 16–23 % at 640×480; see
  // BENCHMARKS.md) + DEPTH24.
  GLuint framebuffer = 0, colour = 0, depth = 0;

  /// Creates and binds the id framebuffer in the current context; an empty string, else why not.
  std::string makeFramebuffer(const GLFunctions& gl, int width, int height) {
    gl.glGenFramebuffers(1, &framebuffer);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    gl.glGenRenderbuffers(1, &colour);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, colour);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, width, height);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    gl.glGenRenderbuffers(1, &depth);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, depth);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      return concat("framebuffer R32UI + DEPTH24 incomplete (status 0x", std::hex, status, ")");
    gl.glDrawBuffer(GL_COLOR_ATTACHMENT0);
    gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
    return {};
  }
};

GLContext::GLContext(GLBackend backend, int width, int height)
    : backend_(backend),
      width_(width),
      height_(height),
      serial_(gNextSerial++),
      impl_(std::make_unique<Impl>()) {
  requireArg(width > 0 && height > 0 && width <= 16384 && height <= 16384,
             "GL framebuffer size must be within 1..16384, got ", width, "×", height);
  const char* name = backend == GLBackend::OSMesa ? "OSMesa" : "EGL";
  if (!isGLBackendCompiled(backend))
    throw std::runtime_error(
        concat(name,
               " backend not compiled in (its development package was not found when "
               "humanoid_nbv was built)"));
  if (const std::string why = disabledReason(backend); !why.empty())
    throw std::runtime_error(concat(name, " disabled: ", why));
  pixels_.assign(static_cast<std::size_t>(width) * height, 0u);

  if (backend == GLBackend::OSMesa) {
#ifdef HNBV_HAVE_OSMESA
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_COMPAT_PROFILE,
                           0};
    impl_->osmesa = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!impl_->osmesa)
      throw std::runtime_error("OSMesa: OSMesaCreateContextAttribs(RGBA, depth 24) failed");
    osmesaBuffer_.assign(static_cast<std::size_t>(width) * height, 0u);
    if (!OSMesaMakeCurrent(impl_->osmesa, osmesaBuffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
      OSMesaDestroyContext(impl_->osmesa);
      throw std::runtime_error(
          concat("OSMesa: OSMesaMakeCurrent(", width, "×", height, ") failed"));
    }
    tCurrentSerial = serial_;
    try {
      loadFunctions(
          gl_, [](const char* n) { return reinterpret_cast<void*>(OSMesaGetProcAddress(n)); },
          "OSMesaGetProcAddress");
    } catch (...) {
      OSMesaDestroyContext(impl_->osmesa);
      tCurrentSerial = 0;
      throw;
    }
    // Render into the id framebuffer, not OSMesa's RGBA buffer (which stays bound, unused).
    const std::string why = impl_->makeFramebuffer(gl_, width, height);
    if (!why.empty()) {
      OSMesaDestroyContext(impl_->osmesa);
      tCurrentSerial = 0;
      throw std::runtime_error(concat("OSMesa: ", why));
    }
#endif
  } else {
#ifdef HNBV_HAVE_EGL
    std::string why;
    impl_->display = acquireEglDisplay(why);
    if (impl_->display == EGL_NO_DISPLAY) throw std::runtime_error(concat("EGL: ", why));
    auto fail = [&](const std::string& what) {
      if (impl_->context != EGL_NO_CONTEXT) {
        eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(impl_->display, impl_->context);
      }
      tCurrentSerial = 0;
      releaseEglDisplay();
      throw std::runtime_error(concat("EGL (", gEglPlatform, "): ", what));
    };
    if (!eglBindAPI(EGL_OPENGL_API))
      fail(concat("eglBindAPI(EGL_OPENGL_API) failed: ", eglError()));
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE,
                                    EGL_OPENGL_BIT,
                                    EGL_RED_SIZE,
                                    8,
                                    EGL_GREEN_SIZE,
                                    8,
                                    EGL_BLUE_SIZE,
                                    8,
                                    EGL_NONE};
    EGLConfig config = nullptr;
    EGLint nConfigs = 0;
    if (!eglChooseConfig(impl_->display, configAttribs, &config, 1, &nConfigs) || nConfigs < 1)
      config = nullptr;  // EGL_KHR_no_config_context: the FBO defines the formats anyway
    impl_->context = eglCreateContext(impl_->display, config, EGL_NO_CONTEXT, nullptr);
    if (impl_->context == EGL_NO_CONTEXT) fail(concat("eglCreateContext failed: ", eglError()));
    if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
      fail(concat("eglMakeCurrent without surface (EGL_KHR_surfaceless_context) failed: ",
                  eglError()));
    tCurrentSerial = serial_;
    try {
      loadFunctions(
          gl_, [](const char* n) { return reinterpret_cast<void*>(eglGetProcAddress(n)); },
          "eglGetProcAddress");
    } catch (const std::exception& e) {
      fail(e.what());
    }
    const std::string framebufferWhy = impl_->makeFramebuffer(gl_, width, height);
    if (!framebufferWhy.empty()) fail(framebufferWhy);
#endif
  }
  renderer_ = concat(glString(gl_, GL_VENDOR), " / ", glString(gl_, GL_RENDERER), " / ",
                     glString(gl_, GL_VERSION));
#ifdef HNBV_HAVE_EGL
  if (backend == GLBackend::EGL) renderer_ += concat(" [", gEglPlatform, "]");
#endif
}

GLContext::~GLContext() {
#ifdef HNBV_HAVE_OSMESA
  if (impl_->osmesa) {
    // Free the id framebuffer in its own context, then release the context before destroying
    // it: destroying a context that is still current leaves its buffers allocated (LSan).
    try {
      makeCurrent();
      if (impl_->framebuffer) {
        gl_.glBindFramebuffer(GL_FRAMEBUFFER, 0);
        gl_.glDeleteFramebuffers(1, &impl_->framebuffer);
        gl_.glDeleteRenderbuffers(1, &impl_->colour);
        gl_.glDeleteRenderbuffers(1, &impl_->depth);
      }
    } catch (const std::exception&) {  // cannot be made current: destroy it anyway
    }
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(impl_->osmesa);
  }
#endif
#ifdef HNBV_HAVE_EGL
  if (impl_->context != EGL_NO_CONTEXT) {
    if (tCurrentSerial == serial_ || eglGetCurrentContext() == impl_->context) {
      // Free the FBO while the context is current, then release it.
      if (tCurrentSerial == serial_ && impl_->framebuffer) {
        gl_.glDeleteFramebuffers(1, &impl_->framebuffer);
        gl_.glDeleteRenderbuffers(1, &impl_->colour);
        gl_.glDeleteRenderbuffers(1, &impl_->depth);
      }
      eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(impl_->display, impl_->context);
    releaseEglDisplay();
  }
#endif
  if (tCurrentSerial == serial_) tCurrentSerial = 0;
}

bool GLContext::currentOnThisThread() const {
  if (tCurrentSerial != serial_) return false;
#ifdef HNBV_HAVE_EGL
  if (impl_->context != EGL_NO_CONTEXT) return eglGetCurrentContext() == impl_->context;
#endif
  return true;
}

void GLContext::makeCurrent() {
  if (tCurrentSerial == serial_) return;
#ifdef HNBV_HAVE_OSMESA
  if (impl_->osmesa) {
    if (!OSMesaMakeCurrent(impl_->osmesa, osmesaBuffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
    gl_.glBindFramebuffer(GL_FRAMEBUFFER, impl_->framebuffer);
  }
#endif
#ifdef HNBV_HAVE_EGL
  if (impl_->context != EGL_NO_CONTEXT) {
    // EGL may still believe this context current (an OSMesa context of this thread took the
    // shared libglapi dispatch since): eglMakeCurrent would then return early without restoring
    // the dispatch. Release first when EGL's idea of the current context is this one.
    if (eglGetCurrentContext() == impl_->context)
      eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
      throw std::runtime_error(
          concat("EGL: eglMakeCurrent failed (", eglError(),
                 "); an EGL context can be current in one thread only: use each counter from "
                 "the thread that created it"));
    gl_.glBindFramebuffer(GL_FRAMEBUFFER, impl_->framebuffer);
  }
#endif
  tCurrentSerial = serial_;
}

const std::uint32_t* GLContext::readPixels() {
  gl_.glPixelStorei(GL_PACK_ALIGNMENT, 4);
  gl_.glReadPixels(0, 0, width_, height_, GL_RED_INTEGER, GL_UNSIGNED_INT, pixels_.data());
  return pixels_.data();
}

}  // namespace hnbv
