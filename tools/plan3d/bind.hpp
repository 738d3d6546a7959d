#pragma once
/// Binds an options struct's fields() (core/fields.hpp) to command-line options: each flag sets
/// the struct's member directly and shows the member's initial value as its default, so the
/// default exists only in the struct. A bool flag sets the opposite of its default.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <string>
#include <vector>

#include "core/fields.hpp"
#include "core/files.hpp"
#include "core/geometry.hpp"
#include "io/options_json.hpp"

namespace plan3d::cli {

template <class T>
void bindFields(CLI::App& cmd, T& options, const std::vector<std::string>& only = {});

namespace detail {

inline Box3 boxFromText(const std::string& text, const std::string& field) {
  const std::vector<double> v = parseNumbers(text, field, 6, "x0,y0,z0,x1,y1,z1");
  Box3 b(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
  b.check(field);
  return b;
}

inline Vec3 vec3FromText(const std::string& text, const std::string& field) {
  const std::vector<double> v = parseNumbers(text, field, 3, "x,y,z");
  return Vec3(v[0], v[1], v[2]);
}

template <class M>
std::string defaultText(const M& m) {
  if constexpr (std::is_enum_v<M>) {
    return enumName(m);
  } else if constexpr (std::is_same_v<M, std::string>) {
    return m;
  } else if constexpr (std::is_arithmetic_v<M>) {
    return toText(m);
  } else {
    return "";
  }
}

template <class M>
void bindOne(CLI::App& cmd, const Field& f, M& m) {
  const std::string flag = std::string("--") + f.flag;
  if constexpr (HasFields<M>::value) {
    bindFields(cmd, m);
  } else if constexpr (std::is_same_v<M, bool>) {
    const bool given = !m;
    cmd.add_flag_callback(flag, [&m, given] { m = given; }, f.help);
  } else if constexpr (std::is_enum_v<M>) {
    cmd.add_option_function<std::string>(
           flag, [&m, flag](const std::string& s) { m = enumFromName<M>(s, flag); },
           std::string(f.help) + ": " + enumChoices<M>())
        ->default_str(enumName(m));
  } else if constexpr (std::is_same_v<M, std::optional<Vec3>>) {
    cmd.add_option_function<std::string>(flag, [&m, flag](const std::string& s) { m = vec3FromText(s, flag); },
                                         std::string(f.help) + " (x,y,z)");
  } else if constexpr (std::is_same_v<M, std::optional<Box3>>) {
    cmd.add_option_function<std::string>(flag, [&m, flag](const std::string& s) { m = boxFromText(s, flag); },
                                         std::string(f.help) + " (x0,y0,z0,x1,y1,z1)");
  } else if constexpr (std::is_same_v<M, std::optional<Region>>) {
    cmd.add_option_function<std::string>(
        flag, [&m, flag](const std::string& s) { m = Region::fromBox(boxFromText(s, flag)); },
        std::string(f.help) + " (box x0,y0,z0,x1,y1,z1)");
  } else if constexpr (std::is_same_v<M, std::vector<Region>>) {
    cmd.add_option_function<std::vector<std::string>>(
        flag,
        [&m, flag](const std::vector<std::string>& items) {
          for (size_t i = 0; i < items.size(); ++i)
            m.push_back(Region::fromBox(boxFromText(items[i], flag + "[" + toText(i) + "]")));
        },
        std::string(f.help) + " (box x0,y0,z0,x1,y1,z1, repeatable)");
  } else if constexpr (std::is_same_v<M, std::vector<ViewPose>>) {
    cmd.add_option_function<std::string>(
        flag,
        [&m, flag](const std::string& path) {
          const Json j = parseJson(readFile(path, flag), path);
          plan3d::detail::valueFromJson(j, m, flag);
          if (m.empty()) throw InputError(flag, path, "holds no viewpoints");
        },
        std::string(f.help) + " (JSON file: [{position, yaw_deg, pitch_deg}])");
  } else if constexpr (std::is_same_v<M, std::optional<double>> || std::is_same_v<M, std::optional<int>>) {
    cmd.add_option(flag, m, f.help);
  } else if constexpr (std::is_arithmetic_v<M> || std::is_same_v<M, std::string>) {
    cmd.add_option(flag, m, f.help)->default_str(defaultText(m));
  } else {
    throw std::logic_error(flag + ": this kind of setting has no command-line form");
  }
}

}  // namespace detail

/// Adds a flag for every field of `options` that has one (nested structs included); with
/// `only`, for those of its top-level fields whose keys are listed.
template <class T>
void bindFields(CLI::App& cmd, T& options, const std::vector<std::string>& only) {
  options.fields([&](const Field& f, auto& member) {
    using M = std::remove_reference_t<decltype(member)>;
    if (!only.empty() && std::find(only.begin(), only.end(), f.key) == only.end()) return;
    if (HasFields<M>::value || f.flag[0] != '\0') detail::bindOne(cmd, f, member);
  });
}

}  // namespace plan3d::cli
