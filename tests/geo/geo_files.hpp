#pragma once
// Small helpers for the geo tests: a temporary file with given text.
#include <filesystem>
#include <fstream>
#include <string>

namespace plan3d::test {

inline std::string writeTemp(const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "plan3d_test_geo";
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace plan3d::test
