#include "planning/methods.hpp"

#include <tbb/parallel_for.h>

#include "core/error.hpp"
#include "planning/optimizers.hpp"

namespace plan3d {
namespace {

using Kind = PlanMethod::Kind;

using RunFn = std::function<ViewpointPath(const PlanningProblem&, const OptimiserOptions&, const PlannerControl&)>;

ViewpointPath runRecursive(const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
  return recursiveGreedy(p, {o.lazy}, c);
}
ViewpointPath runGreedy(const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
  return nextBestView(p, {false, o.lazy}, c);
}
ViewpointPath runCostBenefit(const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
  return nextBestView(p, {true, o.lazy}, c);
}
ViewpointPath runGreedyTour(const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
  return greedyTour(p, {false, o.lazy}, c);
}
ViewpointPath runMilp(const PlanningProblem& p, const OptimiserOptions& o, const PlannerControl& c) {
  return robertsMilp(p, o.milp, c);
}

void improveOne(const PlanningProblem& problem, const OptimiserOptions& o, const PlannerControl& ctl,
                ViewpointPath* path, std::string*) {
  improvePath(problem, o, ctl, path);
}

// The portfolio: the recursion's path (the one planJob ran) improved, and each other seed run and
// improved the same way; the best objective is kept (a tie keeps the earlier seed) and `seed`
// names it. At tight budgets the recursion's first middle (the best view anywhere in reach) can
// cost half the budget, where cost-benefit creeps outward from the start; with best views the
// greedy insertion tour, improved, is often ahead. By construction never below any of its seeds'
// +improved methods. The seeds are independent: with parallel_seeds they run as TBB tasks (the
// same paths, the problem is read-only and every step deterministic); progress is then not
// reported from the workers.
void improvePortfolio(const PlanningProblem& problem, const OptimiserOptions& o, const PlannerControl& ctl,
                      ViewpointPath* path, std::string* seed) {
  const std::vector<std::string>& seeds = portfolioSeeds();
  std::vector<ViewpointPath> paths(seeds.size());
  paths[0] = std::move(*path);
  const size_t recursion_evaluations = paths[0].evaluations;
  const size_t evaluations0 = problem.objective.evaluations();
  PlannerControl quiet = ctl;
  quiet.progress = nullptr;
  const PlannerControl& seed_ctl = o.parallel_seeds ? quiet : ctl;
  auto plan = [&](size_t i) {
    if (i > 0) paths[i] = findPlanMethod(seeds[i]).run(problem, o, seed_ctl);
    if (paths[i].views.size() >= 2) improvePath(problem, o, seed_ctl, &paths[i]);
  };
  if (o.parallel_seeds) {
    tbb::parallel_for(size_t{0}, seeds.size(), plan);
  } else {
    for (size_t i = 0; i < seeds.size(); ++i) plan(i);
  }
  size_t best = 0;
  for (size_t i = 1; i < seeds.size(); ++i)
    if (paths[i].views.size() >= 2 && paths[i].objective > paths[best].objective) best = i;
  *path = std::move(paths[best]);
  *seed = seeds[best];
  path->evaluations = recursion_evaluations + (problem.objective.evaluations() - evaluations0);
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
  std::vector<PlanMethod> table = {
      pattern("circle", PatternKind::kCircle),
      pattern("meander", PatternKind::kMeander),
      pattern("hemisphere", PatternKind::kHemisphere),
  };
  // Each graph method as published, then with the same help as every other (+improved).
  struct Graph {
    const char* name;
    const char* label;
    const char* uses;
    RunFn run;
  };
  const Graph graph_methods[] = {
      {"greedy", "next best view", "lazy", runGreedy},
      {"cost-benefit", "cost-benefit", "lazy", runCostBenefit},
      {"greedy-tour", "greedy tour (prototype)", "lazy", runGreedyTour},
      {"milp", "Roberts et al. style MILP", "milp", runMilp},
      {"recursive", "recursive greedy (ours)", "lazy", runRecursive},
  };
  for (const Graph& g : graph_methods) {
    table.push_back({g.name, g.label, Kind::kOptimiser, true, g.uses, g.run, nullptr, std::nullopt});
    table.push_back({std::string(g.name) + "+improved", std::string(g.label) + " +improved", Kind::kOptimiser, true,
                     std::string(g.uses) + ", local search", g.run, improveOne, std::nullopt, g.name});
  }
  table.push_back({"portfolio", "portfolio (best improved path)", Kind::kOptimiser, true, "lazy, local search",
                   runRecursive, improvePortfolio, std::nullopt, "recursive"});
  table.push_back({"best-greedy", "best of greedy and cost-benefit", Kind::kOptimiser, false, "",
                   [](const PlanningProblem& p, const OptimiserOptions&, const PlannerControl& c) {
                     return bestOfGreedyAndCostBenefit(p, c);
                   },
                   nullptr, std::nullopt});
  table.push_back({"exact", "exact optimum (CBC)", Kind::kExact, false, "milp", exact, nullptr, std::nullopt});
  return table;
}

}  // namespace

void improvePath(const PlanningProblem& problem, const OptimiserOptions& o, const PlannerControl& ctl,
                 ViewpointPath* p) {
  twoOpt(problem, p);
  fillBudget(problem, p, ctl);
  twoOpt(problem, p);
  removeReinsert(problem, p, static_cast<size_t>(o.local_search_moves), o.local_search_work, ctl,
                 o.incremental_local_search);
}

const std::vector<std::string>& portfolioSeeds() {
  // Every graph method but the MILP (CBC's minutes would dominate the portfolio's time).
  static const std::vector<std::string> seeds = {"recursive", "cost-benefit", "greedy-tour", "greedy"};
  return seeds;
}

void OptimiserOptions::check() const {
  if (local_search_moves < 0) throw InputError("local_search_moves", toText(local_search_moves), "must not be negative");
  requireInRange(distance_cache_mb, 1.0, 1048576.0, "distance_cache_mb");
  milp.check();
}

size_t OptimiserOptions::distanceCacheSources(size_t nodes) const {
  const double row_bytes = 4.0 * static_cast<double>(std::max<size_t>(nodes, 1));
  return std::max<size_t>(1, static_cast<size_t>(distance_cache_mb * 1048576.0 / row_bytes));
}

const std::vector<PlanMethod>& planMethods() {
  static const std::vector<PlanMethod> table = makeTable();
  return table;
}

std::string planMethodNames() {
  std::string s;
  for (const PlanMethod& m : planMethods()) s += (s.empty() ? "" : "|") + m.name;
  return s;
}

std::string planMethodHelp() {
  std::string seeds;
  for (const std::string& s : portfolioSeeds()) seeds += (seeds.empty() ? "" : ", ") + s;
  // The MILP gets a word of its own: as published it is weak (docs/RESULTS.md) through its
  // reduced set and CBC's time limit, not through the solver.
  return "planning method: NAME is the method as published, NAME+improved the same with 2-opt, "
         "budget filling and local search, portfolio the best improved path of " +
         seeds +
         "; milp: CBC on a reduced candidate set within the MILP time limit (compare it as "
         "milp+improved). One of " +
         planMethodNames();
}

const PlanMethod& findPlanMethod(const std::string& name, const std::string& field) {
  for (const PlanMethod& m : planMethods())
    if (name == m.name) return m;
  std::string known;
  for (const PlanMethod& m : planMethods()) known += (known.empty() ? "" : ", ") + m.name;
  throw InputError(field, name, "unknown (known: " + known + ")");
}

}  // namespace plan3d
