#include "planning/milp.hpp"
// GCC 12 reports a bogus -Wfree-nonheap-object in std::vector destructors here (GCC bug 108088).
#pragma GCC diagnostic ignored "-Wfree-nonheap-object"

#include <CbcModel.hpp>
#include <CoinModel.hpp>
#include <OsiClpSolverInterface.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <unordered_map>

#include "core/error.hpp"
#include "core/timer.hpp"
#include "planning/optimizers.hpp"

namespace plan3d {
namespace {

struct MilpResult {
  std::vector<uint32_t> tour;  // start first and last
  bool optimal = false;
  double upper_bound = 0;  // CBC's proven bound on the model's objective (information)
  double incumbent = 0;    // the model's objective of the tour found (no solution: 0)
};

// The orienteering MILP under construction: its CoinModel and what each column stands for.
struct OrienteeringModel {
  CoinModel model;
  int best_views = 0;  // the objective's best views (0: capped totals)
  // Objective terms, negated (CBC minimises), in information units: the additive reward of each
  // node's visit, and the voxels whose cap may bind, with (node, q) for every node that sees them.
  std::vector<double> x_reward;
  std::vector<std::pair<uint32_t, std::vector<std::pair<size_t, uint32_t>>>> saturable;
  std::vector<int> x, u;                // x_i: node i visited; u_i: its MTZ order (non-start nodes)
  std::vector<std::vector<int>> z;      // z_ij: arc i -> j taken (-1: no such arc)
  std::vector<std::vector<double>> d;   // arc lengths
  std::vector<int> y;                   // totals: y_v, the voxel's capped coverage
  std::vector<std::vector<int>> w;      // best views: w_iv, view i counts for voxel v

