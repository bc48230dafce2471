#pragma once
// The one generic binding of every table-driven option type (core/options.h): from the C++
// field table alone it gives the Python class
//   - keyword construction, validated: ModelingOptions(max_views=3); an unknown keyword raises
//     TypeError naming it and listing the valid ones;
//   - one typed attribute per field (None for optional fields left to their automatic choice;
//     choices as lower-case names; pose lists as (N, 6) arrays);
//   - to_dict() / from_dict() / update() (plain Python values; unknown keys raise ValueError
//     naming them), to_toml() / from_toml() (read through Python's tomllib), pickling,
//     equality, repr, copy(), validate() (ValueError naming the field);
//   - fields(): the table itself (name, kind, unit, range, default, doc, choices), from which
//     scripts/configuration_doc.py writes docs/configuration.md.
// No field is listed a second time here, in Python or in the stubs.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <cctype>
#include <climits>
#include <string>

#include "humanoid_nbv/core/options.h"
#include "numpy_convert.h"

namespace hnbv::python {

namespace detail {

using PoseRows = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

inline bool isNumber(const py::handle& v) {
  return !py::isinstance<py::bool_>(v) && !py::isinstance<py::str>(v) &&
         (PyFloat_Check(v.ptr()) || PyIndex_Check(v.ptr()) || py::hasattr(v, "__float__"));
}

inline std::string describe(const py::handle& v) {
  return concat(py::str(py::repr(v)).cast<std::string>(), " (",
                py::str(py::type::of(v).attr("__name__")).cast<std::string>(), ")");
}

/// Python value → the field's OptionValue; std::invalid_argument naming `qualified` otherwise.
inline OptionValue fromPython(OptionKind kind, const std::string& qualified, const py::handle& v) {
  switch (kind) {
    case OptionKind::Bool:
      if (py::isinstance<py::bool_>(v)) return OptionValue(v.cast<bool>());
      throw std::invalid_argument(concat(qualified, " must be true or false, got ", describe(v)));
    case OptionKind::OptionalInt:
    case OptionKind::Int:
    case OptionKind::Seed: {
      if (kind == OptionKind::OptionalInt && v.is_none()) return OptionValue();
      py::object integer;
      if (!py::isinstance<py::bool_>(v) && PyIndex_Check(v.ptr())) {
        integer = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
      } else if (PyFloat_Check(v.ptr())) {
        const double d = v.cast<double>();
        if (std::isfinite(d) && d == std::floor(d))
          integer = py::reinterpret_steal<py::object>(PyLong_FromDouble(d));
      }
      if (!integer) {
        PyErr_Clear();
        throw std::invalid_argument(concat(qualified, " must be an integer, got ", describe(v)));
      }
      if (kind == OptionKind::Int || kind == OptionKind::OptionalInt) {
        int overflow = 0;
        const long long x = PyLong_AsLongLongAndOverflow(integer.ptr(), &overflow);
        requireArg(overflow == 0, qualified, " is out of range: ", describe(v));
        return OptionValue(static_cast<std::int64_t>(x));
      }
      requireArg(integer.attr("__ge__")(0).cast<bool>(), qualified, " must be in [0, 2^64), got ",
                 describe(v));
      const unsigned long long x = PyLong_AsUnsignedLongLong(integer.ptr());
      if (x == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
        PyErr_Clear();
        throw std::invalid_argument(concat(qualified, " must be in [0, 2^64), got ", describe(v)));
      }
      return OptionValue(static_cast<std::uint64_t>(x));
    }
    case OptionKind::OptionalReal:
      if (v.is_none()) return OptionValue();
      [[fallthrough]];
    case OptionKind::Real:
      if (isNumber(v))
        return OptionValue(py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>());
      throw std::invalid_argument(concat(qualified, " must be a number, got ", describe(v)));
    case OptionKind::Text:
      if (py::isinstance<py::str>(v)) return OptionValue(v.cast<std::string>());
      throw std::invalid_argument(concat(qualified, " must be a string, got ", describe(v)));
    case OptionKind::Choice: {
      std::string s;
      if (py::isinstance<py::str>(v))
        s = v.cast<std::string>();
      else if (py::hasattr(v, "name") && py::isinstance<py::str>(v.attr("name")))
        s = v.attr("name").cast<std::string>();  // a bound enum value (e.g. nbv.Method.NEWUOA)
      else
        throw std::invalid_argument(concat(qualified, " must be a name, got ", describe(v)));
      for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return OptionValue(s);
    }
    case OptionKind::Point: {
      const Eigen::Vector3d p = toFixed<3, 1>(v, qualified.c_str());
      return OptionValue(std::vector<double>{p.x(), p.y(), p.z()});
    }
    case OptionKind::PoseList: {
      const auto rows = toRows(v, 6, qualified.c_str());
      return OptionValue(std::vector<double>(rows.data(), rows.data() + rows.size()));
    }
    case OptionKind::OptionalPose: {
      if (v.is_none()) return OptionValue();
      if (py::isinstance<CameraPose>(v)) {
        const Vector6d p = v.cast<CameraPose>().vector();
        return OptionValue(std::vector<double>(p.data(), p.data() + 6));
      }
      const Eigen::Matrix<double, 6, 1> p = toFixed<6, 1>(v, qualified.c_str());
      return OptionValue(std::vector<double>(p.data(), p.data() + 6));
    }
  }
  throw std::invalid_argument(concat(qualified, ": unknown field kind"));
}

/// OptionValue → plain Python value (dicts, TOML, pickling): lists, not arrays.
inline py::object toPlain(OptionKind kind, const OptionValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return py::none();
  switch (kind) {
    case OptionKind::Bool:
      return py::bool_(std::get<bool>(v));
    case OptionKind::Int:
    case OptionKind::OptionalInt:
      return py::int_(std::get<std::int64_t>(v));
    case OptionKind::Seed:
      return py::int_(std::get<std::uint64_t>(v));
    case OptionKind::Real:
    case OptionKind::OptionalReal:
      return py::float_(std::get<double>(v));
    case OptionKind::Text:
    case OptionKind::Choice:
      return py::str(std::get<std::string>(v));
    case OptionKind::Point:
    case OptionKind::OptionalPose:
      return py::cast(std::get<std::vector<double>>(v));
    case OptionKind::PoseList: {
      const auto& x = std::get<std::vector<double>>(v);
      py::list rows;
      for (std::size_t i = 0; i + 6 <= x.size(); i += 6)
        rows.append(py::cast(std::vector<double>(x.begin() + i, x.begin() + i + 6)));
      return rows;
    }
  }
  return py::none();
}

/// Sets every key of `values` on `t`, in table order (unknown keys: ValueError naming them).
template <class T>
void applyValues(const OptionTable<T>& table, T& t, const py::dict& values) {
  for (auto item : values) {
    const std::string key = py::str(item.first);
    table.field(key);  // unknown → invalid_argument listing the fields
  }
  for (const auto& f : table.fields()) {
    if (!values.contains(f.name)) continue;
    const OptionValue v = fromPython(f.kind, table.qualify(f.name), values[py::str(f.name)]);
    table.validateField(f, v);
    f.set(t, v);
  }
}

template <class T>
py::dict toDict(const OptionTable<T>& table, const T& t) {
  py::dict d;
  for (const auto& f : table.fields()) d[py::str(f.name)] = toPlain(f.kind, f.get(t));
  return d;
}

template <class T>
T fromDict(const OptionTable<T>& table, const py::dict& values) {
  T t{};
  applyValues(table, t, values);
  table.validate(t);
  return t;
}

/// The table of a TOML text: the [section] table when there is one, else the top level.
template <class T>
py::dict tomlSection(const OptionTable<T>& table, const std::string& text) {
  py::dict data = py::module_::import("tomllib").attr("loads")(text);
  if (data.contains(table.section()) && py::isinstance<py::dict>(data[table.section().c_str()])) {
    requireArg(data.size() == 1, "TOML text for ", table.typeName(), " must hold only the [",
               table.section(), "] table");
    return data[table.section().c_str()];
  }
  return data;
}

template <class T>
void defProperty(py::class_<T>& cls, const OptionTable<T>& table, const OptionField<T>& field) {
  const std::string name = field.name;
  const std::string qualified = table.qualify(name);
  std::string doc = field.doc;
  if (!field.unit.empty()) doc += concat(" Unit: ", field.unit, ".");
  if (!field.range.unbounded()) doc += concat(" Range: ", field.range.text(), ".");
  doc += concat(" Default: ", formatOptionValue(field.kind, field.get(T{}), false), ".");
  const OptionTable<T>* tp = &table;
  auto set = [tp, name](T& t, const py::object& value) {
    const OptionField<T>& f = tp->field(name);
    const OptionValue v = fromPython(f.kind, tp->qualify(name), value);
    tp->validateField(f, v);
    f.set(t, v);
  };
  auto value = [tp, name](const T& t) { return tp->field(name).get(t); };
  switch (field.kind) {
    case OptionKind::Bool:
      cls.def_property(
          name.c_str(), [value](const T& t) { return std::get<bool>(value(t)); }, set, doc.c_str());
      break;
    case OptionKind::Int:
      cls.def_property(
          name.c_str(), [value](const T& t) { return std::get<std::int64_t>(value(t)); }, set,
          doc.c_str());
      break;
    case OptionKind::Seed:
      cls.def_property(
          name.c_str(), [value](const T& t) { return std::get<std::uint64_t>(value(t)); }, set,
          doc.c_str());
      break;
    case OptionKind::Real:
      cls.def_property(
          name.c_str(), [value](const T& t) { return std::get<double>(value(t)); }, set,
          doc.c_str());
      break;
    case OptionKind::OptionalInt:
      cls.def_property(
          name.c_str(),
          [value](const T& t) -> std::optional<std::int64_t> {
            const OptionValue v = value(t);
            if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
            return std::get<std::int64_t>(v);
          },
          set, doc.c_str());
      break;
    case OptionKind::OptionalReal:
      cls.def_property(
          name.c_str(),
          [value](const T& t) -> std::optional<double> {
            const OptionValue v = value(t);
            if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
            return std::get<double>(v);
          },
          set, doc.c_str());
      break;
    case OptionKind::Text:
    case OptionKind::Choice:
      cls.def_property(
          name.c_str(), [value](const T& t) { return std::get<std::string>(value(t)); }, set,
          doc.c_str());
      break;
    case OptionKind::Point:
      cls.def_property(
          name.c_str(),
          [value](const T& t) {
            const OptionValue v = value(t);  // keep the value alive while reading it
            const auto& x = std::get<std::vector<double>>(v);
            return Eigen::Vector3d(x[0], x[1], x[2]);
          },
          set, doc.c_str());
      break;
    case OptionKind::PoseList:
      cls.def_property(
          name.c_str(),
          [value](const T& t) {
            const auto x = std::get<std::vector<double>>(value(t));
            PoseRows rows(static_cast<Eigen::Index>(x.size() / 6), 6);
            std::copy(x.begin(), x.end(), rows.data());
            return rows;
          },
          set, doc.c_str());
      break;
    case OptionKind::OptionalPose:
      cls.def_property(
          name.c_str(),
          [value](const T& t) -> std::optional<CameraPose> {
            const OptionValue v = value(t);
            if (std::holds_alternative<std::monostate>(v)) return std::nullopt;
            const auto& x = std::get<std::vector<double>>(v);
            Vector6d p;
            for (int a = 0; a < 6; ++a) p[a] = x[a];
            return CameraPose::fromVector(p);
          },
          set, doc.c_str());
      break;
  }
}

}  // namespace detail

/// Binds T (with T::table()) as `name` in `m`, everything driven by the table; returns the
/// class so that the stage can add its own methods (e.g. StereoCamera.focal_baseline).
template <class T>
py::class_<T> bindOptions(py::module_& m, const char* name) {
  const OptionTable<T>& table = T::table();
  const OptionTable<T>* tp = &table;
  const std::string doc =
      concat(table.doc(), "\n\n", name, "(**fields): every field by keyword (validated); ",
             "fields: ", table.names(),
             ". to_dict()/from_dict(), to_toml()/from_toml() and pickling round-trip every "
             "field; see docs/configuration.md (section [",
             table.section(), "]).");
  py::class_<T> cls(m, name, doc.c_str());
  cls.def(
      py::init([tp](const py::kwargs& kwargs) {
        T t{};
        for (auto item : kwargs) {
          const std::string key = py::str(item.first);
          if (!tp->find(key))
            throw py::type_error(concat(tp->typeName(), "() got an unexpected keyword argument '",
                                        key, "' (fields: ", tp->names(), ")"));
        }
        detail::applyValues(*tp, t, kwargs);
        tp->validate(t);
        return t;
      }),
      "Defaults, with any field given by keyword (validated).");
  for (const auto& f : table.fields()) detail::defProperty(cls, table, f);
  cls.def(
         "validate", [tp](const T& t) { tp->validate(t); },
         "Raises ValueError naming the first bad field.")
      .def(
          "to_dict", [tp](const T& t) { return detail::toDict(*tp, t); },
          "Every field as a plain Python value (None for automatic choices).")
      .def_static(
          "from_dict", [tp](const py::dict& values) { return detail::fromDict(*tp, values); },
          py::arg("values"), "From a dict of fields (missing keys: defaults), validated.")
      .def(
          "update",
          [tp](T& t, const py::dict& values) {
            T copy = t;
            detail::applyValues(*tp, copy, values);
            tp->validate(copy);
            t = copy;
          },
          py::arg("values"), "Sets the given fields (validated; unchanged on error).")
      .def(
          "to_toml", [tp](const T& t) { return tp->toToml(t); },
          "The [section] table of a parameter file (None fields as comments).")
      .def_static(
          "from_toml",
          [tp](const std::string& text) {
            return detail::fromDict(*tp, detail::tomlSection(*tp, text));
          },
          py::arg("text"), "From TOML text (its [section] table, or top-level keys).")
      .def_static(
          "fields",
          [tp]() {
            py::list out;
            const T defaults{};
            for (const auto& f : tp->fields()) {
              py::dict d;
              d["name"] = f.name;
              d["kind"] = toString(f.kind);
              d["unit"] = f.unit;
              d["range"] = f.range.unbounded() ? std::string() : f.range.text();
              d["choices"] = f.choices;
              d["default"] = detail::toPlain(f.kind, f.get(defaults));
              d["doc"] = f.doc;
              out.append(d);
            }
            return out;
          },
          "The field table: name, kind, unit, range, choices, default, doc (table order).")
      .def_property_readonly_static(
          "section", [tp](const py::object&) { return tp->section(); },
          "Parameter-file section of this type.")
      .def("copy", [](const T& t) { return T(t); })
      .def("__copy__", [](const T& t) { return T(t); })
      .def(
          "__deepcopy__", [](const T& t, const py::object&) { return T(t); }, py::arg("memo"))
      .def(
          "__eq__", [tp](const T& a, const T& b) { return tp->equal(a, b); }, py::is_operator())
      .def(
          "__ne__", [tp](const T& a, const T& b) { return !tp->equal(a, b); }, py::is_operator())
      .def("__repr__",
           [tp](const T& t) {
             std::string out = tp->typeName() + "(";
             bool first = true;
             for (const auto& f : tp->fields()) {
               out += concat(first ? "" : ", ", f.name, "=",
                             std::string(py::repr(detail::toPlain(f.kind, f.get(t)))));
               first = false;
             }
             return out + ")";
           })
      .def(py::pickle([tp](const T& t) { return detail::toDict(*tp, t); },
                      [tp](const py::dict& d) { return detail::fromDict(*tp, d); }));
  cls.attr("__hash__") = py::none();
  return cls;
}

}  // namespace hnbv::python
