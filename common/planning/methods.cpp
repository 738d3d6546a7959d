#include "planning/methods.hpp"

#include "core/error.hpp"
#include "planning/optimizers.hpp"

namespace plan3d {
namespace {

using Kind = PlanMethod::Kind;

void twoOptOnly(const PlanningProblem& problem, const OptimiserOptions&, const PlannerControl&, ViewpointPath* path,
                std::string*) {
  twoOpt(problem, path);
}

// Ours' improvement: 2-opt, then fill the budget 2-opt freed, 2-opt, local search.
void improvePath(const PlanningProblem& problem, const OptimiserOptions& o, const PlannerControl& ctl,
                 ViewpointPath* p) {
  twoOpt(problem, p);
  fillBudget(problem, p, ctl);
  twoOpt(problem, p);
  removeReinsert(problem, p, static_cast<size_t>(o.local_search_moves), o.local_search_work, ctl);
}

// Ours: the recursion improved, and two more improved seed paths. At tight budgets the
// recursion's first middle (the best view anywhere in reach) can cost half the budget, where
// cost-benefit creeps outward from the start (Rotterdam at 300 m: 12% behind); with best views
// the greedy insertion tour, improved, is ahead on the street and Munich at 900 m (58,729 ->
// 60,658 and 20,316 -> 20,599). Ours keeps the best: never below any of them.
void improveOurs(const PlanningProblem& problem, const OptimiserOptions& o, const PlannerControl& ctl,
                 ViewpointPath* path, std::string* seed) {
  improvePath(problem, o, ctl, path);
  for (const char* name : {"cost-benefit", "greedy-tour"}) {
    ViewpointPath alt = name == std::string("cost-benefit") ? nextBestView(problem, {true, o.lazy}, ctl)
                                                            : greedyTour(problem, {false, o.lazy}, ctl);
    if (alt.views.size() < 2) continue;
    improvePath(problem, o, ctl, &alt);
    if (alt.objective > path->objective) {
      alt.evaluations += path->evaluations;
      *path = alt;
      *seed = name;
    }
  }
}

ViewpointPath notPlannedHere(const PlanningProblem&, const OptimiserOptions&, const PlannerControl&) {
  throw std::logic_error("pattern methods are planned by planJob");
}

ViewpointPath exact(const PlanningProblem& problem, const OptimiserOptions& o, const PlannerControl& ctl) {
  size_t allowed = 0;
  for (uint8_t a : problem.allowed) allowed += a;
  if (allowed > 40)
    throw InputError("method", "exact", "solves small graphs only (" + toText(allowed) + " candidates, at most 40)");
  return exactOrienteering(problem, o.milp, ctl);
}

std::vector<PlanMethod> makeTable() {
  const auto pattern = [](const char* name, PatternKind kind) {
    return PlanMethod{name, name, Kind::kPattern, true, "pattern", notPlannedHere, nullptr, kind};
  };
  return {
      pattern("circle", PatternKind::kCircle),
      pattern("meander", PatternKind::kMeander),
      pattern("hemisphere", PatternKind::kHemisphere),
      {"greedy", "greedy (next best view)", Kind::kOptimiser, true, "lazy",
       [](const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
         return nextBestView(p, {false, o.lazy}, c);
       },
       twoOptOnly, std::nullopt},
      {"cost-benefit", "cost-benefit", Kind::kOptimiser, true, "lazy",
       [](const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
         return nextBestView(p, {true, o.lazy}, c);
       },
       twoOptOnly, std::nullopt},
      {"best-greedy", "best of greedy and cost-benefit", Kind::kOptimiser, false, "",
       [](const PlanningProblem& p, const OptimiserOptions&, const PlannerControl& c) {
         return bestOfGreedyAndCostBenefit(p, c);
       },
       twoOptOnly, std::nullopt},
      {"greedy-tour", "greedy tour (prototype)", Kind::kOptimiser, true, "lazy",
       [](const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
         return greedyTour(p, {false, o.lazy}, c);
       },
       twoOptOnly, std::nullopt},
      {"milp", "Roberts et al. style MILP", Kind::kOptimiser, true, "milp",
       [](const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
         return robertsMilp(p, o.milp, c);
       },
       twoOptOnly, std::nullopt},
      {"exact", "exact optimum (CBC)", Kind::kExact, false, "milp", exact, twoOptOnly, std::nullopt},
      {"recursive", "recursive greedy (ours)", Kind::kOptimiser, true, "lazy, local search",
       [](const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
         return recursiveGreedy(p, {o.lazy}, c);
       },
       improveOurs, std::nullopt},
  };
}

}  // namespace

void OptimiserOptions::check() const {
  if (local_search_moves < 0) throw InputError("local_search_moves", toText(local_search_moves), "must not be negative");
  milp.check();
}

const std::vector<PlanMethod>& planMethods() {
  static const std::vector<PlanMethod> table = makeTable();
  return table;
}

std::string planMethodNames() {
  std::string s;
  for (const PlanMethod& m : planMethods()) s += (s.empty() ? "" : "|") + std::string(m.name);
  return s;
}

const PlanMethod& findPlanMethod(const std::string& name, const std::string& field) {
  for (const PlanMethod& m : planMethods())
    if (name == m.name) return m;
  std::string known;
  for (const PlanMethod& m : planMethods()) known += (known.empty() ? "" : ", ") + std::string(m.name);
  throw InputError(field, name, "unknown (known: " + known + ")");
}

}  // namespace plan3d