  int addCol(double lo, double hi, double cost, bool integer) {
    const int c = model.numberColumns();
    model.addColumn(0, nullptr, nullptr, lo, hi, cost, nullptr, integer);
    return c;
  }
  void addRow(const std::vector<int>& cols, const std::vector<double>& vals, double lo, double hi) {
    model.addRow(static_cast<int>(cols.size()), cols.data(), vals.data(), lo, hi);
  }
};

// With `rewards`, the objective is additive; without, the exact coverage objective, linear where
// a voxel's cap is never reached and saturable elsewhere.
void splitObjective(const PlanningProblem& p, const std::vector<uint32_t>& nodes,
                    const std::vector<double>* rewards, OrienteeringModel* m) {
  const size_t n = nodes.size();
  const Objective& obj = p.objective;
  m->x_reward.assign(n, 0.0);
  m->best_views = obj.bestViews();
  const int best_views = m->best_views;
  if (rewards) {
    m->x_reward = *rewards;
    return;
  }
  std::unordered_map<uint32_t, std::vector<std::pair<size_t, uint32_t>>> by_voxel;
  for (size_t i = 0; i < n; ++i)
    obj.graph().observations[nodes[i]].forEachVoxelQ([&](uint32_t id, uint32_t q) { by_voxel[id].emplace_back(i, q); });
  for (auto& [id, seen] : by_voxel) {
    uint64_t sum = 0;
    for (const auto& [i, q] : seen) sum += q;
    // Linear where the cap is never reached: totals within it, or (best views) no more views
    // than count.
    const bool linear = best_views > 0 ? seen.size() <= static_cast<size_t>(best_views) : sum <= obj.capUnits(id);
    if (linear) {
      for (const auto& [i, q] : seen) m->x_reward[i] += obj.unitsToInformation(q);  // never saturates: linear
    } else {
      m->saturable.emplace_back(id, std::move(seen));
    }
  }
  std::sort(m->saturable.begin(), m->saturable.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
}

// The columns, in this order: x, z (arcs within the budget), u, then w or y.
void addVariables(const PlanningProblem& p, const std::vector<uint32_t>& nodes, OrienteeringModel* m) {
  const size_t n = nodes.size();
  const Objective& obj = p.objective;
  m->x.assign(n, -1);
  m->u.assign(n, -1);
  for (size_t i = 0; i < n; ++i) m->x[i] = m->addCol(i == 0 ? 1.0 : 0.0, 1.0, -m->x_reward[i], true);
  m->z.assign(n, std::vector<int>(n, -1));
  m->d.assign(n, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i) {
    const auto from = p.travel.from(nodes[i]);
    for (size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      m->d[i][j] = (*from)[nodes[j]];
      if (std::isfinite(m->d[i][j]) && m->d[i][j] <= p.budget_m) m->z[i][j] = m->addCol(0.0, 1.0, 0.0, true);
    }
  }
  for (size_t i = 1; i < n; ++i) m->u[i] = m->addCol(1.0, static_cast<double>(n - 1), 0.0, false);
  m->w.assign(m->best_views > 0 ? m->saturable.size() : 0, {});
  for (size_t k = 0; k < m->saturable.size(); ++k) {
    if (m->best_views > 0) {
      for (const auto& [i, q] : m->saturable[k].second)
        m->w[k].push_back(m->addCol(0.0, 1.0, -obj.unitsToInformation(q), false));
    } else {
      const double cap = obj.unitsToInformation(obj.capUnits(m->saturable[k].first));
      m->y.push_back(m->addCol(0.0, cap, -1.0, false));
    }
  }
}

// Flow: out(i) = x_i = in(i); the start's out = in <= 1.
void addFlowRows(size_t n, OrienteeringModel* m) {
  const auto& z = m->z;
  for (size_t i = 0; i < n; ++i) {
    std::vector<int> out_c, in_c;
    for (size_t j = 0; j < n; ++j) {
      if (z[i][j] >= 0) out_c.push_back(z[i][j]);
      if (z[j][i] >= 0) in_c.push_back(z[j][i]);
    }
    if (i == 0) {
      m->addRow(out_c, std::vector<double>(out_c.size(), 1.0), 0.0, 1.0);
      std::vector<int> cols = out_c;
      std::vector<double> vals(out_c.size(), 1.0);
      for (int c : in_c) {
        cols.push_back(c);
        vals.push_back(-1.0);
      }
      m->addRow(cols, vals, 0.0, 0.0);
      continue;
    }
    std::vector<int> cols = out_c;
    std::vector<double> vals(out_c.size(), 1.0);
    cols.push_back(m->x[i]);
    vals.push_back(-1.0);
    m->addRow(cols, vals, 0.0, 0.0);
    cols = in_c;
    vals.assign(in_c.size(), 1.0);
    cols.push_back(m->x[i]);
    vals.push_back(-1.0);
    m->addRow(cols, vals, 0.0, 0.0);
  }
}

// MTZ subtour elimination among the non-start nodes.
void addOrderRows(size_t n, OrienteeringModel* m) {
  const auto& z = m->z;
  const auto& u = m->u;
  for (size_t i = 1; i < n; ++i)
    for (size_t j = 1; j < n; ++j) {
      if (i == j || z[i][j] < 0) continue;
      m->addRow({u[i], u[j], z[i][j]}, {1.0, -1.0, static_cast<double>(n - 1)}, -COIN_DBL_MAX,
                static_cast<double>(n - 2));
    }
}

// Budget: the arcs' lengths plus the view cost of every visited non-start node.
void addBudgetRow(const PlanningProblem& p, size_t n, OrienteeringModel* m) {
  std::vector<int> cols;
  std::vector<double> vals;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      if (m->z[i][j] >= 0) {
        cols.push_back(m->z[i][j]);
        vals.push_back(m->d[i][j]);
      }
  if (p.view_cost_m > 0)
    for (size_t i = 1; i < n; ++i) {
      cols.push_back(m->x[i]);
      vals.push_back(p.view_cost_m);
    }
  m->addRow(cols, vals, -COIN_DBL_MAX, p.budget_m);
}

void addCoverageRows(const Objective& obj, OrienteeringModel* m) {
  // Best views: w_iv <= x_i and sum_i w_iv <= xi (the LP of a uniform matroid is integral: for
  // binary x the best w takes the voxel's xi best visited views).
  for (size_t k = 0; k < m->w.size(); ++k) {
    const auto& seen = m->saturable[k].second;
    for (size_t j = 0; j < seen.size(); ++j)
      m->addRow({m->w[k][j], m->x[seen[j].first]}, {1.0, -1.0}, -COIN_DBL_MAX, 0.0);
    m->addRow(m->w[k], std::vector<double>(m->w[k].size(), 1.0), -COIN_DBL_MAX,
              static_cast<double>(m->best_views));
  }
  // Coverage: y_v <= sum_i q_iv x_i.
  for (size_t k = 0; k < m->y.size(); ++k) {
    std::vector<int> cols{m->y[k]};
    std::vector<double> vals{1.0};
    for (const auto& [i, q] : m->saturable[k].second) {
      cols.push_back(m->x[i]);
      vals.push_back(-obj.unitsToInformation(q));
    }
    m->addRow(cols, vals, -COIN_DBL_MAX, 0.0);
  }
}

void configureCbc(CbcModel* cbc, double time_limit_s) {
  cbc->setLogLevel(0);
  cbc->messageHandler()->setLogLevel(0);
  cbc->setMaximumSeconds(std::max(0.1, time_limit_s));
  // CBC checks its time limit between nodes only: on a 60-view Roberts model one node's cut loop
  // ran for over 10 minutes. Few cut passes, and a wall-clock limit on every LP, keep the limit real.
  cbc->setMaximumCutPassesAtRoot(10);
  cbc->setMaximumCutPasses(1);
  // Strong branching solves many LPs per node without looking at the clock (a node took minutes):
  // off, and hot starts short, so every node is a few bounded LP solves.
  cbc->setNumberStrong(0);
  cbc->setNumberBeforeTrust(0);
  cbc->solver()->setIntParam(OsiMaxNumIterationHotStart, 50);
  // And a bound on each LP: a resolve inside one node's cut loop ran for over 10 minutes on the
  // courtyard (CBC then keeps its incumbent: at least the warm start).
  cbc->solver()->setIntParam(OsiMaxNumIteration, 20000);
  if (auto* clp = dynamic_cast<OsiClpSolverInterface*>(cbc->solver()))
    clp->getModelPtr()->setMaximumWallSeconds(std::max(0.1, time_limit_s));
  cbc->setAllowableGap(1e-7);
  cbc->setAllowableFractionGap(1e-9);
}

// A warm start (a feasible tour) gives CBC an incumbent from the first second on, as MILP
// solvers' own heuristics would; without one, large instances may end the time limit empty.
// Tours that use an arc the model lacks are ignored.
void setWarmStart(const Objective& obj, const std::vector<uint32_t>& nodes, const OrienteeringModel& m,
                  const std::vector<uint32_t>& warm_tour, CbcModel* cbc) {
  if (warm_tour.size() < 2) return;
  const size_t n = nodes.size();
  const auto& x = m.x;
  const auto& u = m.u;
  const auto& z = m.z;
  const auto& y = m.y;
  const auto& w = m.w;
  const auto& saturable = m.saturable;
  std::vector<double> sol(static_cast<size_t>(m.model.numberColumns()), 0.0);
  std::unordered_map<uint32_t, size_t> pos;
  for (size_t i = 0; i < n; ++i) pos[nodes[i]] = i;
  for (size_t k = 0; k + 1 < warm_tour.size(); ++k) {
    const auto a = pos.find(warm_tour[k]), b = pos.find(warm_tour[k + 1]);
    if (a == pos.end() || b == pos.end() || a->second == b->second) continue;
    if (z[a->second][b->second] < 0) return;
    sol[z[a->second][b->second]] = 1.0;
  }
  size_t order = 1;
  for (size_t k = 1; k + 1 < warm_tour.size(); ++k) {
    const size_t i = pos.at(warm_tour[k]);
    sol[x[i]] = 1.0;
    sol[u[i]] = static_cast<double>(order++);
  }
  sol[x[0]] = 1.0;
  for (size_t i = 1; i < n; ++i)
    if (sol[x[i]] == 0.0) sol[u[i]] = static_cast<double>(n - 1);
  double value = 0;
  for (size_t k = 0; k < w.size(); ++k) {
    std::vector<std::pair<uint32_t, size_t>> visited;  // (q, index in seen)
    const auto& seen = saturable[k].second;
    for (size_t j = 0; j < seen.size(); ++j)
      if (sol[x[seen[j].first]] > 0.5) visited.emplace_back(seen[j].second, j);
    std::sort(visited.begin(), visited.end(), std::greater<>());
    for (size_t j = 0; j < visited.size() && j < static_cast<size_t>(m.best_views); ++j) {
      sol[w[k][visited[j].second]] = 1.0;
      value -= obj.unitsToInformation(visited[j].first);
    }
  }
  for (size_t k = 0; k < y.size(); ++k) {
    double cover = 0;
    for (const auto& [i, q] : saturable[k].second) cover += sol[x[i]] * obj.unitsToInformation(q);
    sol[y[k]] = std::min(cover, obj.unitsToInformation(obj.capUnits(saturable[k].first)));
  }
  for (size_t i = 0; i < n; ++i) value -= m.x_reward[i] * sol[x[i]];
  for (size_t k = 0; k < y.size(); ++k) value -= sol[y[k]];
  cbc->setBestSolution(sol.data(), static_cast<int>(sol.size()), value, true);
}

// The tour of a solution: the arcs followed from the start (start first and last); just the
// start, twice, without a solution.
std::vector<uint32_t> extractTour(const double* sol, const std::vector<uint32_t>& nodes,
                                  const OrienteeringModel& m) {
  const size_t n = nodes.size();
  std::vector<uint32_t> tour{nodes[0]};
  if (sol == nullptr) {
    tour.push_back(nodes[0]);
    return tour;
  }
  size_t cur = 0;
  for (size_t steps = 0; steps <= n; ++steps) {
    size_t next = n;
    for (size_t j = 0; j < n; ++j)
      if (m.z[cur][j] >= 0 && sol[m.z[cur][j]] > 0.5) next = j;
    if (next == n || next == 0) break;
    tour.push_back(nodes[next]);
    cur = next;
  }
  tour.push_back(nodes[0]);
  return tour;
}

// The orienteering MILP over `nodes` (nodes[0] = the start, also the end). With `rewards`,
// the objective is additive; without, the exact coverage objective.
MilpResult solveOrienteering(const PlanningProblem& p, const std::vector<uint32_t>& nodes,
                             const std::vector<double>* rewards, double time_limit_s,
                             const std::vector<uint32_t>& warm_tour) {
  const size_t n = nodes.size();
  OrienteeringModel m;
  splitObjective(p, nodes, rewards, &m);
  addVariables(p, nodes, &m);
  addFlowRows(n, &m);
  addOrderRows(n, &m);
  addBudgetRow(p, n, &m);
  addCoverageRows(p.objective, &m);

  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  solver.loadFromCoinModel(m.model);
  CbcModel cbc(solver);
  configureCbc(&cbc, time_limit_s);
  setWarmStart(p.objective, nodes, m, warm_tour, &cbc);
  cbc.branchAndBound();
  MilpResult result;
  result.optimal = cbc.isProvenOptimal();
  result.tour = extractTour(cbc.bestSolution(), nodes, m);
  // CBC minimises the negated objective: its best possible value bounds the maximum.
  // A valid lower bound on the minimised objective. Proven: the incumbent's value. Stopped early,
  // getBestPossibleObjValue() is not one (it falls back to the incumbent), so the root LP's after
  // cuts or the plain LP relaxation's; none at all: +infinity upper bound.
  double lower = -COIN_DBL_MAX;
  for (const double b : {cbc.rootObjectiveAfterCuts(), cbc.getContinuousObjective()})
    if (std::isfinite(b) && std::abs(b) < 1e40) lower = std::max(lower, b);
  result.upper_bound = -lower;
  // The incumbent's model value from its columns (CBC reports 1e50 for a warm start it kept).
  if (const double* sol = cbc.bestSolution()) {
    const double* c = cbc.getObjCoefficients();
    double value = 0;
    for (int j = 0; j < cbc.getNumCols(); ++j) value += c[j] * sol[j];
    result.incumbent = -value;
  }
  return result;
}

double remainingSeconds(const PlannerControl& control, double limit_s) {
  if (control.deadline == std::chrono::steady_clock::time_point::max()) return limit_s;
  const double left = std::chrono::duration<double>(control.deadline - std::chrono::steady_clock::now()).count();
  return std::min(limit_s, std::max(0.1, left));
}

}  // namespace

void MilpParams::check() const {
  requireInRange(time_limit_s, 0.1, 86400.0, "milp.time_limit");
  if (reduced_candidates < 2 || reduced_candidates > 2000)
    throw InputError("milp.reduced_candidates", toText(reduced_candidates), "must be within [2, 2000]");
}

ViewpointPath exactOrienteering(const PlanningProblem& problem, const MilpParams& params, const PlannerControl& control,
                                const std::vector<uint32_t>& warm_tour, double* upper_bound) {
  params.check();
  Stopwatch watch;
  ViewpointPath path;
  path.method = "exact MILP";
  if (!checkProblem(problem, &path)) return path;
  if (problem.start != problem.end) throw std::logic_error("exactOrienteering: closed tours only");
  std::vector<uint32_t> nodes{problem.start};
  const auto from_start = problem.travel.from(problem.start);
  for (uint32_t v = 0; v < problem.objective.viewCount(); ++v) {
    if (v != problem.start && problem.isAllowed(v) && 2 * (*from_start)[v] + problem.view_cost_m <= problem.budget_m)
      nodes.push_back(v);
  }
  const MilpResult r =
      solveOrienteering(problem, nodes, nullptr, remainingSeconds(control, params.time_limit_s), warm_tour);
  path.views = r.tour;
  path.status = r.optimal ? PlanStatus::kComplete : PlanStatus::kTimeout;
  finishPath(problem, &path);
  // The model leaves out what no choice changes (the start's own information, fully covered
  // voxels): that constant is the tour's objective minus the model's value of it.
  if (upper_bound)
    *upper_bound = r.optimal ? path.objective : r.upper_bound + (path.objective - r.incumbent);
  path.seconds = watch.seconds();
  return path;
}

ViewpointPath robertsMilp(const PlanningProblem& problem, const MilpParams& params, const PlannerControl& control) {
  params.check();
  Stopwatch watch;
  ViewpointPath path;
  path.method = "Roberts-style MILP";
  problem.objective.resetEvaluations();
  if (!checkProblem(problem, &path)) return path;
  if (problem.start != problem.end) throw std::logic_error("robertsMilp: closed tours only");
  // Reduced set: greedy by marginal gain (lazy), ignoring travel, among reachable candidates.
  const Objective& obj = problem.objective;
  const auto from_start = problem.travel.from(problem.start);
  Coverage coverage = obj.emptyCoverage();
  obj.add(problem.start, coverage);
  std::vector<std::pair<uint64_t, uint32_t>> heap;  // (bound, view)
  for (uint32_t v = 0; v < obj.viewCount(); ++v) {
    if (v == problem.start || !problem.isAllowed(v)) continue;
    if (!(2 * (*from_start)[v] + problem.view_cost_m <= problem.budget_m)) continue;
    heap.emplace_back(obj.gainUnits(v, coverage), v);
  }
  auto cmp = [](const auto& a, const auto& b) { return a.first < b.first || (a.first == b.first && a.second > b.second); };
  std::make_heap(heap.begin(), heap.end(), cmp);
  std::vector<uint32_t> nodes{problem.start};
  std::vector<double> rewards{0.0};
  while (!heap.empty() && static_cast<int>(nodes.size()) <= params.reduced_candidates) {
    std::pop_heap(heap.begin(), heap.end(), cmp);
    auto top = heap.back();
    heap.pop_back();
    const uint64_t g = obj.gainUnits(top.second, coverage);
    if (!heap.empty() && cmp(std::make_pair(g, top.second), heap.front())) {
      heap.emplace_back(g, top.second);  // stale: back in with its fresh gain
      std::push_heap(heap.begin(), heap.end(), cmp);
      continue;
    }
    if (g == 0) break;
    nodes.push_back(top.second);
    rewards.push_back(obj.unitsToInformation(g));  // the additive approximation
    obj.add(top.second, coverage);
  }
  // Warm start: cost-benefit next best view over the reduced set.
  PlanningProblem reduced = problem;
  reduced.allowed.assign(obj.viewCount(), 0);
  for (uint32_t v : nodes) reduced.allowed[v] = 1;
  const ViewpointPath warm = nextBestView(reduced, {true, true}, control);
  const MilpResult r =
      solveOrienteering(problem, nodes, &rewards, remainingSeconds(control, params.time_limit_s), warm.views);
  path.views = r.tour;
  path.status = r.optimal ? PlanStatus::kComplete : PlanStatus::kTimeout;
  finishPath(problem, &path);
  path.evaluations = obj.evaluations();
  path.seconds = watch.seconds();
  return path;
}

}  // namespace plan3d
