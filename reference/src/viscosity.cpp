#include "slurry/reference/viscosity.hpp"

#include "check.hpp"

namespace slurry::reference {

double einstein(double phi) {
  detail::require_fraction(phi, "einstein: phi");
  return 1.0 + 2.5 * phi;
}

double batchelor(double phi) {
  detail::require_fraction(phi, "batchelor: phi");
  return 1.0 + 2.5 * phi + 6.2 * phi * phi;
}

double einstein_2d(double phi) {
  detail::require_fraction(phi, "einstein_2d: phi");
  return 1.0 + 2.0 * phi;
}

}  // namespace slurry::reference
