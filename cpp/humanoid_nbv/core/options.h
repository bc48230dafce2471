#pragma once
// One typed table of fields per option type: every option struct of the engine (NbvParameters,
// ModelingOptions, PostureOptions, ObservableOptions, StereoCamera, RenderOptions,
// LandscapeOptions) declares its fields once, in C++, with a name (snake_case, as in Python and
// in parameter files), a kind, a unit, a range and a doc line; the default of a field is the
// struct's member initialiser (T{}), read through the table. The table drives validation (the
// error names the field: "nbv.z_min must be finite, got nan"), equality, repr, TOML output,
// and, through one generic pybind11 helper (python/bindings/options_binding.h), keyword
// construction, attributes, dict round trip, pickling and the generated reference page
// docs/configuration.md (scripts/configuration_doc.py). Adding a section = one table.
//
// Thread model: a table is built once (a function-local static, thread-safe initialisation)
// and read-only afterwards; an option struct is a plain value.
#include <Eigen/Core>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/pose.h"

namespace hnbv {

/// What a field holds, and which alternative of OptionValue carries it.
enum class OptionKind {
  Bool,          ///< bool
  Int,           ///< std::int64_t (int fields, range-checked)
  OptionalInt,   ///< std::monostate (None: the documented automatic choice) or std::int64_t
  Seed,          ///< std::uint64_t: the full 64-bit range (no detour through double)
  Real,          ///< double, finite unless the range allows infinity
  OptionalReal,  ///< std::monostate (None: the documented automatic choice) or double
  Text,          ///< std::string
  Choice,        ///< std::string, one of the field's choices (stored as an enum in C++)
  Point,         ///< std::vector<double> of 3 (x, y, z)
  PoseList,      ///< std::vector<double> of 6·n: n rows (x, y, z, θx, θy, θz)
  OptionalPose,  ///< std::monostate (None) or std::vector<double> of 6
};
const char* toString(OptionKind kind);

using OptionValue = std::variant<std::monostate, bool, std::int64_t, std::uint64_t, double,
                                 std::string, std::vector<double>>;

/// Allowed interval of a numeric field (Int, Real, OptionalInt / OptionalReal when set).
struct OptionRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool minOpen = false, maxOpen = false;
  bool allowInfinite = false;  ///< Real/OptionalReal: ±inf allowed (e.g. "no limit")

  static OptionRange any() { return {}; }
  static OptionRange atLeast(double v) { return {v, kInf, false, false}; }
  static OptionRange above(double v) { return {v, kInf, true, false}; }
  static OptionRange closed(double a, double b) { return {a, b, false, false}; }
  static OptionRange leftOpen(double a, double b) { return {a, b, true, false}; }
  static OptionRange open(double a, double b) { return {a, b, true, true}; }
  OptionRange orInfinite() const {
    OptionRange r = *this;
    r.allowInfinite = true;
    return r;
  }
  bool contains(double v) const;
  bool unbounded() const { return std::isinf(min) && std::isinf(max); }
  /// "≥ 0", "> 0", "in [0, 1]", "in (0, 1]", "any"; "or inf" appended when allowed.
  std::string text() const;

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

/// Shortest decimal text that reads back to the same double ("0.1", "1e-06", "inf").
std::string formatReal(double v);
/// A value as TOML / Python-like text (None → "None", strings quoted, lists bracketed).
std::string formatOptionValue(OptionKind kind, const OptionValue& v, bool toml);

template <class T>
struct OptionField {
  std::string name;  ///< snake_case
  OptionKind kind = OptionKind::Real;
  std::string unit;  ///< "m", "rad", "px", "s", "" ...
  std::string doc;   ///< one or two sentences; what None means for optional fields
  OptionRange range;
  std::vector<std::string> choices;  ///< Choice: the accepted names (lower case)
  std::function<OptionValue(const T&)> get;
  std::function<void(T&, const OptionValue&)> set;  ///< the value must be of the kind
};

template <class T>
class OptionTable {
 public:
  /// `section`: the parameter-file section and the prefix of error messages ("nbv").
  OptionTable(std::string typeName, std::string section, std::string doc)
      : typeName_(std::move(typeName)), section_(std::move(section)), doc_(std::move(doc)) {}

