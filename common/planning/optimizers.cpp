#include "planning/optimizers.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>

#include "core/timer.hpp"

namespace plan3d {

void fillBudget(const PlanningProblem& problem, ViewpointPath* path, const PlannerControl& control, uint64_t* work);

namespace {

using Distances = std::shared_ptr<const std::vector<float>>;

// The lazy list of Plan3D Sec. 7: (bound, view), best first, ties to the lower id.
struct Entry {
  uint64_t gain;
  uint32_t v;
};
bool before(const Entry& a, const Entry& b) { return a.gain > b.gain || (a.gain == b.gain && a.v < b.v); }

class RecursiveGreedy {
 public:
  RecursiveGreedy(const PlanningProblem& p, const RecursiveGreedyParams& params, const PlannerControl& control)
      : p_(p), params_(params), control_(control), coverage_(p.objective.emptyCoverage()),
        selected_(p.objective.viewCount(), 0) {}

  ViewpointPath run() {
    Stopwatch watch;
    ViewpointPath path;
    path.method = params_.lazy ? "recursive" : "recursive (plain evaluation)";
    const size_t evaluations0 = p_.objective.evaluations();  // a difference: other threads may count too
    if (!checkProblem(p_, &path)) return path;
    commit(p_.start);
    commit(p_.end);
    if (params_.lazy) {
      // Only what the whole budget reaches: by the triangle inequality no recursion step reaches
      // more, so the rest never needs a gain.
      bound_.assign(p_.objective.viewCount(), 0);
      const Distances ds = p_.travel.from(p_.start), de = p_.travel.from(p_.end);
      for (uint32_t v = 0; v < p_.objective.viewCount(); ++v) {
        if (!selected_[v] && p_.isAllowed(v) && (*ds)[v] + (*de)[v] + p_.view_cost_m <= p_.budget_m) {
          bound_[v] = p_.objective.gainUnits(v, coverage_);
          roots_.push_back(v);
        }
      }
    }
    std::vector<uint32_t> interior;
    recurse(p_.start, p_.end, p_.budget_m, &interior);
    path.views = {p_.start};
    path.views.insert(path.views.end(), interior.begin(), interior.end());
    path.views.push_back(p_.end);
    path.status = stopped_ ? control_.stopStatus() : PlanStatus::kComplete;
    finishPath(p_, &path);
    path.evaluations = p_.objective.evaluations() - evaluations0;
    path.seconds = watch.seconds();
    return path;
  }

 private:
  void commit(uint32_t v) {
    if (selected_[v]) return;
    selected_[v] = 1;
    p_.objective.add(v, coverage_);
  }

  // The reachable unselected view of maximum exact gain (ties: lowest id), or -1.
  template <typename Reachable>
  int64_t selectPlain(const Reachable& reachable) const {
    int64_t best = -1;
    uint64_t best_gain = 0;
    for (uint32_t v = 0; v < p_.objective.viewCount(); ++v) {
      if (!reachable(v)) continue;
      const uint64_t g = p_.objective.gainUnits(v, coverage_);
      if (best < 0 || g > best_gain) {
        best = v;
        best_gain = g;
      }
    }
    return best >= 0 && best_gain > 0 ? best : -1;
  }

