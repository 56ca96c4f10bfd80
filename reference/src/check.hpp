// Argument checks shared by the reference module: each throws
// std::invalid_argument with a message that names the argument.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace slurry::reference::detail {

inline std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

[[noreturn]] inline void bad(const std::string& message) { throw std::invalid_argument(message); }

inline void require_finite(double v, const std::string& name) {
  if (!std::isfinite(v)) bad(name + " must be finite, got " + num(v));
}

inline void require_positive(double v, const std::string& name) {
  require_finite(v, name);
  if (!(v > 0.0)) bad(name + " must be > 0, got " + num(v));
}

inline void require_fraction(double v, const std::string& name) {
  require_finite(v, name);
  if (!(v >= 0.0 && v < 1.0)) bad(name + " must lie in [0, 1), got " + num(v));
}

// A measured series: same lengths, at least `min_points`, all finite, time
// strictly increasing.
inline void require_series(const std::vector<double>& t, const std::vector<double>& y,
                           const std::string& fn, const char* t_name, const char* y_name,
                           size_t min_points) {
  if (t.empty()) bad(fn + ": " + t_name + " is empty");
  if (y.empty()) bad(fn + ": " + y_name + " is empty");
  if (t.size() != y.size()) {
    bad(fn + ": " + t_name + " and " + y_name + " have different lengths (" +
        std::to_string(t.size()) + " and " + std::to_string(y.size()) + ")");
  }
  if (t.size() < min_points) {
    bad(fn + ": needs at least " + std::to_string(min_points) + " points, got " +
        std::to_string(t.size()));
  }
  for (size_t k = 0; k < t.size(); ++k) {
    std::string at = std::to_string(k + 1);  // (not "[" + ...: GCC 12 -Wrestrict false positive)
    at.insert(at.begin(), '[');
    at.push_back(']');
    if (!std::isfinite(t[k])) bad(fn + ": " + t_name + at + " is not finite (" + num(t[k]) + ")");
    if (!std::isfinite(y[k])) bad(fn + ": " + y_name + at + " is not finite (" + num(y[k]) + ")");
    if (k > 0 && !(t[k] > t[k - 1])) {
      bad(fn + ": " + t_name + " must increase strictly, but " + t_name + at + " = " + num(t[k]) +
          " follows " + num(t[k - 1]));
    }
  }
}

}  // namespace slurry::reference::detail
