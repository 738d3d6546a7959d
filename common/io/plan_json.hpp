#pragma once
/// plan.json: the plan file (schema "plan3d.plan", version 1; see docs/PLAN_SCHEMA.md).

#include <string>
#include <vector>

#include "io/json_io.hpp"
#include "planning/plan.hpp"

namespace plan3d {

constexpr int kPlanSchemaVersion = 1;

/// The plan as JSON; `check_errors` from the recheck (empty: ok).
Json planToJson(const Plan& plan, const std::vector<std::string>& check_errors);

/// The parts of a plan file that later steps need (evaluation, services): viewpoints with their
/// types, segments, method, budget. Throws InputError naming the field for a malformed file.
Plan planFromJson(const Json& j, const std::string& field = "plan");
Plan loadPlan(const std::string& path);

}  // namespace plan3d
