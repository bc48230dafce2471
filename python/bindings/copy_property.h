#pragma once
// Attributes whose getter hands Python a copy. pybind11's def_readwrite returns a field by
// reference_internal: a std::vector field becomes a list whose elements point into the C++
// vector, and a struct field a view of the struct's storage. Such a list kept while the vector
// grows (a session's landmarks, view after view) or is reassigned read freed memory — garbage
// values, or a crash. For every field of a container of bound objects, or of a nested struct,
// use defCopy: the getter returns the value (each list element a Python-owned copy), the setter
// assigns it.
//
// The same holds for def_property_readonly / def_property / def_readonly over a getter that
// returns a const reference into a live object (a planner's forbidden poses, a grid's
// landmarks, a session's camera or options): pass py::return_value_policy::copy, or a list
// kept across add_forbidden reads freed memory and an attribute set on the part changes the
// owner behind its setter's checks (tests/python/test_safety.py, parts of live objects). Only a
// part handed out on purpose as a live view says so in its docstring and keeps
// reference_internal (planner.counter, planner.evaluation_function, session.robot, ...).
#include <pybind11/pybind11.h>

#include <utility>

namespace hnbv::python {

template <typename Class, typename Field, typename... Extra>
pybind11::class_<Class>& defCopy(pybind11::class_<Class>& cls, const char* name,
                                 Field Class::*field, const Extra&... extra) {
  return cls.def_property(
      name, [field](const Class& c) -> Field { return c.*field; },
      [field](Class& c, Field value) { c.*field = std::move(value); }, extra...);
}

}  // namespace hnbv::python
