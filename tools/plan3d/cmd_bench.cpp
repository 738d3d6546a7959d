// plan3d bench: every method at the same budget, each planned and evaluated (the paper's Tables
// 2-4): a Markdown table, a CSV, an objective-vs-budget chart and a top-down picture per plan.
#include <algorithm>
#include <cstdio>
#include <cctype>
#include <memory>
#include <sstream>

#include "cli_common.hpp"
#include "core/files.hpp"
#include "core/timer.hpp"
#include "io/plan_json.hpp"
#include "io/plot.hpp"
#include "pipeline/plan_job.hpp"

namespace plan3d::cli {
namespace {

struct Args {
  SiteArgs site;
  ScanArgs scan;
  GraphArgs graph;
  EvalArgs eval;
  std::string map_file, graph_file;
  std::string out = "out/bench";
  double budget_m = 900;
  std::string methods;
  std::string fractions = "0.25,0.5,0.75,1";
  double milp_time_s = 120;
  /// The chart's MILP runs get less time: three more 120 s runs were most of a bench's time.
  double chart_milp_time_s = 30;
  int local_search_moves = 1000;
  std::string objective = ObjectiveParams{}.model;
};

struct Variant {
  std::string name;  ///< as in the paper's tables
  PlanJobOptions options;
};

/// The methods of the table (those --methods names), for a ROI and its ground height.
std::vector<Variant> variants(const Box3& roi, double ground, const Args& a) {
  const double top = roi.max_m.z() - ground;
  const double diag_xy = roi.size().head<2>().norm(), extent = std::max(roi.size().x(), roi.size().y());
  auto base = [&](const std::string& method) {
    PlanJobOptions o;
    o.method = method;
    o.budget = {Budget::Kind::kDistance, a.budget_m};
    o.milp.time_limit_s = a.milp_time_s;
    o.local_search_moves = a.local_search_moves;
    o.objective.model = a.objective;
    o.assembly.alpha = a.graph.alpha;
    return o;
  };
  std::vector<Variant> v;
  auto pattern = [&](const std::string& name, const std::string& method, int views, std::optional<double> radius,
                     std::optional<double> altitude, std::optional<double> ext) {
    PlanJobOptions o = base(method);
    o.pattern_views = views;
    o.pattern_radius_m = radius;
    o.pattern_altitude_m = altitude;
    o.pattern_extent_m = ext;
    v.push_back({name, o});
  };
  // Small patterns fly close and low, large ones as a cautious pilot would.
  pattern("small circle", "circle", 48, 0.5 * diag_xy + 4, top + 4, std::nullopt);
  pattern("large circle", "circle", 48, 0.5 * diag_xy + std::max(8.0, 0.25 * extent), top + std::max(8.0, 0.25 * extent),
          std::nullopt);
  pattern("small meander", "meander", 48, std::nullopt, top + 5, roi.size().head<2>().maxCoeff() + 4);
  pattern("large meander", "meander", 48, std::nullopt, top + std::max(10.0, 0.3 * extent), extent + 10);
  pattern("small hemisphere", "hemisphere", 60, 0.5 * roi.size().norm() + 4, std::nullopt, std::nullopt);
  pattern("large hemisphere", "hemisphere", 60, 0.5 * roi.size().norm() + 12, std::nullopt, std::nullopt);
  v.push_back({"greedy (next best view)", base("greedy")});
  v.push_back({"cost-benefit", base("cost-benefit")});
  v.push_back({"greedy tour (prototype)", base("greedy-tour")});
  v.push_back({"Roberts et al. style MILP", base("milp")});
  v.push_back({"recursive greedy (ours)", base("recursive")});
  if (!a.methods.empty()) {
    std::vector<Variant> chosen;
    std::stringstream s(a.methods);
    std::string m;
    std::vector<std::string> want;
    while (std::getline(s, m, ',')) want.push_back(m);
    for (const Variant& x : v)
      if (std::find(want.begin(), want.end(), x.options.method) != want.end() ||
          std::find(want.begin(), want.end(), x.name) != want.end())
        chosen.push_back(x);
    if (chosen.empty()) throw InputError("--methods", a.methods, "matches no method");
    v = chosen;
  }
  return v;
}

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return out;
}

void run(const Args& a) {
  Stopwatch total;
  requirePositive(a.budget_m, "--budget-m");
  requirePositive(a.milp_time_s, "--milp-time");
  requirePositive(a.chart_milp_time_s, "--chart-milp-time");
  {
    ObjectiveParams objective;  // checked before minutes of map and graph
    objective.model = a.objective;
    objective.check();
  }
  std::vector<double> fractions;
  {
    std::stringstream s(a.fractions);
    std::string f;
    while (std::getline(s, f, ',')) {
      try {
        fractions.push_back(std::stod(f));
      } catch (const std::exception&) {
        throw InputError("--budget-fractions", a.fractions, "\"" + f + "\" is not a number");
      }
      requireInRange(fractions.back(), 0.01, 10.0, "--budget-fractions");
    }
  }
  // Bad --methods or evaluation options fail before the map and graph are built.
  variants(Box3(Vec3::Zero(), Vec3::Ones()), 0.0, a);
  const EvalParams eval_params = a.eval.toParams(a.scan.toOptions().camera);
  const PreparedJob p = prepare(a.site, a.scan, a.graph, a.map_file, a.graph_file, true);
  const double prepare_s = total.seconds();
  say("bench: " + p.job.scene.name + ", " + toText(p.graph.nodeCount()) + " candidates, budget " + toText(a.budget_m) +
      " m; ground truth ...");
  const GroundTruth gt = makeGroundTruth(p.job, eval_params, false);
  say("  map and graph " + toText(std::round(prepare_s)) + " s, ground truth " + toText(gt.resampled.size()) +
      " points from " + toText(gt.raw_points) + " samples " + toText(std::round(gt.seconds)) + " s");
  const MeshRaycaster scene(p.job.scene.mesh);
  TopDownInput top;
  top.roi = p.job.roi.bounds();
  for (size_t i = 0; i < p.job.scene.mesh.triangles.size(); ++i) {
    const auto& t = p.job.scene.mesh.triangles[i];
    std::array<Vec2, 3> tri;
    bool ground = true;
    for (int k = 0; k < 3; ++k) {
      tri[k] = p.job.scene.mesh.vertices_m[t[k]].head<2>().cast<double>();
      ground &= std::abs(p.job.scene.mesh.vertices_m[t[k]].z() - p.job.scene.ground_z_m) < 0.05;
    }
    if (!ground) top.triangles.push_back(tri);
  }

  std::string csv = "method,precision,recall,fscore,objective,captures,matching,length_m,total_time_s,planning_s,recheck\n";
  struct Row {
    std::string name;
    Scores s;
    double objective;
    size_t captures, matching;
    double length, time, planning;
  };
  std::vector<Row> rows;
  std::vector<Series> curves;
  for (const Variant& v : variants(p.job.roi.bounds(), p.job.scene.ground_z_m, a)) {
    Stopwatch w;
    const PlanJobResult r = planJob(p.job, p.graph, *p.space, *p.scoring, p.graph_options, v.options);
    const Plan& plan = r.plan;
    writeJsonFile(a.out + "/plan_" + slug(v.name) + ".json", planToJson(plan, r.check_errors));
    const EvalResult e = evaluateViews(p.job, scene, captureViews(plan), gt, eval_params, false);
    const size_t caps = plan.captures();
    rows.push_back({v.name, e.scores, plan.objective, caps, plan.viewpoints.size() - caps, plan.length_m,
                    plan.total_time_s, plan.planning_s});
    char line[512];
    std::snprintf(line, sizeof(line), "%s,%.2f,%.2f,%.2f,%.2f,%zu,%zu,%.1f,%.1f,%.2f,%s\n", v.name.c_str(),
                  e.scores.precision, e.scores.recall, e.scores.fscore, plan.objective, caps, plan.viewpoints.size() - caps,
                  plan.length_m, plan.total_time_s, plan.planning_s, r.check_errors.empty() ? "ok" : "FAILED");
    csv += line;
    // Objective over budget fractions (planning only).
    Stopwatch chart_watch;
    Series curve;
    curve.name = v.name;
    for (double f : fractions) {
      PlanJobOptions o = v.options;
      o.budget.value = a.budget_m * f;
      o.milp.time_limit_s = std::min(a.milp_time_s, a.chart_milp_time_s);
      const double obj = f == 1.0 ? plan.objective
                                  : planJob(p.job, p.graph, *p.space, *p.scoring, p.graph_options, o).plan.objective;
      curve.x.push_back(o.budget.value);
      curve.y.push_back(obj);
    }
    curves.push_back(curve);
    const double chart_s = chart_watch.seconds();
    // Top-down picture.
    TopDownInput pic = top;
    pic.title = v.name + ": F " + toText(std::round(e.scores.fscore * 10) / 10) + "%, " + toText(caps) + " views, " +
                toText(std::round(plan.length_m)) + " m";
    for (const auto& seg : plan.segments)
      for (const Vec3& q : seg) pic.path.push_back(q.head<2>());
    for (const PlanViewpoint& pv : plan.viewpoints)
      (pv.type == PlanViewpoint::Type::kMatching ? pic.matching : pic.captures).push_back(pv.pose.position_m.head<2>());
    topDownView(a.out + "/plan_" + slug(v.name) + ".png", pic);
    std::snprintf(line, sizeof(line),
                  "  %-26s P %5.1f  R %5.1f  F %5.1f | objective %9.1f, %3zu views, %6.0f m, planned %5.1f s, "
                  "evaluated %5.1f s, chart %5.1f s%s",
                  v.name.c_str(), e.scores.precision, e.scores.recall, e.scores.fscore, plan.objective, caps, plan.length_m,
                  plan.planning_s, e.total_s, chart_s, r.check_errors.empty() ? "" : "  RECHECK FAILED");
    say(line);
  }
  double best_p = 0, best_r = 0, best_f = 0;
  for (const Row& r : rows) {
    best_p = std::max(best_p, r.s.precision);
    best_r = std::max(best_r, r.s.recall);
    best_f = std::max(best_f, r.s.fscore);
  }
  auto cell = [](double v, double best) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), v >= best - 1e-9 ? "**%.1f**" : "%.1f", v);
    return std::string(buf);
  };
  std::string md = "Scene `" + p.job.scene.name + "`, budget " + toText(a.budget_m) + " m, " +
                   toText(p.graph.nodeCount()) + " candidates.\n\n| Method | Precision | Recall | F-Score | objective | views | length (m) |\n|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    char tail[128];
    std::snprintf(tail, sizeof(tail), " | %.0f | %zu+%zu | %.0f |\n", r.objective, r.captures, r.matching, r.length);
    md += "| " + r.name + " | " + cell(r.s.precision, best_p) + " | " + cell(r.s.recall, best_r) + " | " +
          cell(r.s.fscore, best_f) + tail;
  }
  writeFileAtomic(a.out + "/results.md", [&](std::ostream& o) { o << md; });
  writeFileAtomic(a.out + "/results.csv", [&](std::ostream& o) { o << csv; });
  lineChart(a.out + "/objective.png", "objective vs budget", "budget (m)", "objective", curves);
  say("\n" + md + "\nwrote " + a.out + "/{results.md,results.csv,objective.png,plan_*.png,plan_*.json} (" +
      toText(std::round(total.seconds())) + " s)");
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("bench", "Plan and evaluate every method at one budget (the paper's tables)");
  args->site.add(*cmd);
  args->scan.add(*cmd);
  args->graph.add(*cmd);
  args->eval.add(*cmd);
  cmd->add_option("--budget-m", args->budget_m, "travel budget (m)")->capture_default_str();
  cmd->add_option("--methods", args->methods, "only these (method names or table names, comma separated)");
  cmd->add_option("--budget-fractions", args->fractions, "budgets of the objective chart, as fractions")
      ->capture_default_str();
  cmd->add_option("--milp-time", args->milp_time_s, "MILP time limit (s)")->capture_default_str();
  cmd->add_option("--chart-milp-time", args->chart_milp_time_s,
                  "MILP time limit of the chart's smaller budgets (s; the table's run has --milp-time)")
      ->capture_default_str();
  cmd->add_option("--local-search", args->local_search_moves, "local search moves for ours")->capture_default_str();
  cmd->add_option("--objective", args->objective,
                  "best-views (a voxel is worth the mean of its xi best views) | paper (Eq. 4: min(1, sum)) | uncertainty")
      ->capture_default_str();
  cmd->add_option("--map", args->map_file, "reuse a saved map (.ot)");
  cmd->add_option("--graph", args->graph_file, "reuse a saved graph");
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  cmd->callback([args] { run(*args); });
}

}  // namespace plan3d::cli
