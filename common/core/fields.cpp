#include "core/fields.hpp"

#include <cmath>
#include <sstream>

namespace plan3d {

std::vector<double> parseNumbers(const std::string& text, const std::string& field, size_t count,
                                 const std::string& expected) {
  const std::string form = expected.empty() ? "" : " (" + expected + ")";
  std::vector<double> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    double x = 0;
    try {
      size_t used = 0;
      x = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(field, text, "\"" + item + "\" is not a number" + (expected.empty() ? "" : " (expected " + expected + ")"));
    }
    if (!std::isfinite(x)) throw InputError(field, text, "\"" + item + "\" is not finite");
    v.push_back(x);
  }
  if (v.empty()) throw InputError(field, text, "holds no numbers" + form);
  if (count > 0 && v.size() != count)
    throw InputError(field, text, "expected " + toText(count) + " numbers" + form + ", got " + toText(v.size()));
  return v;
}

}  // namespace plan3d
