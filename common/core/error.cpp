#include "core/error.hpp"

#include <cmath>

namespace plan3d {

void requireFinite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw InputError(field, toText(value), "must be a finite number");
}

void requirePositive(double value, const std::string& field) {
  requireFinite(value, field);
  if (!(value > 0.0)) throw InputError(field, toText(value), "must be greater than 0");
}

void requireNonNegative(double value, const std::string& field) {
  requireFinite(value, field);
  if (value < 0.0) throw InputError(field, toText(value), "must not be negative");
}

void requireInRange(double value, double lo, double hi, const std::string& field) {
  requireFinite(value, field);
  if (value < lo || value > hi) {
    throw InputError(field, toText(value),
                     "must be within [" + toText(lo) + ", " + toText(hi) + "]");
  }
}

}  // namespace plan3d