  // Lazy evaluation (Plan3D Sec. 7) over a max-heap of (bound, view): pop the best bound,
  // evaluate it exactly; it is the argmax if no other bound beats it (ties: lower id), else it
  // goes back with its exact gain. Bounds are shared by the whole recursion (bound_): the covered
  // set only grows as the path is built, so a gain computed earlier bounds every later one
  // (submodularity). Same choice as plain evaluation, and once views saturate, one sweep sets
  // their bounds to 0 for every later step (copied per-step lists re-evaluated them all, each step).
  int64_t selectLazy(std::vector<Entry>& heap) {
    auto worse = [](const Entry& a, const Entry& b) { return before(b, a); };  // heap top = best
    std::make_heap(heap.begin(), heap.end(), worse);
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), worse);
      Entry e = heap.back();
      heap.pop_back();
      e.gain = p_.objective.gainUnits(e.v, coverage_);
      bound_[e.v] = e.gain;
      if (heap.empty() || !before(heap.front(), e)) return e.gain > 0 ? static_cast<int64_t>(e.v) : -1;
      heap.push_back(e);
      std::push_heap(heap.begin(), heap.end(), worse);
    }
    return -1;
  }

  // Fills `out` with the views strictly between s and e; returns the cost of s..e. Each step
  // filters the whole budget's views (roots_) by its own reachability: a child reaches a subset
  // of its parent's only up to float rounding of the distances, and plain evaluation sees all.
  double recurse(uint32_t s, uint32_t e, double budget, std::vector<uint32_t>* out) {
    const Distances ds = p_.travel.from(s), de = p_.travel.from(e);
    const double direct = (*ds)[e];
    if (stopped_ || control_.stop()) {
      stopped_ = true;
      return direct;
    }
    const double view_cost = p_.view_cost_m;
    auto reachable = [&](uint32_t v) {
      return !selected_[v] && p_.isAllowed(v) && (*ds)[v] + (*de)[v] + view_cost <= budget;
    };
    std::vector<Entry> list;
    int64_t found = -1;
    if (params_.lazy) {
      for (const uint32_t v : roots_)
        if (bound_[v] > 0 && reachable(v)) list.push_back({bound_[v], v});
      found = selectLazy(list);
    } else {
      found = selectPlain(reachable);
    }
    if (found < 0) return direct;
    const auto m = static_cast<uint32_t>(found);
    commit(m);
    if (control_.progress) control_.progress({++committed_, p_.objective.value(coverage_), 0.0});
    // The first part gets half the budget, but never less than reaching m, nor so much that
    // the second part could not reach e.
    const double rest = budget - view_cost;
    const double b1 = std::clamp(rest / 2, static_cast<double>((*ds)[m]), rest - (*de)[m]);
    std::vector<uint32_t> first, second;
    list = {};  // not needed below: free it before recursing
    const double c1 = recurse(s, m, b1, &first);
    const double c2 = recurse(m, e, rest - c1, &second);
    out->insert(out->end(), first.begin(), first.end());
    out->push_back(m);
    out->insert(out->end(), second.begin(), second.end());
    return c1 + view_cost + c2;
  }

  const PlanningProblem& p_;
  RecursiveGreedyParams params_;
  const PlannerControl& control_;
  Coverage coverage_;
  std::vector<uint8_t> selected_;
  std::vector<uint32_t> roots_;  // lazy: the views the whole budget reaches
  std::vector<uint64_t> bound_;  // lazy: the latest exact gain of each view, an upper bound from then on
  bool stopped_ = false;
  size_t committed_ = 0;
};

// Per view, its cheapest insertion into a tour: the travel it adds (m) and on which edge (k: between
// the tour's views k and k + 1; ties to the first edge). Views on the tour or not allowed: unused.
struct InsertionTable {
  std::vector<double> add_m;
  std::vector<size_t> edge;
};

// Grows a tour by insertion (greedy or cost-benefit), within the budget.
class TourGrower {
 public:
  /// `coverage`, if given, is the tour's views' (saves adding them again).
  TourGrower(const PlanningProblem& p, std::vector<uint32_t> tour, const Coverage* coverage = nullptr)
      : p_(p), tour_(std::move(tour)), coverage_(coverage ? *coverage : p.objective.emptyCoverage()),
        selected_(p.objective.viewCount(), 0) {
    for (uint32_t v : tour_) {
      if (!selected_[v]) {
        selected_[v] = 1;
        if (!coverage) p_.objective.add(v, coverage_);
      }
      dist_.push_back(p_.travel.from(v));
    }
    cost_ = pathCost(p_, tour_);
    bound_.assign(p_.objective.viewCount(), std::numeric_limits<uint64_t>::max());
  }

