// The GL probe, called by every binding that may make a GL context in this process (issue 18 C3).
//
// A broken GL driver can kill the process that loads it (GALLIUM_DRIVER=bogus or zink segfault
// inside OSMesaCreateContextAttribs: exit 139, nothing printed). humanoid_nbv.render starts each
// GL backend first in a short child process and switches off, in this process, the ones that
// failed there (render.isolate_gl); the C++ factories then skip them ('auto', 'gl') or raise a
// RuntimeError naming why (a backend named explicitly). The bindings that build a counter,
// planner or session call guardGL(backend) first, with the GIL held, so that a Python caller is
// covered whichever object it builds (NbvPlanner, its unpickling, GLVisibilityCounter,
// ModelingSession, the counter factories), not only `humanoid-nbv model`.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

namespace hnbv::python {

/// humanoid_nbv.render._guard_gl(backend): probes the GL backends `backend` may use ('auto', 'gl',
/// 'osmesa', 'egl'; any other name: nothing to do) in a child process unless this process, or
/// the parent that started it, already did; warns (RuntimeWarning, at the Python caller's line)
/// when a backend failed and another is used, raises RuntimeError when the backend named cannot
/// start. Cached: a few microseconds after the first call of a process.
inline void guardGL(const std::string& backend) {
  pybind11::module_::import("humanoid_nbv.render").attr("_guard_gl")(backend);
}

}  // namespace hnbv::python
