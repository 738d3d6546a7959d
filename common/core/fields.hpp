#pragma once
/// Settings are listed once, in their options struct: `template <class V> void fields(V&& v)`
/// calls v(Field{...}, member) for each setting, nested option structs included. The command
/// line (tools/plan3d/bind.hpp), the JSON form (io/options_json.hpp) and with it the DDS form are
/// made from that list, and a setting's default is its member initializer: no form repeats it.

#include <array>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace plan3d {

struct Field {
  const char* key;   ///< JSON / DDS key: snake_case, with the unit (e.g. "base_step_m")
  const char* flag;  ///< command-line flag without the dashes; "" if set through JSON only
  const char* help;
};

/// The names of an enum's values, for the command line and JSON. Specialise it as
/// `template <> struct EnumNames<E> { static constexpr std::array<std::pair<E, const char*>, N> values{...}; };`
template <class E>
struct EnumNames;

template <class E>
const char* enumName(E value) {
  for (const auto& [v, name] : EnumNames<E>::values)
    if (v == value) return name;
  return "?";
}

/// "a|b|c"
template <class E>
std::string enumChoices() {
  std::string s;
  for (const auto& [v, name] : EnumNames<E>::values) s += (s.empty() ? "" : "|") + std::string(name);
  return s;
}

/// Throws InputError naming `field` for an unknown name.
template <class E>
E enumFromName(const std::string& name, const std::string& field) {
  for (const auto& [v, n] : EnumNames<E>::values)
    if (name == n) return v;
  throw InputError(field, name, "must be " + enumChoices<E>());
}

namespace detail {
struct NoVisit {
  template <class M>
  void operator()(const Field&, M&) const {}
};
}  // namespace detail

/// True for an options struct with fields().
template <class T, class = void>
struct HasFields : std::false_type {};
template <class T>
struct HasFields<T, std::void_t<decltype(std::declval<T&>().fields(std::declval<detail::NoVisit&>()))>>
    : std::true_type {};

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};

/// Visits the fields of a const struct (the visitor must only read).
template <class T, class V>
void visitFields(const T& options, V&& visit) {
  const_cast<T&>(options).fields(visit);
}

/// "1.5,2,3" -> numbers; throws InputError naming `field` (and saying `expected`, e.g. "x,y,z")
/// unless every item is a finite number and, if `count` > 0, there are exactly `count` of them.
std::vector<double> parseNumbers(const std::string& text, const std::string& field, size_t count = 0,
                                 const std::string& expected = "");

}  // namespace plan3d