  // --- declaring fields (in the order they are shown, written and applied) -----------------
  OptionTable& flag(const char* name, bool T::*m, const char* doc) {
    return add({name,
                OptionKind::Bool,
                "",
                doc,
                {},
                {},
                [m](const T& t) { return OptionValue(t.*m); },
                [m](T& t, const OptionValue& v) { t.*m = std::get<bool>(v); }});
  }
  template <class I>
  OptionTable& integer(const char* name, I T::*m, const char* unit, OptionRange r,
                       const char* doc) {
    static_assert(std::is_integral_v<I> && std::is_signed_v<I>, "signed integer fields only");
    OptionField<T> f{name, OptionKind::Int, unit, doc, r, {}, nullptr, nullptr};
    f.get = [m](const T& t) { return OptionValue(static_cast<std::int64_t>(t.*m)); };
    const std::string qualified = qualify(name);
    f.set = [m, qualified](T& t, const OptionValue& v) {
      const std::int64_t x = std::get<std::int64_t>(v);
      requireArg(x >= std::numeric_limits<I>::min() && x <= std::numeric_limits<I>::max(),
                 qualified, " is out of range: ", x);
      t.*m = static_cast<I>(x);
    };
    return add(std::move(f));
  }
  OptionTable& optionalInteger(const char* name, std::optional<int> T::*m, const char* unit,
                               OptionRange r, const char* doc) {
    OptionField<T> f{name, OptionKind::OptionalInt, unit, doc, r, {}, nullptr, nullptr};
    f.get = [m](const T& t) {
      return t.*m ? OptionValue(static_cast<std::int64_t>(*(t.*m))) : OptionValue();
    };
    const std::string qualified = qualify(name);
    f.set = [m, qualified](T& t, const OptionValue& v) {
      if (std::holds_alternative<std::monostate>(v)) {
        t.*m = std::nullopt;
        return;
      }
      const std::int64_t x = std::get<std::int64_t>(v);
      requireArg(x >= std::numeric_limits<int>::min() && x <= std::numeric_limits<int>::max(),
                 qualified, " is out of range: ", x);
      t.*m = static_cast<int>(x);
    };
    return add(std::move(f));
  }
  OptionTable& seed(const char* name, std::uint64_t T::*m, const char* doc) {
    return add({name,
                OptionKind::Seed,
                "",
                doc,
                {},
                {},
                [m](const T& t) { return OptionValue(t.*m); },
                [m](T& t, const OptionValue& v) { t.*m = std::get<std::uint64_t>(v); }});
  }
  OptionTable& real(const char* name, double T::*m, const char* unit, OptionRange r,
                    const char* doc) {
    return add({name,
                OptionKind::Real,
                unit,
                doc,
                r,
                {},
                [m](const T& t) { return OptionValue(t.*m); },
                [m](T& t, const OptionValue& v) { t.*m = std::get<double>(v); }});
  }
  OptionTable& optionalReal(const char* name, std::optional<double> T::*m, const char* unit,
                            OptionRange r, const char* doc) {
    return add({name,
                OptionKind::OptionalReal,
                unit,
                doc,
                r,
                {},
                [m](const T& t) { return t.*m ? OptionValue(*(t.*m)) : OptionValue(); },
                [m](T& t, const OptionValue& v) {
                  if (std::holds_alternative<std::monostate>(v))
                    t.*m = std::nullopt;
                  else
                    t.*m = std::get<double>(v);
                }});
  }
  OptionTable& text(const char* name, std::string T::*m, const char* doc) {
    return add({name,
                OptionKind::Text,
                "",
                doc,
                {},
                {},
                [m](const T& t) { return OptionValue(t.*m); },
                [m](T& t, const OptionValue& v) { t.*m = std::get<std::string>(v); }});
  }
  /// An enum field written as one of `values`' names (lower case, matched case-insensitively).
  template <class E>
  OptionTable& choice(const char* name, E T::*m, std::vector<std::pair<E, std::string>> values,
                      const char* doc) {
    OptionField<T> f{name, OptionKind::Choice, "", doc, {}, {}, nullptr, nullptr};
    for (const auto& [e, n] : values) f.choices.push_back(n);
    f.get = [m, values](const T& t) {
      for (const auto& [e, n] : values)
        if (t.*m == e) return OptionValue(n);
      return OptionValue(std::string("invalid"));
    };
    const std::string qualified = qualify(name);
    f.set = [m, values, qualified](T& t, const OptionValue& v) {
      const std::string& s = std::get<std::string>(v);
      for (const auto& [e, n] : values)
        if (equalsIgnoreCase(s, n)) {
          t.*m = e;
          return;
        }
      std::string list;
      for (const auto& [e, n] : values) list += concat(list.empty() ? "" : ", ", n);
      throw std::invalid_argument(concat("unknown ", qualified, " '", s, "' (choose ", list, ")"));
    };
    return add(std::move(f));
  }
  OptionTable& point(const char* name, Eigen::Vector3d T::*m, const char* unit, const char* doc) {
    return add({name,
                OptionKind::Point,
                unit,
                doc,
                {},
                {},
                [m](const T& t) {
                  const Eigen::Vector3d& p = t.*m;
                  return OptionValue(std::vector<double>{p.x(), p.y(), p.z()});
                },
                [m](T& t, const OptionValue& v) {
                  const auto& x = std::get<std::vector<double>>(v);
                  t.*m = Eigen::Vector3d(x.at(0), x.at(1), x.at(2));
                }});
  }
  OptionTable& poseList(const char* name, std::vector<Vector6d> T::*m, const char* doc) {
    return add({name,
                OptionKind::PoseList,
                "m, rad",
                doc,
                {},
                {},
                [m](const T& t) {
                  std::vector<double> flat;
                  for (const Vector6d& r : t.*m) flat.insert(flat.end(), r.data(), r.data() + 6);
                  return OptionValue(flat);
                },
                [m](T& t, const OptionValue& v) {
                  const auto& x = std::get<std::vector<double>>(v);
                  std::vector<Vector6d> rows(x.size() / 6);
                  for (std::size_t i = 0; i < rows.size(); ++i)
                    for (int a = 0; a < 6; ++a) rows[i][a] = x[6 * i + a];
                  t.*m = rows;
                }});
  }
  OptionTable& optionalPose(const char* name, std::optional<CameraPose> T::*m, const char* doc) {
    return add({name,
                OptionKind::OptionalPose,
                "m, rad",
                doc,
                {},
                {},
                [m](const T& t) {
                  if (!(t.*m)) return OptionValue();
                  const Vector6d p = (t.*m)->vector();
                  return OptionValue(std::vector<double>(p.data(), p.data() + 6));
                },
                [m](T& t, const OptionValue& v) {
                  if (std::holds_alternative<std::monostate>(v)) {
                    t.*m = std::nullopt;
                    return;
                  }
                  const auto& x = std::get<std::vector<double>>(v);
                  Vector6d p;
                  for (int a = 0; a < 6; ++a) p[a] = x.at(a);
                  t.*m = CameraPose::fromVector(p);
                }});
  }
  /// A field with its own accessors (e.g. StereoCamera's width, which rescales the intrinsics).
  OptionTable& custom(OptionField<T> f) { return add(std::move(f)); }
  /// A check across fields, run by validate() after every field's own (throw
  /// std::invalid_argument naming the fields, e.g. with qualify()).
  OptionTable& check(std::function<void(const T&)> f) {
    checks_.push_back(std::move(f));
    return *this;
  }

