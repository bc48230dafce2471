#include "humanoid_nbv/core/options.h"

#include <cstdio>
#include <cstdlib>

namespace hnbv {

const char* toString(OptionKind kind) {
  switch (kind) {
    case OptionKind::Bool:
      return "bool";
    case OptionKind::Int:
      return "int";
    case OptionKind::OptionalInt:
      return "int or None";
    case OptionKind::Seed:
      return "uint64";
    case OptionKind::Real:
      return "float";
    case OptionKind::OptionalReal:
      return "float or None";
    case OptionKind::Text:
      return "str";
    case OptionKind::Choice:
      return "choice";
    case OptionKind::Point:
      return "(x, y, z)";
    case OptionKind::PoseList:
      return "list of (x, y, z, θx, θy, θz)";
    case OptionKind::OptionalPose:
      return "(x, y, z, θx, θy, θz) or None";
  }
  return "invalid";
}

bool OptionRange::contains(double v) const {
  if (std::isnan(v)) return false;
  if (std::isinf(v))
    return allowInfinite && ((v > 0 && std::isinf(max)) || (v < 0 && std::isinf(min)));
  if (minOpen ? !(v > min) : !(v >= min)) return false;
  if (maxOpen ? !(v < max) : !(v <= max)) return false;
  return true;
}

namespace {
/// Range bounds as people write them: 0, 64, 0.5, 3.141592653589793.
std::string bound(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15)
    return std::to_string(static_cast<long long>(v));
  return formatReal(v);
}
}  // namespace

std::string OptionRange::text() const {
  std::string out;
  if (unbounded())
    out = "any";
  else if (std::isinf(max))
    out = concat(minOpen ? "> " : "≥ ", bound(min));
  else if (std::isinf(min))
    out = concat(maxOpen ? "< " : "≤ ", bound(max));
  else
    out = concat("in ", minOpen ? "(" : "[", bound(min), ", ", bound(max), maxOpen ? ")" : "]");
  if (allowInfinite) out += " or inf";
  return out;
}

std::string formatReal(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  // A float must read back as a float (TOML, Python): "1" → "1.0", "1e+06" stays.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += concat('\\', c);
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out + "\"";
}

std::string row(const double* x, int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) out += concat(i ? ", " : "", formatReal(x[i]));
  return out + "]";
}

}  // namespace

std::string formatOptionValue(OptionKind kind, const OptionValue& v, bool toml) {
  if (std::holds_alternative<std::monostate>(v)) return "None";
  switch (kind) {
    case OptionKind::Bool:
      return std::get<bool>(v) ? (toml ? "true" : "True") : (toml ? "false" : "False");
    case OptionKind::Int:
    case OptionKind::OptionalInt:
      return std::to_string(std::get<std::int64_t>(v));
    case OptionKind::Seed:
      return std::to_string(std::get<std::uint64_t>(v));
    case OptionKind::Real:
    case OptionKind::OptionalReal:
      return formatReal(std::get<double>(v));
    case OptionKind::Text:
    case OptionKind::Choice:
      return toml ? quoted(std::get<std::string>(v)) : concat("'", std::get<std::string>(v), "'");
    case OptionKind::Point:
    case OptionKind::OptionalPose: {
      const auto& x = std::get<std::vector<double>>(v);
      return row(x.data(), static_cast<int>(x.size()));
    }
    case OptionKind::PoseList: {
      const auto& x = std::get<std::vector<double>>(v);
      std::string out = "[";
      for (std::size_t i = 0; i + 6 <= x.size(); i += 6)
        out += concat(i ? ", " : "", row(&x[i], 6));
      return out + "]";
    }
  }
  return "invalid";
}

void validateOptionValue(const std::string& qualified, OptionKind kind, const OptionRange& range,
                         const std::vector<std::string>& choices, const OptionValue& v) {
  auto inRange = [&](double x) {
    if (std::isnan(x) || (std::isinf(x) && !range.allowInfinite))
      throw std::invalid_argument(concat(qualified, " must be finite, got ", formatReal(x)));
    requireArg(range.contains(x), qualified, " must be ", range.text(), ", got ", formatReal(x));
  };
  switch (kind) {
    case OptionKind::Int:
      inRange(static_cast<double>(std::get<std::int64_t>(v)));
      break;
    case OptionKind::OptionalInt:
      if (!std::holds_alternative<std::monostate>(v))
        inRange(static_cast<double>(std::get<std::int64_t>(v)));
      break;
    case OptionKind::Real:
      inRange(std::get<double>(v));
      break;
    case OptionKind::OptionalReal:
      if (!std::holds_alternative<std::monostate>(v)) inRange(std::get<double>(v));
      break;
    case OptionKind::Choice: {
      const std::string& s = std::get<std::string>(v);
      bool known = false;
      std::string list;
      for (const auto& c : choices) {
        known = known || c == s;
        list += concat(list.empty() ? "" : ", ", c);
      }
      requireArg(known, "unknown ", qualified, " '", s, "' (choose ", list, ")");
      break;
    }
    case OptionKind::Point:
    case OptionKind::PoseList:
    case OptionKind::OptionalPose:
      if (!std::holds_alternative<std::monostate>(v))
        for (double x : std::get<std::vector<double>>(v))
          requireArg(std::isfinite(x), qualified, " holds NaN or infinity");
      break;
    case OptionKind::Bool:
    case OptionKind::Seed:
    case OptionKind::Text:
      break;
  }
}

}  // namespace hnbv
