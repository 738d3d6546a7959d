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
  bool lazy = true;  ///< lazy evaluation (recursive, greedy, cost-benefit, greedy tour)
  int local_search_moves = 1000;  ///< +improved and portfolio: remove-and-reinsert moves (0: none)
  /// +improved and portfolio: local search effort, in candidate-edge pairs of cheapest insertion:
  /// bounds it on large graphs
  uint64_t local_search_work = 1000000000ull;
  bool parallel_seeds = true;  ///< portfolio: plan and improve its seeds in parallel (TBB)
  /// +improved and portfolio: each local-search move refills from its round's insertion table
  /// and coverage; false rescans and re-adds everything per move (the slower form, same plans)
  bool incremental_local_search = true;
  /// Travel distances kept in memory: rows of one float per graph node, one per source asked
  /// for. 512 MB holds every row of a 10,000-candidate graph (400 MB), so the portfolio's four
  /// seeds at long budgets never compute a row twice.
  double distance_cache_mb = 512;
  MilpParams milp;
  void check() const;
  /// How many sources' distance rows distance_cache_mb holds on a graph of `nodes` nodes.
  size_t distanceCacheSources(size_t nodes) const;
  template <class V>
  void fields(V&& v) {
    v(Field{"lazy", "plain", "plain instead of lazy gain evaluation"}, lazy);
    v(Field{"local_search_moves", "local-search", "local search moves of +improved methods (0: none)"},
      local_search_moves);
    v(Field{"local_search_work", "", "local search effort bound (insertion costs)"}, local_search_work);
    v(Field{"parallel_seeds", "sequential-seeds", "portfolio: its seeds one after the other, not in parallel"},
      parallel_seeds);
    v(Field{"incremental_local_search", "full-rescan-local-search",
            "local search: rescan every edge and re-add every view per move (slower, same plans)"},
      incremental_local_search);
    v(Field{"distance_cache_mb", "distance-cache-mb", "travel distances kept in memory (MB)"}, distance_cache_mb);
    v(Field{"milp", "", "MILP"}, milp);
  }
};

struct PlanMethod {
  enum class Kind {
    kOptimiser,  ///< plans on the candidate graph
    kExact,      ///< the true optimum of small graphs (tests, the optimality gap)
    kPattern     ///< flies a regular pattern (added to the graph)
  };
  std::string name;   ///< --method
  std::string label;  ///< row of the results tables
  Kind kind;
  bool in_bench;      ///< a row of `plan3d bench`
  std::string uses;   ///< the settings it reads, for --help
  /// Plans on the problem (its allowed nodes). Patterns are planned by the pipeline.
  std::function<ViewpointPath(const PlanningProblem&, const OptimiserOptions&, const PlannerControl&)> run;
  /// Improves the path with the same budget; `seed` names the path that was kept. Empty for the
  /// methods as published (and the patterns).
  std::function<void(const PlanningProblem&, const OptimiserOptions&, const PlannerControl&, ViewpointPath*,
                     std::string* seed)>
      improve;
  std::optional<PatternKind> pattern;
  /// The method as published whose path `improve` starts from (the portfolio: its first seed's,
  /// the recursion's); empty if none. A caller that planned that method on the same problem
  /// (`plan3d bench`) hands its path over instead of planning it again.
  std::string improves;
};

/// The help every `+improved` method and each of the portfolio's seeds gets, the same for all:
/// 2-opt, budget filling (what 2-opt freed), 2-opt, local search (removeReinsert).
void improvePath(const PlanningProblem& problem, const OptimiserOptions& options, const PlannerControl& control,
                 ViewpointPath* path);

/// The portfolio's seed methods, in order (a tie keeps the earlier one).
const std::vector<std::string>& portfolioSeeds();

/// Every method, in the results tables' order: the patterns; each graph method as published and
/// as `<name>+improved`; the portfolio (the best of its seeds' improved paths); the exact optimum.
const std::vector<PlanMethod>& planMethods();
/// Throws InputError naming `field` and the known methods.
const PlanMethod& findPlanMethod(const std::string& name, const std::string& field = "method");
/// "a|b|c": the names, for --help.
std::string planMethodNames();
/// --method's help: the names and what "as published", "+improved" and "portfolio" mean.
std::string planMethodHelp();

}  // namespace plan3d