  /// The cheapest insertion of every view over the whole tour (a full rescan).
  const InsertionTable& table() {
    if (table_.add_m.empty()) {
      table_.add_m.assign(p_.objective.viewCount(), std::numeric_limits<double>::infinity());
      table_.edge.assign(p_.objective.viewCount(), 0);
      for (uint32_t v = 0; v < p_.objective.viewCount(); ++v)
        if (!selected_[v] && p_.isAllowed(v)) rescan(v);
    }
    return table_;
  }
  /// Starts from a table computed for this same tour (another grower's), instead of a rescan.
  void setTable(const InsertionTable& table) { table_ = table; }
  /// The gain bounds after the first step (exact gains on the starting coverage where it
  /// evaluated them, none elsewhere); empty before it. Valid for another grower of the same
  /// tour: its lazy evaluation then skips what these rule out, with the same choices.
  const std::optional<std::vector<uint64_t>>& firstStepBounds() const { return first_bounds_; }
  void setBounds(const std::vector<uint64_t>& bounds) { bound_ = bounds; }
  /// Starts from the table of `before`, the tour this one is with its views [i, i + len) removed
  /// (i >= 1, the ends stay). Equal to a full rescan: a view whose cheapest edge survived keeps it
  /// unless the one new edge (views i - 1 and i + len of `before`) is cheaper; a view whose
  /// cheapest edge was removed, and each removed view, is rescanned.
  void setTableAfterRemoval(const std::vector<uint32_t>& before, const InsertionTable& table, size_t i, size_t len) {
    table_.add_m.assign(p_.objective.viewCount(), std::numeric_limits<double>::infinity());
    table_.edge.assign(p_.objective.viewCount(), 0);
    std::vector<uint8_t> removed(p_.objective.viewCount(), 0);
    for (size_t k = i; k < i + len; ++k) removed[before[k]] = 1;
    const size_t joined = i - 1;  // the new edge's index in this tour
    for (uint32_t v = 0; v < p_.objective.viewCount(); ++v) {
      if (selected_[v] || !p_.isAllowed(v)) continue;
      const size_t k = table.edge[v];
      if (removed[v] || (k >= joined && k < i + len)) {
        rescan(v);
        continue;
      }
      const double add = edgeAdd(joined, v);
      const bool joined_wins = k < joined ? add < table.add_m[v] : add <= table.add_m[v];
      table_.add_m[v] = joined_wins ? add : table.add_m[v];
      table_.edge[v] = joined_wins ? joined : (k < joined ? k : k - len);
    }
  }