  // --- using the table -----------------------------------------------------------------------
  const std::string& typeName() const { return typeName_; }
  const std::string& section() const { return section_; }
  const std::string& doc() const { return doc_; }
  const std::vector<OptionField<T>>& fields() const { return fields_; }
  /// "section.name": how errors name a field.
  std::string qualify(const std::string& name) const { return concat(section_, ".", name); }
  const OptionField<T>* find(const std::string& name) const {
    for (const auto& f : fields_)
      if (f.name == name) return &f;
    return nullptr;
  }
  /// Comma-separated field names, in table order.
  std::string names() const {
    std::string out;
    for (const auto& f : fields_) out += concat(out.empty() ? "" : ", ", f.name);
    return out;
  }
  /// Throws std::invalid_argument naming an unknown field and listing the valid ones.
  const OptionField<T>& field(const std::string& name) const {
    if (const OptionField<T>* f = find(name)) return *f;
    throw std::invalid_argument(concat("unknown ", section_, " parameter '", name, "' (", typeName_,
                                       " fields: ", names(), ")"));
  }
  /// Every field's own check (finite, in range, pose rows finite), then the cross checks.
  void validate(const T& t) const {
    for (const auto& f : fields_) validateField(f, f.get(t));
    for (const auto& c : checks_) c(t);
  }
  /// Throws std::invalid_argument naming the field if `v` is not a valid value of `f`.
  void validateField(const OptionField<T>& f, const OptionValue& v) const;
  bool equal(const T& a, const T& b) const {
    for (const auto& f : fields_)
      if (!(f.get(a) == f.get(b))) return false;
    return true;
  }
  /// "TypeName(name=value, ...)", Python-like values.
  std::string toString(const T& t) const {
    std::string out = typeName_ + "(";
    bool first = true;
    for (const auto& f : fields_) {
      out += concat(first ? "" : ", ", f.name, "=", formatOptionValue(f.kind, f.get(t), false));
      first = false;
    }
    return out + ")";
  }
  /// "[section]" and one "name = value" line per field; a None field is written as a comment
  /// (TOML has no null; a missing key reads back as the default, None).
  std::string toToml(const T& t) const {
    std::string out = concat("[", section_, "]\n");
    for (const auto& f : fields_) {
      const OptionValue v = f.get(t);
      if (std::holds_alternative<std::monostate>(v))
        out += concat("# ", f.name, " = None (automatic)\n");
      else
        out += concat(f.name, " = ", formatOptionValue(f.kind, v, true), "\n");
    }
    return out;
  }

 private:
  static bool equalsIgnoreCase(const std::string& a, const std::string& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(a[i])) !=
          std::tolower(static_cast<unsigned char>(b[i])))
        return false;
    return true;
  }
  OptionTable& add(OptionField<T> f) {
    requireArg(find(f.name) == nullptr, typeName_, ": field ", f.name, " declared twice");
    fields_.push_back(std::move(f));
    return *this;
  }

  std::string typeName_, section_, doc_;
  std::vector<OptionField<T>> fields_;
  std::vector<std::function<void(const T&)>> checks_;
};

/// Shared by every table (core/options.cpp): the per-field checks of validateField.
void validateOptionValue(const std::string& qualified, OptionKind kind, const OptionRange& range,
                         const std::vector<std::string>& choices, const OptionValue& v);

template <class T>
void OptionTable<T>::validateField(const OptionField<T>& f, const OptionValue& v) const {
  validateOptionValue(qualify(f.name), f.kind, f.range, f.choices, v);
}

}  // namespace hnbv
