#pragma once
/// The planning methods, one table entry each: its name (`--method`), its label in the results
/// tables, its kind, the settings it reads, and how it runs and improves a path. The command
/// line's --help and validation, the pipeline's dispatch and the bench's rows all come from it.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/fields.hpp"
#include "planning/milp.hpp"
#include "planning/patterns.hpp"
#include "planning/problem.hpp"

namespace plan3d {

/// The optimisers' settings.
struct OptimiserOptions {
  bool lazy = true;     ///< lazy evaluation (recursive, greedy, cost-benefit, greedy tour)
  bool improve = true;  ///< 2-opt for every method; ours also fills the budget and searches locally
  int local_search_moves = 1000;  ///< ours: remove-and-reinsert moves (0: none)
  /// ours: local search effort, in candidate-edge pairs of cheapest insertion: bounds it on large graphs
  uint64_t local_search_work = 1000000000ull;
  MilpParams milp;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"lazy", "plain", "plain instead of lazy gain evaluation"}, lazy);
    v(Field{"improve", "no-improve", "skip 2-opt, budget filling and local search (ablation)"}, improve);
    v(Field{"local_search_moves", "local-search", "local search moves for ours (0: none)"}, local_search_moves);
    v(Field{"local_search_work", "", "local search effort bound (insertion costs)"}, local_search_work);
    v(Field{"milp", "", "MILP"}, milp);
  }
};

struct PlanMethod {
  enum class Kind {
    kOptimiser,  ///< plans on the candidate graph
    kExact,      ///< the true optimum of small graphs (tests, the optimality gap)
    kPattern     ///< flies a regular pattern (added to the graph)
  };
  const char* name;   ///< --method
  const char* label;  ///< row of the results tables
  Kind kind;
  bool in_bench;      ///< a row of `plan3d bench`
  const char* uses;   ///< the settings it reads, for --help
  /// Plans on the problem (its allowed nodes). Patterns are planned by the pipeline.
  std::function<ViewpointPath(const PlanningProblem&, const OptimiserOptions&, const PlannerControl&)> run;
  /// Improves the path with the same budget; `seed` names the path that was kept.
  std::function<void(const PlanningProblem&, const OptimiserOptions&, const PlannerControl&, ViewpointPath*,
                     std::string* seed)>
      improve;
  std::optional<PatternKind> pattern;
};

/// Every method, in the results tables' order.
const std::vector<PlanMethod>& planMethods();
/// Throws InputError naming `field` and the known methods.
const PlanMethod& findPlanMethod(const std::string& name, const std::string& field = "method");
/// "a|b|c": the names, for --help.
std::string planMethodNames();

}  // namespace plan3d