  // Returns true if stopped by the control.
  bool grow(const GreedyParams& params, const PlannerControl& control) {
    constexpr double kMinCost_m = 0.1;  // a zero-cost insertion must not divide by zero
    struct Candidate {
      double bound;
      uint32_t v;
      size_t pos;
      double add;
    };
    // Cheapest insertion per view, kept up to date as the tour grows: an insertion replaces one
    // edge by two, so only views whose best edge was the replaced one need a full rescan. Same
    // result as rescanning every edge (ties to the first position), ~tour-length times faster.
    table();
    std::vector<double>& insert_add = table_.add_m;
    std::vector<size_t>& insert_pos = table_.edge;
    while (true) {
      if (control.stop()) return true;
      const double remaining = p_.budget_m - cost_;
      // Effort in candidate-edge pairs, as a full rescan would count them (machine independent).
      work_ += static_cast<uint64_t>(p_.objective.viewCount()) * tour_.size();
      std::vector<Candidate> cands;
      for (uint32_t v = 0; v < p_.objective.viewCount(); ++v) {
        if (selected_[v] || !p_.isAllowed(v)) continue;
        const double best_add = insert_add[v] + p_.view_cost_m;
        if (!(best_add <= remaining)) continue;
        cands.push_back({0.0, v, insert_pos[v], best_add});
      }
      auto scoreOf = [&](uint64_t g, double add) {
        return params.cost_benefit ? static_cast<double>(g) / std::max(add, kMinCost_m) : static_cast<double>(g);
      };
      int64_t best = -1;
      double best_score = 0;
      uint64_t best_gain = 0;
      auto consider = [&](const Candidate& c) {
        const uint64_t g = p_.objective.gainUnits(c.v, coverage_);
        bound_[c.v] = g;
        const double s = scoreOf(g, c.add);
        if (best < 0 || s > best_score || (s == best_score && c.v < cands[best].v)) {
          best = &c - cands.data();
          best_score = s;
          best_gain = g;
        }
      };
      if (params.lazy) {
        for (Candidate& c : cands)
          c.bound = bound_[c.v] == std::numeric_limits<uint64_t>::max() ? std::numeric_limits<double>::infinity()
                                                                         : scoreOf(bound_[c.v], c.add);
        std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
          return a.bound > b.bound || (a.bound == b.bound && a.v < b.v);
        });
        for (const Candidate& c : cands) {
          if (best >= 0 && (c.bound < best_score || (c.bound == best_score && c.v > cands[best].v))) break;
          consider(c);
        }
      } else {
        for (const Candidate& c : cands) consider(c);
      }
      if (!first_bounds_) first_bounds_ = bound_;  // exact gains on the starting coverage, or none
      if (best < 0 || best_gain == 0) return false;
      const Candidate c = cands[best];
      tour_.insert(tour_.begin() + static_cast<long>(c.pos) + 1, c.v);
      dist_.insert(dist_.begin() + static_cast<long>(c.pos) + 1, p_.travel.from(c.v));
      selected_[c.v] = 1;
      // Edge c.pos was replaced by edges c.pos and c.pos + 1; later edges moved up by one.
      for (uint32_t v = 0; v < p_.objective.viewCount(); ++v) {
        if (selected_[v] || !p_.isAllowed(v)) continue;
        size_t& pos = insert_pos[v];
        if (pos == c.pos) {
          rescan(v);
          continue;
        }
        if (pos > c.pos) ++pos;
        for (size_t k : {c.pos, c.pos + 1}) {
          const double add = edgeAdd(k, v);
          if (add < insert_add[v] || (add == insert_add[v] && k < pos)) {
            insert_add[v] = add;
            pos = k;
          }
        }
      }
      p_.objective.add(c.v, coverage_);
      cost_ += c.add;
      if (control.progress) control.progress({tour_.size() - 2, p_.objective.value(coverage_), cost_});
    }
  }
  const std::vector<uint32_t>& tour() const { return tour_; }
  /// The tour's views' coverage (its objective: Objective::value).
  const Coverage& coverage() const { return coverage_; }
  /// Candidate-edge pairs a full rescan per step would have considered (effort, machine independent).
  uint64_t work() const { return work_; }

 private:
  // Travel added by inserting v on the tour's edge k (between tour_[k] and tour_[k + 1]).
  double edgeAdd(size_t k, uint32_t v) const {
    return (*dist_[k])[v] + (*dist_[k + 1])[v] - (*dist_[k])[tour_[k + 1]];
  }
  void rescan(uint32_t v) {
    double best_add = std::numeric_limits<double>::infinity();
    size_t best_pos = 0;
    for (size_t k = 0; k + 1 < tour_.size(); ++k) {
      const double add = edgeAdd(k, v);
      if (add < best_add) {
        best_add = add;
        best_pos = k;
      }
    }
    table_.add_m[v] = best_add;
    table_.edge[v] = best_pos;
  }

  uint64_t work_ = 0;
  const PlanningProblem& p_;
  std::vector<uint32_t> tour_;
  std::vector<Distances> dist_;
  Coverage coverage_;
  std::vector<uint8_t> selected_;
  std::vector<uint64_t> bound_;  // gain bounds: gains only shrink as the tour grows
  std::optional<std::vector<uint64_t>> first_bounds_;
  InsertionTable table_;
  double cost_ = 0;
};

// Fills the path's spare budget. The caller may know the path's insertion table (`set_table`
// sets it on the first grower) and its views' coverage; both are computed here otherwise.
void fillFrom(const PlanningProblem& problem, ViewpointPath* path, const PlannerControl& control, uint64_t* work,
              const std::function<void(TourGrower&)>& set_table, const Coverage* path_coverage) {
  if (path->views.size() < 2) return;
  // By gain and by gain per metre: the better of the two (which one wins depends on how tight
  // the budget is).
  // Both start from the same table and coverage; a grown tour's objective is its coverage's.
  ViewpointPath best;
  bool first = true;
  InsertionTable table;
  Coverage coverage;
  std::optional<std::vector<uint64_t>> bounds;
  for (bool cost_benefit : {false, true}) {
    TourGrower grower(problem, path->views, first ? path_coverage : &coverage);
    if (first) {
      if (set_table) set_table(grower);
      table = grower.table();
      coverage = grower.coverage();
    } else {
      grower.setTable(table);
      if (bounds) grower.setBounds(*bounds);
    }
    ViewpointPath trial = *path;
    if (grower.grow({cost_benefit, true}, control)) trial.status = control.stopStatus();
    if (work) *work += grower.work();
    if (first) bounds = grower.firstStepBounds();
    trial.views = grower.tour();
    trial.cost_m = pathCost(problem, trial.views);
    trial.objective = problem.objective.value(grower.coverage());
    if (first || trial.objective > best.objective) best = trial;
    first = false;
  }
  *path = best;
}

}  // namespace

