// Planner benchmark (issue 4): lazy vs plain evaluation of the optimisers on one graph, side by
// side; the portfolio's planning time with its seeds sequential and parallel (issue 18); and the
// objective of every method over a range of budgets (the paper's Fig. 5), written as CSV,
// Markdown and a PNG chart.
//
//   build/bin/bench_planner [--scene S] [--graph FILE] [--candidates N] [--budgets 300,600,...]
//                           [--out DIR] [--speed-budget B] [--methods m1,m2,...]
//                           [--objective best-views|paper|uncertainty] [--parts lazy,portfolio,budgets]
//                           [--count-box x0,y0,z0,x1,y1,z1]   (part "voxels": ROI surface voxels in it)
//                           [--plan plan.json]   (part "voxels", repeatable: each plan's objective per box,
//                                                 split into voxels the map observed and unknown ones)
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "core/files.hpp"
#include "io/plan_json.hpp"
#include "io/plot.hpp"
#include "pipeline/plan_job.hpp"
#include "planning/optimizers.hpp"
#include "pipeline/prepare.hpp"

using namespace plan3d;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

int run(int argc, char** argv) {
  PrepareOptions prep;
  std::string out_dir = "out/bench_planner";
  std::vector<double> budgets = {300, 600, 900, 1500, 3000};
  std::vector<std::string> methods;  // default: the bench's rows of the method table
  for (const PlanMethod& m : planMethods())
    if (m.in_bench) methods.push_back(m.name);
  double speed_budget = 900;
  std::vector<std::string> parts = {"lazy", "portfolio", "budgets"};
  std::vector<std::vector<std::string>> count_boxes;
  std::vector<std::string> plan_files;
  ObjectiveParams objective_params;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--scene") prep.site.scene = v;
    if (a == "--graph") prep.graph_file = v;
    if (a == "--candidates") prep.graph.candidates.max_count = std::stoi(v);
    if (a == "--out") out_dir = v;
    if (a == "--speed-budget") speed_budget = std::stod(v);
    if (a == "--methods") methods = split(v);
    if (a == "--objective") objective_params.model = v;
    if (a == "--parts") parts = split(v);
    if (a == "--count-box") count_boxes.push_back(split(v));
    if (a == "--plan") plan_files.push_back(v);
    if (a == "--budgets") {
      budgets.clear();
      for (const auto& b : split(v)) budgets.push_back(std::stod(b));
    }
  }
  objective_params.check();  // before the graph is built: a bad name fails at once
  for (const std::string& m : methods) findPlanMethod(m, "--methods");
  Stopwatch total;
  Preparation p(prep);
  const ViewpointGraph& g = p.graph();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines as they come, also into a file
  std::printf("scene %s: %zu candidates, %zu edges, %zu ROI surface voxels (graph %s), objective %s\n",
              p.job().scene.name.c_str(), g.nodeCount(), g.edges.size(), g.voxel_centers_m.size(),
              p.graphLoaded() ? "loaded" : "built", objective_params.model.c_str());

  auto part = [&](const char* name) { return std::find(parts.begin(), parts.end(), name) != parts.end(); };
  // 0. What the objective holds in given boxes: its ROI surface voxels there (issue 18 part 5).
  if (part("voxels")) {
    // Each box as given (its label) and the ROI surface voxels whose centres lie in it.
    struct CountBox {
      std::string label;
      std::vector<uint32_t> voxels;
    };
    std::vector<CountBox> boxes;
    for (const std::vector<std::string>& b : count_boxes) {
      if (b.size() != 6) throw std::invalid_argument("--count-box needs x0,y0,z0,x1,y1,z1");
      const Eigen::Vector3f lo(std::stof(b[0]), std::stof(b[1]), std::stof(b[2]));
      const Eigen::Vector3f hi(std::stof(b[3]), std::stof(b[4]), std::stof(b[5]));
      CountBox box{b[0] + "," + b[1] + "," + b[2] + "," + b[3] + "," + b[4] + "," + b[5], {}};
      for (size_t i = 0; i < g.voxel_centers_m.size(); ++i) {
        const Eigen::Vector3f& c = g.voxel_centers_m[i];
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) box.voxels.push_back(static_cast<uint32_t>(i));
      }
      boxes.push_back(std::move(box));
    }
    auto seenByScan = [&](uint32_t i) { return i < g.voxel_observations.size() && g.voxel_observations[i] > 0; };
    for (const CountBox& box : boxes) {
      const size_t seen = static_cast<size_t>(std::count_if(box.voxels.begin(), box.voxels.end(), seenByScan));
      std::printf("ROI surface voxels in box %s: %zu (%zu observed by the initial scan)\n", box.label.c_str(),
                  box.voxels.size(), seen);
    }
    // Where each plan's objective lies: per box, from voxels the map observed (occupied) and from
    // unknown ones (the free space's boundary towards unobserved space), which no camera images.
    const Objective objective(g, objective_params);
    for (const std::string& file : plan_files) {
      const Plan plan = loadPlan(file);
      Coverage coverage = objective.emptyCoverage();
      std::vector<bool> added(g.nodeCount(), false);  // a closed tour captures its start twice: count it once
      for (size_t k = 0; k < plan.viewpoints.size(); ++k) {
        const PlanViewpoint& vp = plan.viewpoints[k];
        if (vp.type != PlanViewpoint::Type::kCapture) continue;
        // The plan must be of this graph: same node, same place.
        if (vp.node >= g.nodeCount() || (g.views[vp.node].position_m - vp.pose.position_m).norm() > 1e-3)
          throw std::invalid_argument(file + ": viewpoint " + std::to_string(k) + " (node " +
                                      std::to_string(vp.node) + ") is not this graph's node");
        if (!added[vp.node]) objective.add(vp.node, coverage);
        added[vp.node] = true;
      }
      std::printf("plan %s (%s): objective %.1f here, %.1f in the file\n", file.c_str(), plan.method.c_str(),
                  objective.value(coverage), plan.objective);
      for (const CountBox& box : boxes) {
        double observed = 0, unknown = 0;
        for (uint32_t i : box.voxels) (seenByScan(i) ? observed : unknown) += objective.voxelValue(i, coverage);
        std::printf("  box %s: objective %.1f (observed voxels %.1f, unknown voxels %.1f)\n", box.label.c_str(),
                    observed + unknown, observed, unknown);
      }
    }
  }
  // 1. Lazy vs plain, the optimiser alone (no improvement), same problem.
  if (part("lazy")) {
    const Objective objective(g, objective_params);
    const TravelDistances travel(g, OptimiserOptions{}.distanceCacheSources(g.nodeCount()));
    PlanningProblem problem{objective, travel, 0, 0, speed_budget, 0.0, {}};
    problem.start = problem.end = bestStartView(objective);
    std::printf("\nlazy vs plain evaluation at %.0f m (optimiser only, %d threads):\n", speed_budget, activeThreads());
    std::printf("%-26s %10s %10s %12s %12s %8s %s\n", "method", "lazy s", "plain s", "lazy evals", "plain evals",
                "speed-up", "same path");
    auto row = [&](const std::string& name, auto&& run) {
      travel.from(problem.start);  // warm the distance cache for both
      const ViewpointPath lazy = run(true);
      const ViewpointPath plain = run(false);
      std::printf("%-26s %10.3f %10.3f %12zu %12zu %7.1fx %s\n", name.c_str(), lazy.seconds, plain.seconds, lazy.evaluations,
                  plain.evaluations, plain.seconds / std::max(lazy.seconds, 1e-9),
                  lazy.views == plain.views ? "yes" : "NO");
    };
    // Every optimiser of the method table that evaluates lazily, as published.
    for (const PlanMethod& m : planMethods()) {
      if (m.kind != PlanMethod::Kind::kOptimiser || m.improve || m.uses.find("lazy") == std::string::npos) continue;
      row(m.label, [&](bool lazy) {
        OptimiserOptions o;
        o.lazy = lazy;
        return m.run(problem, o, {});
      });
    }
  }

  // 1b. The portfolio's whole planning step (planJob, as plan3d plan), its seeds one after the
  // other and in parallel, side by side on the same graph; one +improved method for scale; each
  // also with the local search refilling every move from scratch (its form before issue 18's
  // speed work: a full rescan of every edge and every view added again per move).
  if (part("portfolio")) {
    std::printf("\nportfolio at %.0f m (whole planning step, %d threads):\n", speed_budget, activeThreads());
    std::printf("%-48s %12s %12s %10s %s\n", "method", "planning s", "objective", "captures", "seed");
    auto plan = [&](const std::string& method, bool parallel, bool incremental, double cache_mb = 0) {
      PlanJobOptions o;
      o.objective = objective_params;
      o.method = method;
      o.budget = {Budget::Kind::kDistance, speed_budget};
      o.optimiser.parallel_seeds = parallel;
      o.optimiser.incremental_local_search = incremental;
      if (cache_mb > 0) o.optimiser.distance_cache_mb = cache_mb;
      return planJob(p, o).plan;
    };
    // The distance cache before it was sized in memory: 2,048 sources, whatever the graph.
    const double cache_2048_mb = 2048.0 * 4.0 * static_cast<double>(g.nodeCount()) / 1048576.0;
    auto same = [](const Plan& a, const Plan& b) {
      bool equal = a.viewpoints.size() == b.viewpoints.size();
      for (size_t i = 0; equal && i < a.viewpoints.size(); ++i) equal = a.viewpoints[i].node == b.viewpoints[i].node;
      return equal;
    };
    auto row = [](const char* name, const Plan& r) {
      std::printf("%-48s %12.2f %12.1f %10zu %s\n", name, r.planning_s, r.objective, r.captures(), r.seed.c_str());
    };
    const Plan improved_scratch = plan("recursive+improved", true, false);
    row("recursive+improved, local search from scratch", improved_scratch);
    const Plan improved = plan("recursive+improved", true, true);
    row("recursive+improved", improved);
    const Plan sequential_scratch = plan("portfolio", false, false);
    row("portfolio, seeds sequential, from scratch", sequential_scratch);
    const Plan sequential = plan("portfolio", false, true);
    row("portfolio, seeds sequential", sequential);
    const Plan parallel_2048 = plan("portfolio", true, true, cache_2048_mb);
    row("portfolio, seeds parallel, cache of 2048 sources", parallel_2048);
    const Plan parallel = plan("portfolio", true, true);
    row("portfolio, seeds parallel", parallel);
    std::printf("distance cache: %zu sources (%.0f MB, every node: %s) / 2048 sources: %.2fx faster, same plan: %s\n",
                OptimiserOptions{}.distanceCacheSources(g.nodeCount()), OptimiserOptions{}.distance_cache_mb,
                OptimiserOptions{}.distanceCacheSources(g.nodeCount()) >= g.nodeCount() ? "yes" : "no",
                parallel_2048.planning_s / std::max(parallel.planning_s, 1e-9), same(parallel, parallel_2048) ? "yes" : "NO");
    std::printf("incremental / from scratch: recursive+improved %.2fx faster, same plan: %s; portfolio (sequential) "
                "%.2fx faster, same plan: %s\n",
                improved_scratch.planning_s / std::max(improved.planning_s, 1e-9),
                same(improved, improved_scratch) ? "yes" : "NO",
                sequential_scratch.planning_s / std::max(sequential.planning_s, 1e-9),
                same(sequential, sequential_scratch) ? "yes" : "NO");
    std::printf("parallel / sequential: %.2fx faster, same plan: %s\n",
                sequential.planning_s / std::max(parallel.planning_s, 1e-9), same(sequential, parallel) ? "yes" : "NO");
  }
  if (!part("budgets")) {
    std::printf("\n(%.0f s total)\n", total.seconds());
    return 0;
  }

  // 2. Objective vs budget, every method through the whole planning step (as plan3d plan).
  std::map<std::string, Series> series;
  std::ofstream csv;
  std::string md = "| method |";
  for (double b : budgets) md += " " + std::to_string(static_cast<int>(b)) + " m |";
  md += "\n|---|";
  for (size_t i = 0; i < budgets.size(); ++i) md += "---|";
  md += "\n";
  std::map<std::string, std::vector<double>> table;
  std::string csv_text = "method,budget_m,objective,captures,length_m,total_time_s,planning_s,recheck\n";
  std::printf("\nobjective vs budget (%zu ROI surface voxels):\n", g.voxel_centers_m.size());
  for (const std::string& m : methods) {
    Series s;
    s.name = m;
    for (double b : budgets) {
      PlanJobOptions o;
      o.objective = objective_params;
      o.method = m;
      o.budget = {Budget::Kind::kDistance, b};
      const PlanJobResult r = planJob(p, o);
      s.x.push_back(b);
      s.y.push_back(r.plan.objective);
      table[m].push_back(r.plan.objective);
      char line[256];
      std::snprintf(line, sizeof(line), "%s,%.0f,%.2f,%zu,%.1f,%.1f,%.2f,%s\n", m.c_str(), b, r.plan.objective,
                    r.plan.captures(), r.plan.length_m, r.plan.total_time_s, r.plan.planning_s,
                    r.check_errors.empty() ? "ok" : "FAILED");
      csv_text += line;
      std::printf("  %-14s %6.0f m: objective %9.1f, %4zu captures, %6.1f m, planning %6.2f s%s\n", m.c_str(), b,
                  r.plan.objective, r.plan.captures(), r.plan.length_m, r.plan.planning_s,
                  r.check_errors.empty() ? "" : " RECHECK FAILED");
      std::fflush(stdout);
    }
    series[m] = s;
  }
  for (const std::string& m : methods) {
    md += "| " + m + " |";
    for (size_t i = 0; i < budgets.size(); ++i) {
      double best = 0;
      for (const auto& [name, values] : table) best = std::max(best, values[i]);
      char cell[64];
      std::snprintf(cell, sizeof(cell), table[m][i] >= best - 1e-9 ? " **%.1f** |" : " %.1f |", table[m][i]);
      md += cell;
    }
    md += "\n";
  }
  std::vector<Series> ordered;
  for (const std::string& m : methods) ordered.push_back(series[m]);
  std::string name = p.job().scene.name;
  for (char& c : name)
    if (c == '/' || c == ':' || c == '.') c = '_';
  const std::string base = out_dir + "/" + name;
  writeFileAtomic(base + ".csv", [&](std::ostream& o) { o << csv_text; });
  writeFileAtomic(base + ".md", [&](std::ostream& o) { o << md; });
  lineChart(base + ".png", "objective vs budget: " + p.job().scene.name, "budget (m)", "objective", ordered);
  std::printf("\n%s\nwrote %s.{csv,md,png} (%.0f s total)\n", md.c_str(), base.c_str(), total.seconds());
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_planner: %s\n", e.what());
    return 2;
  }
}
