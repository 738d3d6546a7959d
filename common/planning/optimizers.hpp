#pragma once
/// Path optimisers over a PlanningProblem.

#include "planning/problem.hpp"

namespace plan3d {

/// Recursive greedy orienteering, adapted from Chekuri & Pal 2005 (Plan3D, Alg. 1):
/// recursiveGreedy(V, Vs, Ve, B) picks as the middle viewpoint the reachable one
/// (d(Vs, Vm) + d(Vm, Ve) <= B, graph shortest paths) of maximum gain given V, recurses on the
/// first part with B / 2 and gives the second part B minus what the first part used; it stops
/// where nothing is reachable. With lazy evaluation (Plan3D Sec. 7) each recursion step copies a
/// list of (viewpoint, gain bound) sorted by bound and re-evaluates its head, bubbling it down
/// once per re-evaluation, until the head stays; unreachable entries are skipped. Lazy and plain
/// evaluation give identical paths.
struct RecursiveGreedyParams {
  bool lazy = true;
};
ViewpointPath recursiveGreedy(const PlanningProblem& problem, const RecursiveGreedyParams& params = {},
                              const PlannerControl& control = {});

struct GreedyParams {
  bool cost_benefit = false;  ///< maximise gain per added travel cost instead of gain
  bool lazy = true;
};
/// Next best view (greedy) and cost-benefit (Wolsey 1982; Zhang & Vorobeychik 2016): from the
/// current viewpoint, fly to the reachable viewpoint of maximum gain (or gain per metre of
/// travel to it), as long as the way back to the end still fits the budget.
ViewpointPath nextBestView(const PlanningProblem& problem, const GreedyParams& params = {},
                           const PlannerControl& control = {});
/// The better of greedy and cost-benefit (the combination with a constant-factor guarantee).
ViewpointPath bestOfGreedyAndCostBenefit(const PlanningProblem& problem, const PlannerControl& control = {});
/// Greedy tour, as the authors' public prototype plans (lazy greedy with a TSP tour): keep adding
/// the viewpoint of maximum gain (or gain per added travel), inserted where it adds the least
/// travel, while the tour stays within the budget. A stronger baseline than next best view.
ViewpointPath greedyTour(const PlanningProblem& problem, const GreedyParams& params = {},
                         const PlannerControl& control = {});

/// 2-opt on the order of a path's viewpoints (its ends stay): reverses segments while that
/// shortens the travel. The set of views, hence the objective, is unchanged.
void twoOpt(const PlanningProblem& problem, ViewpointPath* path);

/// Adds viewpoints into a path's spare budget: repeatedly the one of maximum gain, where it adds
/// the least travel. Used after 2-opt has shortened a path.
void fillBudget(const PlanningProblem& problem, ViewpointPath* path, const PlannerControl& control = {});

/// A local-search move: take the views [i, i + len) out of a path.
struct RemovalMove {
  double score;  ///< objective lost per metre of travel freed (units / m): lower first
  size_t i, len;
};
/// removeReinsert's moves on a path (interior runs of 1, 2, 4 or 8 views), cheapest removals
/// first (ties: by position, then length). `all`: the coverage of the path's views but its last.
std::vector<RemovalMove> rankRemovalMoves(const PlanningProblem& problem, const std::vector<uint32_t>& views,
                                          const Coverage& all);

/// Local search on a path: remove a run of 1, 2, 4 or 8 consecutive views (those that lose the
/// least objective per metre of travel they free first), 2-opt, refill the budget by insertion,
/// 2-opt; keep the result if its objective is higher; repeat until no move helps, `max_moves`
/// moves were tried, `max_work` insertion costs were computed (the effort bound on large graphs),
/// or the control stops it. Never lowers the objective; deterministic. `incremental`: a move's
/// refill starts from the round's insertion table and coverage (false: from scratch; same path).
void removeReinsert(const PlanningProblem& problem, ViewpointPath* path, size_t max_moves,
                    uint64_t max_work = 3000000000ull, const PlannerControl& control = {}, bool incremental = true);

/// The node with the largest information of its own (a start when none is given), among the
/// nodes of the largest connected component.
uint32_t bestStartView(const Objective& objective);

}  // namespace plan3d
