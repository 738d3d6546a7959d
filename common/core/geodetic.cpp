#include "core/geodetic.hpp"

#include "core/error.hpp"

namespace plan3d {

void GeoPoint::check(const std::string& field) const {
  requireInRange(latitude_deg, -90.0, 90.0, field + ".latitude_deg");
  requireInRange(longitude_deg, -180.0, 180.0, field + ".longitude_deg");
  // The lowest and highest ground on Earth, with room: a wilder value is a unit or field mix-up.
  requireInRange(height_m, -1000.0, 10000.0, field + ".height_m");
}

}  // namespace plan3d
