#include <stdexcept>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/render/gl_visibility_counter.h"
#include "humanoid_nbv/render/raycast_visibility_counter.h"

namespace hnbv {

std::vector<std::string> visibilityBackendNames() { return {"gl", "osmesa", "egl", "raycast"}; }

std::unique_ptr<VisibilityCounter> makeVisibilityCounter(const std::string& backend,
                                                         const GridSnapshot& snapshot,
                                                         const std::vector<Landmark>& landmarks,
                                                         const CameraIntrinsics& intrinsics,
                                                         const RenderOptions& options) {
  if (backend == "raycast")
    return std::make_unique<RaycastVisibilityCounter>(snapshot, landmarks, intrinsics, options);
  if (backend == "osmesa" || backend == "egl")
    return std::make_unique<GLVisibilityCounter>(snapshot, landmarks, intrinsics, options,
                                                 parseGLBackend(backend));
  if (backend == "gl" || backend.empty()) {
    const GLBackend first = defaultGLBackend();
    const GLBackend second = first == GLBackend::OSMesa ? GLBackend::EGL : GLBackend::OSMesa;
    std::string why;
    for (GLBackend b : {first, second}) {
      try {
        return std::make_unique<GLVisibilityCounter>(snapshot, landmarks, intrinsics, options, b);
      } catch (const std::runtime_error& e) {
        why += concat(toString(b), ": ", e.what(), "; ");
      }
    }
    throw std::runtime_error(concat("no GL visibility counter could start (tried ", toString(first),
                                    " then ", toString(second), "): ", why));
  }
  std::string names;
  for (const std::string& n : visibilityBackendNames())
    names += (names.empty() ? "'" : ", '") + n + "'";
  throw std::invalid_argument(
      concat("unknown visibility backend '", backend, "': valid names are ", names));
}

}  // namespace hnbv