ViewpointPath recursiveGreedy(const PlanningProblem& problem, const RecursiveGreedyParams& params,
                              const PlannerControl& control) {
  return RecursiveGreedy(problem, params, control).run();
}

ViewpointPath greedyTour(const PlanningProblem& problem, const GreedyParams& params, const PlannerControl& control) {
  Stopwatch watch;
  ViewpointPath path;
  path.method = params.cost_benefit ? "cost-benefit tour" : "greedy tour";
  const size_t evaluations0 = problem.objective.evaluations();
  if (!checkProblem(problem, &path)) return path;
  TourGrower grower(problem, {problem.start, problem.end});
  const bool stopped = grower.grow(params, control);
  path.views = grower.tour();
  path.status = stopped ? control.stopStatus() : PlanStatus::kComplete;
  finishPath(problem, &path);
  path.evaluations = problem.objective.evaluations() - evaluations0;
  path.seconds = watch.seconds();
  return path;
}

ViewpointPath nextBestView(const PlanningProblem& problem, const GreedyParams& params, const PlannerControl& control) {
  constexpr double kMinCost_m = 0.1;  // a zero-cost hop must not divide by zero
  Stopwatch watch;
  ViewpointPath path;
  path.method = params.cost_benefit ? "cost-benefit" : "greedy";
  const Objective& obj = problem.objective;
  const size_t evaluations0 = obj.evaluations();
  if (!checkProblem(problem, &path)) return path;
  Coverage coverage = obj.emptyCoverage();
  std::vector<uint8_t> selected(obj.viewCount(), 0);
  for (uint32_t v : {problem.start, problem.end}) {
    if (!selected[v]) obj.add(v, coverage);
    selected[v] = 1;
  }
  std::vector<uint64_t> bound(obj.viewCount(), std::numeric_limits<uint64_t>::max());
  const auto to_end = problem.travel.from(problem.end);
  uint32_t current = problem.start;
  double cost = 0;
  bool stopped = false;
  struct Candidate {
    double bound;
    uint32_t v;
    double add;
  };
  while (true) {
    if (control.stop()) {
      stopped = true;
      break;
    }
    const auto from = problem.travel.from(current);
    std::vector<Candidate> cands;
    for (uint32_t v = 0; v < obj.viewCount(); ++v) {
      if (selected[v] || !problem.isAllowed(v)) continue;
      const double add = (*from)[v] + problem.view_cost_m;
      if (!(cost + add + (*to_end)[v] <= problem.budget_m)) continue;
      cands.push_back({0.0, v, add});
    }
    auto scoreOf = [&](uint64_t g, double add) {
      return params.cost_benefit ? static_cast<double>(g) / std::max(add, kMinCost_m) : static_cast<double>(g);
    };
    int64_t best = -1;
    double best_score = 0;
    uint64_t best_gain = 0;
    auto consider = [&](size_t k) {
      const uint64_t g = obj.gainUnits(cands[k].v, coverage);
      bound[cands[k].v] = g;
      const double sc = scoreOf(g, cands[k].add);
      if (best < 0 || sc > best_score || (sc == best_score && cands[k].v < cands[best].v)) {
        best = static_cast<int64_t>(k);
        best_score = sc;
        best_gain = g;
      }
    };
    if (params.lazy) {
      for (Candidate& c : cands)
        c.bound = bound[c.v] == std::numeric_limits<uint64_t>::max() ? std::numeric_limits<double>::infinity()
                                                                     : scoreOf(bound[c.v], c.add);
      std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
        return a.bound > b.bound || (a.bound == b.bound && a.v < b.v);
      });
      for (size_t k = 0; k < cands.size(); ++k) {
        if (best >= 0 && (cands[k].bound < best_score || (cands[k].bound == best_score && cands[k].v > cands[best].v))) break;
        consider(k);
      }
    } else {
      for (size_t k = 0; k < cands.size(); ++k) consider(k);
    }
    if (best < 0 || best_gain == 0) break;
    const Candidate c = cands[best];
    path.views.push_back(c.v);
    selected[c.v] = 1;
    obj.add(c.v, coverage);
    cost += c.add;
    current = c.v;
    if (control.progress) control.progress({path.views.size() - 1, obj.value(coverage), cost});
  }
  path.views.push_back(problem.end);
  path.status = stopped ? control.stopStatus() : PlanStatus::kComplete;
  finishPath(problem, &path);
  path.evaluations = obj.evaluations() - evaluations0;
  path.seconds = watch.seconds();
  return path;
}

