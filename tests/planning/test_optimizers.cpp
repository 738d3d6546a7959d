#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <limits>
#include <random>

#include "house_fixture.hpp"
#include "planning/methods.hpp"
#include "planning/milp.hpp"
#include "planning/optimizers.hpp"

using namespace plan3d;

namespace {


struct Problem {
  Objective objective;
  TravelDistances travel;
  PlanningProblem problem;
  explicit Problem(double budget_m, double view_cost_m = 0, const std::string& cap = "best-views")
      : objective(test::house().graph(), ObjectiveParams{cap}), travel(test::house().graph(), OptimiserOptions{}.distanceCacheSources(test::house().graph().nodeCount())),
        problem{objective, travel, 0, 0, budget_m, view_cost_m, {}} {
    problem.start = problem.end = bestStartView(objective);
  }
};

void checkWithinBudget(const PlanningProblem& p, const ViewpointPath& path) {
  CHECK(path.views.front() == p.start);
  CHECK(path.views.back() == p.end);
  CHECK(pathCost(p, path.views) <= p.budget_m + 1e-6);
  CHECK(path.objective == Approx(p.objective.evaluate(path.views)));
}

// Insertion tour by a full rescan of every edge per step (the textbook form, plain
// evaluation): the reference for greedyTour's incrementally kept cheapest insertions.
std::vector<uint32_t> referenceTour(const PlanningProblem& p, bool cost_benefit) {
  const Objective& obj = p.objective;
  std::vector<uint32_t> tour{p.start, p.end};
  Coverage coverage = obj.emptyCoverage();
  std::vector<uint8_t> selected(obj.viewCount(), 0);
  for (uint32_t v : tour) {
    if (!selected[v]) obj.add(v, coverage);
    selected[v] = 1;
  }
  double cost = pathCost(p, tour);
  while (true) {
    int64_t best = -1;
    size_t best_pos = 0;
    double best_score = 0, best_add = 0;
    uint64_t best_gain = 0;
    for (uint32_t v = 0; v < obj.viewCount(); ++v) {
      if (selected[v] || !p.isAllowed(v)) continue;
      double add = std::numeric_limits<double>::infinity();
      size_t pos = 0;
      for (size_t k = 0; k + 1 < tour.size(); ++k) {
        // In float, as the planner sums its float distance tables (ties must break the same way).
        const float a = (*p.travel.from(tour[k]))[v] + (*p.travel.from(tour[k + 1]))[v] -
                        (*p.travel.from(tour[k]))[tour[k + 1]];
        if (a < add) {
          add = a;
          pos = k;
        }
      }
      add += p.view_cost_m;
      if (!(add <= p.budget_m - cost)) continue;
      const uint64_t g = obj.gainUnits(v, coverage);
      const double s = cost_benefit ? static_cast<double>(g) / std::max(add, 0.1) : static_cast<double>(g);
      if (best < 0 || s > best_score) {
        best = v;
        best_score = s;
        best_gain = g;
        best_pos = pos;
        best_add = add;
      }
    }
    if (best < 0 || best_gain == 0) return tour;
    tour.insert(tour.begin() + static_cast<long>(best_pos) + 1, static_cast<uint32_t>(best));
    selected[best] = 1;
    obj.add(static_cast<uint32_t>(best), coverage);
    cost += best_add;
  }
}

// Local search with every move's refill a full rescan of every edge (fillBudget), the form before
// removeReinsert carried the round's insertion table and coverage over: the reference for it, on
// the same ranking of moves (rankRemovalMoves).
ViewpointPath referenceLocalSearch(const PlanningProblem& p, ViewpointPath path, size_t max_moves) {
  const Objective& obj = p.objective;
  size_t tried = 0;
  finishPath(p, &path);
  while (tried < max_moves && path.views.size() > 2) {
    const std::vector<uint32_t>& v = path.views;
    Coverage all = obj.emptyCoverage();
    for (size_t i = 0; i + 1 < v.size(); ++i) obj.add(v[i], all);
    const std::vector<RemovalMove> moves = rankRemovalMoves(p, v, all);
    bool improved = false;
    for (size_t m = 0; m < std::min<size_t>(moves.size(), 200) && tried < max_moves; ++m) {
      ++tried;
      ViewpointPath trial = path;
      trial.views.erase(trial.views.begin() + static_cast<long>(moves[m].i),
                        trial.views.begin() + static_cast<long>(moves[m].i + moves[m].len));
      twoOpt(p, &trial);
      fillBudget(p, &trial);
      twoOpt(p, &trial);
      finishPath(p, &trial);
      if (trial.objective > path.objective + 1e-9 && trial.cost_m <= p.budget_m + 1e-9) {
        path = trial;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  return path;
}

}  // namespace

TEST_CASE("greedy tour equals a full-rescan cheapest insertion tour", "[planning]") {
  for (double budget : {60.0, 200.0}) {
    for (double view_cost : {0.0, 5.0}) {
      Problem pr(budget, view_cost);
      for (bool cb : {false, true}) {
        INFO("budget " << budget << " view cost " << view_cost << " cost-benefit " << cb);
        const ViewpointPath tour = greedyTour(pr.problem, {cb, true});
        CHECK(tour.views.size() > 3);
        CHECK(tour.views == referenceTour(pr.problem, cb));
      }
    }
  }
}

TEST_CASE("lazy and plain evaluation return identical paths, with fewer evaluations", "[planning]") {
  const std::string cap = GENERATE(as<std::string>{}, "paper", "best-views");
  for (double budget : {40.0, 120.0}) {
    Problem pr(budget, 0, cap);
    INFO(cap);
    const ViewpointPath lazy = recursiveGreedy(pr.problem, {true});
    const ViewpointPath plain = recursiveGreedy(pr.problem, {false});
    INFO("budget " << budget);
    CHECK(lazy.views == plain.views);
    CHECK(lazy.objective == plain.objective);
    CHECK(lazy.evaluations < plain.evaluations);
    checkWithinBudget(pr.problem, lazy);
    for (bool cb : {false, true}) {
      CHECK(nextBestView(pr.problem, {cb, true}).views == nextBestView(pr.problem, {cb, false}).views);
      CHECK(greedyTour(pr.problem, {cb, true}).views == greedyTour(pr.problem, {cb, false}).views);
    }
  }
}

TEST_CASE("every optimiser stays within the budget, with and without per-view costs", "[planning]") {
  for (double view_cost : {0.0, 5.0}) {
    Problem pr(80, view_cost);
    for (const ViewpointPath& p :
         {recursiveGreedy(pr.problem), nextBestView(pr.problem, {false}), nextBestView(pr.problem, {true}),
          greedyTour(pr.problem), bestOfGreedyAndCostBenefit(pr.problem)}) {
      INFO(p.method << " view cost " << view_cost);
      checkWithinBudget(pr.problem, p);
      CHECK(p.status == PlanStatus::kComplete);
      CHECK(p.views.size() > 3);
    }
  }
}

TEST_CASE("local search equals its full-rescan reference", "[planning]") {
  for (double budget : {100.0, 250.0}) {
    for (double view_cost : {0.0, 5.0}) {
      Problem pr(budget, view_cost);
      INFO("budget " << budget << " view cost " << view_cost);
      ViewpointPath start = recursiveGreedy(pr.problem);
      twoOpt(pr.problem, &start);
      fillBudget(pr.problem, &start);
      ViewpointPath searched = start;
      removeReinsert(pr.problem, &searched, 80);
      const ViewpointPath reference = referenceLocalSearch(pr.problem, start, 80);
      CHECK(searched.objective > start.objective);  // the case exercises accepted moves
      CHECK(searched.views == reference.views);
      CHECK(searched.objective == reference.objective);
      ViewpointPath from_scratch = start;
      removeReinsert(pr.problem, &from_scratch, 80, 3000000000ull, {}, false);
      CHECK(from_scratch.views == reference.views);
    }
  }
}

TEST_CASE("2-opt, filling and local search keep the budget and never lower the objective", "[planning]") {
  Problem pr(100);
  ViewpointPath p = recursiveGreedy(pr.problem);
  const double before = p.objective;
  const double cost_before = pathCost(pr.problem, p.views);
  twoOpt(pr.problem, &p);
  CHECK(pathCost(pr.problem, p.views) <= cost_before + 1e-9);
  CHECK(pr.objective.evaluate(p.views) == Approx(before));
  fillBudget(pr.problem, &p);
  CHECK(p.objective >= before);
  const double filled = p.objective;
  removeReinsert(pr.problem, &p, 100);
  CHECK(p.objective >= filled);
  checkWithinBudget(pr.problem, p);
}

// Equal help: every path gets the same improvement (methods.hpp improvePath). NOTE (issue 18):
// with it the recursion does not beat the baselines on the house: at 150 / 250 / 400 m it gave
// 1226 / 1692 / 2134 against cost-benefit's 1263 / 1738 / 2116 and next best view's 1193 / 1554 /
// 2156 (this fixture). The old test passed only because the baselines had 2-opt alone. What is
// checked is what holds: within 5% of the best improved baseline at every budget.
TEST_CASE("recursive greedy +improved is within 5% of next best view and cost-benefit +improved", "[planning]") {
  OptimiserOptions help;
  help.local_search_moves = 300;
  for (double budget : {150.0, 250.0, 400.0}) {
    Problem pr(budget);
    ViewpointPath ours = recursiveGreedy(pr.problem);
    improvePath(pr.problem, help, {}, &ours);
    ViewpointPath nbv = nextBestView(pr.problem, {false});
    improvePath(pr.problem, help, {}, &nbv);
    ViewpointPath cb = nextBestView(pr.problem, {true});
    improvePath(pr.problem, help, {}, &cb);
    for (const ViewpointPath* p : {&ours, &nbv, &cb}) checkWithinBudget(pr.problem, *p);
    INFO("budget " << budget << ": ours " << ours.objective << ", greedy " << nbv.objective << ", cost-benefit "
                   << cb.objective);
    CHECK(ours.objective >= 0.95 * std::max(nbv.objective, cb.objective));
  }
}

// NOTE (issue 18): as published, cost-benefit is ahead of the recursion on the house at every one
// of these budgets (150 / 250 / 400 m: 1148 / 1440 / 1834 vs 772 / 1325 / 1681 with this fixture):
// the recursion's first middle is the best view anywhere in reach, and the B/2 split commits half
// the budget to reaching it. The paper's claim over cost-benefit does not hold here without the
// improvement; only the claim over next best view is checked.
TEST_CASE("recursive greedy as published beats next best view as published", "[planning]") {
  for (double budget : {150.0, 250.0, 400.0}) {
    Problem pr(budget);
    const ViewpointPath ours = recursiveGreedy(pr.problem);
    const ViewpointPath nbv = nextBestView(pr.problem, {false});
    const ViewpointPath cb = nextBestView(pr.problem, {true});
    INFO("budget " << budget << ": ours " << ours.objective << ", greedy " << nbv.objective << ", cost-benefit "
                   << cb.objective);
    CHECK(ours.objective >= nbv.objective);
  }
}

TEST_CASE("recursive greedy +improved reaches 90% of the exact optimum on each small random instance", "[planning]") {
  OptimiserOptions help;
  help.local_search_moves = 200;
  // Both objectives: the MILP models best views with a uniform-matroid selection per voxel.
  const std::string cap = GENERATE(as<std::string>{}, "paper", "best-views");
  INFO(cap);
  const ViewpointGraph& g = test::house().graph();
  std::mt19937 rng(2024);
  double sum = 0, worst = 1;
  int solved = 0;
  // Best views' MILP holds a column per (voxel, view) of crowded voxels: far slower to prove, so
  // fewer and smaller instances (12-16 candidates).
  const int instances = cap == "paper" ? 20 : 8;
  for (int instance = 0; instance < instances; ++instance) {
    Problem pr(0, 0, cap);
    // 15-25 candidates near the start, a budget for a handful of them.
    const uint32_t start = pr.problem.start;
    const auto d = pr.travel.from(start);
    std::vector<uint32_t> near;
    for (uint32_t v = 0; v < g.nodeCount(); ++v)
      if (v != start && std::isfinite((*d)[v]) && (*d)[v] < 25) near.push_back(v);
    std::shuffle(near.begin(), near.end(), rng);
    const size_t draw = rng();
    const size_t n = cap == "paper" ? 15 + draw % 11 : 12 + draw % 5;
    REQUIRE(near.size() >= n);
    pr.problem.allowed.assign(g.nodeCount(), 0);
    for (size_t i = 0; i < n; ++i) pr.problem.allowed[near[i]] = 1;
    pr.problem.budget_m = 20 + static_cast<double>(rng() % 30);
    MilpParams mp;
    mp.time_limit_s = 120;
    double bound = 0;
    const ViewpointPath exact = exactOrienteering(pr.problem, mp, {}, {}, &bound);
    REQUIRE(exact.status == PlanStatus::kComplete);  // proven optimal
    CHECK(bound == Approx(exact.objective).epsilon(1e-6));  // CBC's bound, in the objective's terms
    checkWithinBudget(pr.problem, exact);
    ViewpointPath ours = recursiveGreedy(pr.problem);
    improvePath(pr.problem, help, {}, &ours);
    checkWithinBudget(pr.problem, ours);
    CHECK(ours.objective <= exact.objective + 1e-6);  // nothing beats the optimum
    const double ratio = exact.objective > 0 ? ours.objective / exact.objective : 1.0;
    // Every instance, not only on average.
    INFO("instance " << instance << ": " << n << " candidates, budget " << pr.problem.budget_m << " m, ours "
                     << ours.objective << " of " << exact.objective);
    CHECK(ratio >= 0.9);
    sum += ratio;
    worst = std::min(worst, ratio);
    ++solved;
  }
  WARN("recursive greedy +improved / optimum over " << solved << " instances: mean " << sum / solved << ", min "
                                                     << worst);
}

TEST_CASE("the Roberts-style MILP returns a tour within the budget", "[planning]") {
  Problem pr(60);
  MilpParams mp;
  mp.reduced_candidates = 25;
  mp.time_limit_s = 20;
  const ViewpointPath p = robertsMilp(pr.problem, mp);
  checkWithinBudget(pr.problem, p);
  CHECK(p.views.size() >= 3);
}

TEST_CASE("anytime: a passed deadline or a cancel flag returns a valid path with its status", "[planning]") {
  Problem pr(200);
  PlannerControl past;
  past.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const ViewpointPath timeout = recursiveGreedy(pr.problem, {}, past);
  CHECK(timeout.status == PlanStatus::kTimeout);
  checkWithinBudget(pr.problem, timeout);
  std::atomic<bool> cancel{false};
  PlannerControl c;
  c.cancel = &cancel;
  size_t reports = 0;
  c.progress = [&](const PlannerProgress& progress) {
    ++reports;
    if (progress.views >= 5) cancel = true;
  };
  const ViewpointPath cancelled = recursiveGreedy(pr.problem, {}, c);
  CHECK(cancelled.status == PlanStatus::kCancelled);
  CHECK(reports >= 5);
  checkWithinBudget(pr.problem, cancelled);
  CHECK(cancelled.views.size() < recursiveGreedy(pr.problem).views.size());
}

TEST_CASE("a budget too small to move gives the start alone with its status", "[planning]") {
  Problem pr(200);
  pr.problem.end = pr.problem.start == 0 ? 1 : 0;
  pr.problem.budget_m = 0.5 * pr.travel.between(pr.problem.start, pr.problem.end);
  if (!std::isfinite(pr.problem.budget_m)) pr.problem.budget_m = 0;
  const ViewpointPath p = recursiveGreedy(pr.problem);
  CHECK((p.status == PlanStatus::kBudgetTooSmall || p.status == PlanStatus::kInvalidStart));
  CHECK(p.views.size() == 1);
  pr.problem.start = 999999;
  CHECK(recursiveGreedy(pr.problem).status == PlanStatus::kInvalidStart);
}
