// Optimality gap per instance (issue 18): recursive greedy +improved and the portfolio against
// CBC's exact orienteering (planning/milp.hpp), on instances of growing size drawn near the best
// start view of one graph. Where CBC proves the optimum within the time limit the ratio is exact;
// where it does not, the gap is proven against CBC's bound (the optimum lies between CBC's tour,
// warm-started with the portfolio's, and the bound). Writes <out>/gap_<objective>.{md,csv}.
//
//   build/bin/bench_gap [--scene S] [--candidates N] [--sizes 15,20,30,40,60] [--instances 3]
//                       [--time-limit 60] [--objectives best-views,paper] [--out DIR]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>

#include "core/files.hpp"
#include "core/timer.hpp"
#include "pipeline/prepare.hpp"
#include "planning/methods.hpp"
#include "planning/milp.hpp"
#include "planning/optimizers.hpp"

using namespace plan3d;

namespace {

std::vector<double> numbers(const std::string& s) {
  std::vector<double> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stod(item));
  return out;
}

ViewpointPath planWith(const std::string& method, const PlanningProblem& problem, const OptimiserOptions& o) {
  const PlanMethod& m = findPlanMethod(method);
  ViewpointPath path = m.run(problem, o, {});
  std::string seed;
  if (m.improve && path.views.size() >= 2) m.improve(problem, o, {}, &path, &seed);
  return path;
}

}  // namespace

void gaps(Preparation& p, const ObjectiveParams& objective_params, const std::vector<double>& sizes, int instances,
          double time_limit_s, const std::string& out_dir);

int run(int argc, char** argv) {
  PrepareOptions prep;
  prep.graph.candidates.max_count = 2000;
  std::vector<double> sizes = {15, 20, 30, 40, 60};
  int instances = 3;
  double time_limit_s = 60;
  std::vector<std::string> models = {"best-views", "paper"};
  std::string out_dir = "docs/results/gap";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--scene") prep.site.scene = v;
    else if (a == "--candidates") prep.graph.candidates.max_count = std::stoi(v);
    else if (a == "--sizes") sizes = numbers(v);
    else if (a == "--instances") instances = std::stoi(v);
    else if (a == "--time-limit") time_limit_s = std::stod(v);
    else if (a == "--objectives") {
      models.clear();
      std::stringstream in(v);
      std::string m;
      while (std::getline(in, m, ',')) models.push_back(m);
    }
    else if (a == "--out") out_dir = v;
    else throw std::invalid_argument("unknown option " + a);
  }
  for (const std::string& model : models) ObjectiveParams{model}.check();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  Preparation p(prep);
  p.graph();  // built once for both objectives
  for (const std::string& model : models) gaps(p, ObjectiveParams{model}, sizes, instances, time_limit_s, out_dir);
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_gap: %s\n", e.what());
    return 2;
  }
}

// One objective's table.
void gaps(Preparation& p, const ObjectiveParams& objective_params, const std::vector<double>& sizes, int instances,
          double time_limit_s, const std::string& out_dir) {
  const ViewpointGraph& g = p.graph();
  const Objective objective(g, objective_params);
  const TravelDistances travel(g, OptimiserOptions{}.distanceCacheSources(g.nodeCount()));
  const uint32_t start = bestStartView(objective);
  const auto from_start = travel.from(start);
  std::printf("scene %s: %zu candidates, objective %s, CBC %.0f s per instance\n", p.job().scene.name.c_str(),
              g.nodeCount(), objective_params.model.c_str(), time_limit_s);
  OptimiserOptions help;  // the +improved methods' defaults
  help.milp.time_limit_s = time_limit_s;
  std::string csv = "candidates,instance,budget_m,cbc,cbc_s,optimum_or_best,bound,recursive_improved,portfolio,"
                    "recursive_ratio,portfolio_ratio,recursive_proven_gap,portfolio_proven_gap\n";
  std::string md = "| candidates | instance | budget (m) | CBC | CBC s | optimum (or CBC's best) | CBC bound | "
                   "recursive +improved | portfolio | proven gap: recursive +improved | proven gap: portfolio |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::mt19937 rng(2024);
  for (double size : sizes) {
    const auto n = static_cast<size_t>(size);
    for (int instance = 0; instance < instances; ++instance) {
      // n candidates within 25 m of the start, a budget that visits a handful to a few dozen.
      std::vector<uint32_t> near;
      for (uint32_t v = 0; v < g.nodeCount(); ++v)
        if (v != start && std::isfinite((*from_start)[v]) && (*from_start)[v] < 25) near.push_back(v);
      std::shuffle(near.begin(), near.end(), rng);
      if (near.size() < n) throw std::runtime_error("too few candidates near the start for " + std::to_string(n));
      PlanningProblem problem{objective, travel, start, start, 0.0, 0.0, {}};
      problem.allowed.assign(g.nodeCount(), 0);
      for (size_t i = 0; i < n; ++i) problem.allowed[near[i]] = 1;
      problem.budget_m = 2.0 * size + static_cast<double>(rng() % 30);
      const ViewpointPath ours = planWith("recursive+improved", problem, help);
      const ViewpointPath portfolio = planWith("portfolio", problem, help);
      double bound = 0;
      Stopwatch watch;
      const ViewpointPath exact = exactOrienteering(problem, help.milp, {}, portfolio.views, &bound);
      const double cbc_s = watch.seconds();
      const bool proven = exact.status == PlanStatus::kComplete;
      // The optimum when proven; else the optimum lies in [best known, bound].
      const double best = std::max({exact.objective, ours.objective, portfolio.objective});
      // A bound below the best known tour is no bound (CBC stopped before its root LP): not proven.
      const bool bounded = proven || (std::isfinite(bound) && bound >= best - 1e-6 && bound < 1e30);
      const double upper = proven ? best : bounded ? bound : INFINITY;
      const double gap_ours = 1.0 - ours.objective / upper, gap_portfolio = 1.0 - portfolio.objective / upper;
      char line[512];
      std::snprintf(line, sizeof(line), "%zu,%d,%.0f,%s,%.1f,%.2f,%.2f,%.2f,%.2f,%.4f,%.4f,%.4f,%.4f\n", n, instance,
                    problem.budget_m, proven ? "optimal" : "timeout", cbc_s, best, upper, ours.objective,
                    portfolio.objective, ours.objective / best, portfolio.objective / best, gap_ours, gap_portfolio);
      csv += line;
      std::snprintf(line, sizeof(line), "| %zu | %d | %.0f | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f%% | %.1f%% |\n",
                    n, instance, problem.budget_m, proven ? "optimal" : "timeout", cbc_s, best, upper, ours.objective,
                    portfolio.objective, 100 * gap_ours, 100 * gap_portfolio);
      md += line;
      std::printf("  %3zu candidates #%d, %3.0f m: CBC %s in %5.1f s, best %9.1f, bound %9.1f | recursive+improved "
                  "%9.1f (gap %5.1f%%), portfolio %9.1f (gap %5.1f%%)\n",
                  n, instance, problem.budget_m, proven ? "optimal" : "timeout", cbc_s, best, upper, ours.objective,
                  100 * gap_ours, portfolio.objective, 100 * gap_portfolio);
    }
  }
  const std::string base = out_dir + "/gap_" + objective_params.model;
  writeFileAtomic(base + ".csv", [&](std::ostream& o) { o << csv; });
  writeFileAtomic(base + ".md", [&](std::ostream& o) { o << md; });
  std::printf("\n%s\nwrote %s.{csv,md}\n", md.c_str(), base.c_str());
}