ViewpointPath bestOfGreedyAndCostBenefit(const PlanningProblem& problem, const PlannerControl& control) {
  ViewpointPath g = nextBestView(problem, {false, true}, control);
  ViewpointPath c = nextBestView(problem, {true, true}, control);
  ViewpointPath& best = c.objective > g.objective ? c : g;
  best.evaluations = g.evaluations + c.evaluations;
  best.seconds = g.seconds + c.seconds;
  best.method = "best of greedy and cost-benefit (" + best.method + ")";
  return best;
}

void twoOpt(const PlanningProblem& problem, ViewpointPath* path) {
  std::vector<uint32_t>& v = path->views;
  if (v.size() < 4) return;
  // Each position's distance row, held here and reversed with the views: no cache lookups (and
  // no lock) in the O(n^2) loop. d(i, j) is the travel from the view at i to the view at j.
  std::vector<Distances> rows(v.size());
  for (size_t i = 0; i < v.size(); ++i) rows[i] = problem.travel.from(v[i]);
  auto d = [&](size_t i, size_t j) -> double { return (*rows[i])[v[j]]; };
  bool improved = true;
  for (int pass = 0; improved && pass < 100; ++pass) {
    improved = false;
    for (size_t i = 1; i + 2 < v.size(); ++i) {
      for (size_t j = i + 1; j + 1 < v.size(); ++j) {
        const double delta = d(i - 1, j) + d(i, j + 1) - d(i - 1, i) - d(j, j + 1);
        if (delta < -1e-6) {
          std::reverse(v.begin() + static_cast<long>(i), v.begin() + static_cast<long>(j) + 1);
          std::reverse(rows.begin() + static_cast<long>(i), rows.begin() + static_cast<long>(j) + 1);
          improved = true;
        }
      }
    }
  }
  path->cost_m = pathCost(problem, v);
}

void fillBudget(const PlanningProblem& problem, ViewpointPath* path, const PlannerControl& control) {
  fillFrom(problem, path, control, nullptr, nullptr, nullptr);
}

void fillBudget(const PlanningProblem& problem, ViewpointPath* path, const PlannerControl& control, uint64_t* work) {
  fillFrom(problem, path, control, work, nullptr, nullptr);
}

std::vector<RemovalMove> rankRemovalMoves(const PlanningProblem& problem, const std::vector<uint32_t>& v,
                                          const Coverage& all) {
  constexpr size_t kSegmentLengths[] = {1, 2, 4, 8};
  // Each position's distance row, held here (no cache lookups per move).
  std::vector<Distances> rows(v.size());
  for (size_t i = 0; i < v.size(); ++i) rows[i] = problem.travel.from(v[i]);
  auto d = [&](size_t i, size_t j) -> double { return (*rows[i])[v[j]]; };
  std::vector<RemovalMove> moves;
  for (size_t len : kSegmentLengths) {
    for (size_t i = 1; i + len < v.size(); ++i) {
      const uint64_t loss = problem.objective.removalLossUnits(v.data() + i, len, all);
      double saved = d(i - 1, i) + d(i + len - 1, i + len) - d(i - 1, i + len);
      for (size_t k = i; k + 1 < i + len; ++k) saved += d(k, k + 1);
      saved += problem.view_cost_m * static_cast<double>(len);
      moves.push_back({static_cast<double>(loss) / std::max(saved, 0.1), i, len});
    }
  }
  std::sort(moves.begin(), moves.end(), [](const RemovalMove& a, const RemovalMove& b) {
    return a.score < b.score || (a.score == b.score && (a.i < b.i || (a.i == b.i && a.len < b.len)));
  });
  return moves;
}

