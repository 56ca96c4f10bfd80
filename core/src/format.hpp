// Numbers in diagnostic messages of the core (private to core/src).
#pragma once

#include <sstream>
#include <string>

namespace slurry::detail {

inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace slurry::detail
