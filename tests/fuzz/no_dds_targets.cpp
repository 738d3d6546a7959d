// A build without DDS has no DDS targets.
#include "targets.hpp"

namespace plan3d::fuzz {
void addDdsTargets(std::vector<Target>&) {}
}  // namespace plan3d::fuzz
