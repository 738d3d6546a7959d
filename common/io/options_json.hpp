#pragma once
/// The JSON form of any options struct, made from its fields() list (core/fields.hpp): the
/// settings file form, plan.json's "options", and the DDS requests' options string. Reading keeps
/// the value of every key that is absent (its default), and throws InputError naming the key for an
/// unknown key or a value of the wrong type or range.

#include <cstdint>
#include <limits>
#include <string>

#include "core/fields.hpp"
#include "io/json_io.hpp"

namespace plan3d {

template <class T>
Json optionsToJson(const T& options);
template <class T>
void optionsFromJson(const Json& j, T& options, const std::string& field);

namespace detail {

template <class M>
Json valueToJson(const M& v) {
  if constexpr (std::is_same_v<M, Json>) {  // a document kept as it is (an inline site)
    return v;
  } else if constexpr (HasFields<M>::value) {
    return optionsToJson(v);
  } else if constexpr (std::is_enum_v<M>) {
    return enumName(v);
  } else if constexpr (IsOptional<M>::value) {
    return v ? valueToJson(*v) : Json(nullptr);
  } else if constexpr (IsVector<M>::value) {
    Json a = Json::array();
    for (const auto& x : v) a.push_back(valueToJson(x));
    return a;
  } else if constexpr (std::is_same_v<M, Vec3> || std::is_same_v<M, Box3> || std::is_same_v<M, Region> ||
                       std::is_same_v<M, ViewPose>) {
    return toJson(v);
  } else {
    return Json(v);
  }
}

template <class M>
void valueFromJson(const Json& j, M& out, const std::string& field) {
  if constexpr (std::is_same_v<M, Json>) {  // checked by its reader (an inline site: loadJob)
    out = j;
  } else if constexpr (HasFields<M>::value) {
    optionsFromJson(j, out, field);
  } else if constexpr (std::is_enum_v<M>) {
    if (!j.is_string()) throw InputError(field, j.dump(), "must be a string: " + enumChoices<M>());
    out = enumFromName<M>(j.get<std::string>(), field);
  } else if constexpr (IsOptional<M>::value) {
    if (j.is_null()) {
      out.reset();
    } else {
      typename M::value_type v{};
      valueFromJson(j, v, field);
      out = v;
    }
  } else if constexpr (IsVector<M>::value) {
    if (!j.is_array()) throw InputError(field, j.dump(), "must be a JSON array");
    if (j.size() > 100000) throw InputError(field, toText(j.size()) + " items", "at most 100000");
    out.clear();
    for (size_t i = 0; i < j.size(); ++i) {
      typename M::value_type v{};
      valueFromJson(j[i], v, field + "[" + toText(i) + "]");
      out.push_back(v);
    }
  } else if constexpr (std::is_same_v<M, Vec3>) {
    out = vec3FromJson(j, field);
  } else if constexpr (std::is_same_v<M, Box3>) {
    out = boxFromJson(j, field);
  } else if constexpr (std::is_same_v<M, Region>) {
    out = regionFromJson(j, field);
  } else if constexpr (std::is_same_v<M, ViewPose>) {
    out = viewPoseFromJson(j, field);
  } else if constexpr (std::is_same_v<M, bool>) {
    if (!j.is_boolean()) throw InputError(field, j.dump(), "must be true or false");
    out = j.get<bool>();
  } else if constexpr (std::is_same_v<M, std::string>) {
    if (!j.is_string()) throw InputError(field, j.dump(), "must be a string");
    out = j.get<std::string>();
  } else if constexpr (std::is_integral_v<M>) {
    if (!j.is_number_integer()) throw InputError(field, j.dump(), "must be a whole number");
    const bool fits = j.is_number_unsigned()
                          ? j.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<M>::max())
                          : (j.get<int64_t>() >= static_cast<int64_t>(std::numeric_limits<M>::min()) &&
                             (j.get<int64_t>() < 0 ||
                              static_cast<uint64_t>(j.get<int64_t>()) <= static_cast<uint64_t>(std::numeric_limits<M>::max())));
    if (!fits) throw InputError(field, j.dump(), "is out of range");
    out = j.get<M>();
  } else {
    static_assert(std::is_floating_point_v<M>, "unsupported option type");
    if (!j.is_number()) throw InputError(field, j.dump(), "must be a number");
    const double v = j.get<double>();
    requireFinite(v, field);
    out = static_cast<M>(v);
  }
}

}  // namespace detail

template <class T>
Json optionsToJson(const T& options) {
  Json j = Json::object();
  visitFields(options, [&](const Field& f, const auto& member) { j[f.key] = detail::valueToJson(member); });
  return j;
}

template <class T>
void optionsFromJson(const Json& j, T& options, const std::string& field) {
  if (!j.is_object()) throw InputError(field, j.dump().substr(0, 80), "must be a JSON object");
  size_t known = 0;
  options.fields([&](const Field& f, auto& member) {
    auto it = j.find(f.key);
    if (it == j.end()) return;
    ++known;
    detail::valueFromJson(*it, member, field + "." + f.key);
  });
  if (known == j.size()) return;
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool found = false;
    visitFields(options, [&](const Field& f, const auto&) { found |= it.key() == f.key; });
    if (!found) throw InputError(field + "." + it.key(), it.value().dump().substr(0, 80), "is not a known setting");
  }
}

}  // namespace plan3d
