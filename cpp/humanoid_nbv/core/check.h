#pragma once
// Argument checking shared by every stage: bad input from a user becomes std::invalid_argument
// (Python: ValueError) with a message that names what was wrong, never a crash.
#include <sstream>
#include <stdexcept>
#include <string>

namespace hnbv {

namespace detail {
inline void appendAll(std::ostringstream&) {}
template <typename T, typename... Rest>
void appendAll(std::ostringstream& out, const T& first, const Rest&... rest) {
  out << first;
  appendAll(out, rest...);
}
}  // namespace detail

/// Concatenates the arguments with operator<< into one message.
template <typename... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream out;
  out.precision(10);
  detail::appendAll(out, parts...);
  return out.str();
}

/// Throws std::invalid_argument(concat(parts...)) unless `condition` holds.
template <typename... Parts>
void requireArg(bool condition, const Parts&... parts) {
  if (!condition) throw std::invalid_argument(concat(parts...));
}

}  // namespace hnbv
