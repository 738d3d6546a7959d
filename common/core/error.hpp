#pragma once
/// Errors that plan3d reports to its users.
///
/// NOTE: three kinds of failure are kept apart (STYLE.md): programmer misuse throws std::logic_error
/// (or asserts), algorithm outcomes are status values, and bad input from outside (files, options,
/// requests) throws InputError, whose message names the field and the offending value.

#include <sstream>
#include <stdexcept>
#include <string>

namespace plan3d {

/// Bad input from outside: a file, a command-line option, a request field.
class InputError : public std::runtime_error {
 public:
  /// @param field  dotted name of the offending input, e.g. "roi.max.z" or "scene" or a file path
  /// @param value  the offending value as text
  /// @param reason what is wrong with it, e.g. "must be finite"
  InputError(std::string field, std::string value, const std::string& reason)
      : std::runtime_error(field + " = " + value + ": " + reason),
        field_(std::move(field)),
        value_(std::move(value)) {}

  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }

 private:
  std::string field_;
  std::string value_;
};

/// Text of a value for an error message (numbers with enough digits to tell them apart).
template <typename T>
std::string toText(const T& value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

/// Throws InputError unless `value` is finite.
void requireFinite(double value, const std::string& field);
/// Throws InputError unless `value` is finite and > 0.
void requirePositive(double value, const std::string& field);
/// Throws InputError unless `value` is finite and >= 0.
void requireNonNegative(double value, const std::string& field);
/// Throws InputError unless lo <= value <= hi (and value is finite).
void requireInRange(double value, double lo, double hi, const std::string& field);

}  // namespace plan3d
