#include "humanoid_nbv/scene/scene.h"

#include "humanoid_nbv/core/check.h"

namespace hnbv {

void Scene::validate() const {
  object.validate();
  requireArg(!object.empty(), "scene '", name, "' has an empty object mesh");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const auto& b = obstacles[i].box;
    requireArg(!b.isEmpty() && b.min().allFinite() && b.max().allFinite(), "obstacle ", i, " ('",
               obstacles[i].name, "') must be a finite non-empty box");
  }
}

}  // namespace hnbv
