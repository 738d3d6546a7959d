#pragma once
/// Orienteering as a mixed-integer linear program, solved with COIN-OR CBC.
///
/// Over a set N of candidates (the start included) and their shortest-path distances d_ij:
///   x_i (visit i), z_ij (fly i -> j), u_i (Miller-Tucker-Zemlin order), y_v (coverage of voxel v)
///   flow:   sum_j z_ij = x_i = sum_j z_ji            (the start: out = in <= 1)
///   MTZ:    u_i - u_j + (n - 1) z_ij <= n - 2         (no tour that misses the start)
///   budget: sum d_ij z_ij + view_cost * sum_{i != start} x_i <= B
///   exact objective (Eq. 2, 4):  max sum_v y_v,  y_v <= cap_v,  y_v <= sum_i q_iv x_i
///     (a voxel that can never saturate contributes linearly and needs no y_v)
///   exact objective, best views: max sum_v sum_i q_iv w_iv,  w_iv <= x_i,  sum_i w_iv <= xi
///     (integral for binary x: the voxel's xi best visited views)
///   additive objective:          max sum_i r_i x_i

#include "planning/problem.hpp"

namespace plan3d {

struct MilpParams {
  double time_limit_s = 60.0;
  /// Roberts-style baseline: the candidates kept (best marginal gains in greedy order).
  int reduced_candidates = 60;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"time_limit_s", "milp-time", "MILP time limit (s)"}, time_limit_s);
    v(Field{"reduced_candidates", "milp-candidates", "Roberts-style MILP: candidates kept"}, reduced_candidates);
  }
};

/// The true optimum of the submodular objective (for small instances: the problem's allowed set,
/// e.g. 15-25 candidates). Status kComplete when CBC proved optimality, kTimeout otherwise.
/// Closed tours only (start == end).
/// `warm_tour` (a feasible closed tour, e.g. a heuristic's) gives CBC an incumbent; if
/// `upper_bound` is given it receives CBC's proven bound on the optimum's objective (the optimum
/// itself when the status is kComplete), so a heuristic's gap is proven even where CBC times out.
ViewpointPath exactOrienteering(const PlanningProblem& problem, const MilpParams& params = {},
                                const PlannerControl& control = {}, const std::vector<uint32_t>& warm_tour = {},
                                double* upper_bound = nullptr);

/// Roberts et al. 2017 style baseline: a reduced candidate set, rewards made additive (each
/// view's marginal gain in greedy order), an orienteering MILP under a time limit (the paper gave
/// Gurobi 10 minutes; we give CBC params.time_limit_s).
ViewpointPath robertsMilp(const PlanningProblem& problem, const MilpParams& params = {},
                          const PlannerControl& control = {});

}  // namespace plan3d
