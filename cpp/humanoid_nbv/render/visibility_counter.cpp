#include "humanoid_nbv/render/visibility_counter.h"

namespace hnbv {

VisibilityCounter::~VisibilityCounter() = default;  // key function: one vtable, in this library

}  // namespace hnbv