void removeReinsert(const PlanningProblem& problem, ViewpointPath* path, size_t max_moves, uint64_t max_work,
                    const PlannerControl& control, bool incremental) {
  const Objective& obj = problem.objective;
  size_t tried = 0;
  uint64_t work = 0;
  // Budgets of moves and of work (insertion costs), not a clock, so that the result is
  // deterministic; the control's deadline still stops it early.
  auto out_of_time = [&] { return tried >= max_moves || work >= max_work || control.stop(); };
  constexpr size_t kTriesPerRound = 200;  // moves tried before giving up on a round
  finishPath(problem, path);
  while (!out_of_time() && path->views.size() > 2) {
    const std::vector<uint32_t>& v = path->views;
    Coverage all = obj.emptyCoverage();
    for (size_t i = 0; i + 1 < v.size(); ++i) obj.add(v[i], all);
    const std::vector<RemovalMove> moves = rankRemovalMoves(problem, v, all);
    // Once per round, for every move's refill: the tour's coverage and which view gives each voxel
    // what (a shortened tour's coverage is then this one with the removed views taken out), and
    // its insertion table (updated for the removal where 2-opt left the shortened tour as it was).
    Coverage tour_coverage;
    CoverageIndex index;
    InsertionTable table;
    if (incremental) {
      tour_coverage = all;
      if (std::find(v.begin(), v.end() - 1, v.back()) == v.end() - 1) obj.add(v.back(), tour_coverage);
      index = obj.indexViews(v);
      table = TourGrower(problem, v, &tour_coverage).table();
    }
    bool improved = false;
    for (size_t m = 0; m < std::min(moves.size(), kTriesPerRound) && !out_of_time(); ++m) {
      ++tried;
      const size_t i = moves[m].i, len = moves[m].len;
      ViewpointPath trial = *path;
      trial.views.erase(trial.views.begin() + static_cast<long>(i), trial.views.begin() + static_cast<long>(i + len));
      const std::vector<uint32_t> shortened = trial.views;
      Coverage coverage;
      if (incremental) {
        std::vector<uint32_t> removed;  // the views no longer on the tour
        for (size_t k = i; k < i + len; ++k)
          if (std::find(shortened.begin(), shortened.end(), v[k]) == shortened.end()) removed.push_back(v[k]);
        coverage = tour_coverage;
        obj.removeViews(index, removed.data(), removed.size(), coverage);
      }
      twoOpt(problem, &trial);
      std::function<void(TourGrower&)> from_round;
      if (incremental && trial.views == shortened)
        from_round = [&](TourGrower& g) { g.setTableAfterRemoval(v, table, i, len); };
      fillFrom(problem, &trial, control, &work, from_round, incremental ? &coverage : nullptr);
      twoOpt(problem, &trial);  // the same views: the objective fillFrom gave stays
      if (trial.objective > path->objective + 1e-9 && trial.cost_m <= problem.budget_m + 1e-9) {
        trial.status = path->status;
        *path = trial;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
}

uint32_t bestStartView(const Objective& objective) {
  const ViewpointGraph& g = objective.graph();
  size_t largest = 0;
  uint32_t component = 0;
  for (uint32_t c = 0; c < g.componentCount(); ++c) {
    if (g.componentSize(c) > largest) {
      largest = g.componentSize(c);
      component = c;
    }
  }
  const Coverage empty = objective.emptyCoverage();
  uint32_t best = 0;
  uint64_t best_gain = 0;
  bool found = false;
  for (uint32_t v = 0; v < g.nodeCount(); ++v) {
    if (g.componentOf(v) != component) continue;
    const uint64_t gain = objective.gainUnits(v, empty);
    if (!found || gain > best_gain) {
      best = v;
      best_gain = gain;
      found = true;
    }
  }
  return best;
}

}  // namespace plan3d
