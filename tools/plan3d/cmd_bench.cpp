// plan3d bench: every method at the same budget, each planned and evaluated (the paper's Tables
// 2-4): a Markdown table, a CSV, an objective-vs-budget chart and a top-down picture per plan.
#include <algorithm>
#include <cstdio>
#include <cctype>
#include <filesystem>
#include <map>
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
  PrepareOptions prepare;
  PlanJobOptions plan;  ///< every row's settings; the method is the row's
  EvalParams eval;
  std::string out = "out/bench";
  std::string methods;
  std::string fractions = "0.25,0.5,0.75,1";
  /// The chart's MILP runs get less time: three more full-time runs were most of a bench's time.
  double chart_milp_time_s = 30;
  /// More evaluations of the same plans: each noise seed's tables go to the folder at its index.
  std::vector<uint64_t> more_noise_seeds;
  std::vector<std::string> more_out;
};

struct Variant {
  std::string name;  ///< as in the paper's tables
  PlanJobOptions options;
};

/// The table's rows, from the method table (those --methods names), for a ROI, its ground height
/// and the scoring's range (m).
std::vector<Variant> variants(const Box3& roi, double ground, double scoring_range_m, const Args& a) {
  std::vector<std::string> want;
  if (!a.methods.empty()) {
    std::stringstream s(a.methods);
    std::string m;
    while (std::getline(s, m, ',')) want.push_back(m);
  }
  auto wanted = [&](const std::string& method, const std::string& name) {
    return want.empty() || std::find(want.begin(), want.end(), method) != want.end() ||
           std::find(want.begin(), want.end(), name) != want.end();
  };
  std::vector<Variant> v;
  for (const PlanMethod& m : planMethods()) {
    if (!m.in_bench) continue;
    PlanJobOptions o = a.plan;
    o.method = m.name;
    if (m.pattern) {
      for (const auto& [name, size] : benchPatternSizes(*m.pattern, m.name, roi, ground,
                                                        a.plan.pattern.look_within_m.value_or(scoring_range_m))) {
        o.pattern = size;
        if (wanted(m.name, name)) v.push_back({name, o});
      }
    } else if (wanted(m.name, m.label)) {
      v.push_back({m.label, o});
    }
  }
  if (v.empty()) throw InputError("--methods", a.methods, "matches no method (known: " + planMethodNames() + ")");
  return v;
}

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
  return out;
}

// Checks everything that can be wrong with the options, before minutes of map and graph.
std::vector<double> checkArgs(const Args& a, EvalParams* eval_params) {
  a.plan.check();
  requirePositive(a.chart_milp_time_s, "--chart-milp-time");
  std::vector<double> fractions = parseNumbers(a.fractions, "--budget-fractions");
  for (double f : fractions) requireInRange(f, 0.01, 10.0, "--budget-fractions");
  if (a.more_noise_seeds.size() != a.more_out.size())
    throw InputError("--more-out", toText(a.more_out.size()) + " folders",
                     "must name one folder per --more-noise-seeds seed (" + toText(a.more_noise_seeds.size()) + ")");
  for (size_t i = 0; i < a.more_out.size(); ++i) {
    if (a.more_noise_seeds[i] == a.eval.fusion.seed ||
        std::count(a.more_noise_seeds.begin(), a.more_noise_seeds.begin() + static_cast<long>(i), a.more_noise_seeds[i]))
      throw InputError("--more-noise-seeds", toText(a.more_noise_seeds[i]), "repeats a noise seed of this run");
    const auto folder = [](const std::string& x) {  // "a/b/", "a//b" and "./a/b" are one folder
      std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(x));
      return p.filename().empty() ? p.parent_path() : p;
    };
    const auto same = [&](const std::string& x) { return folder(x) == folder(a.more_out[i]); };
    if (a.more_out[i].empty() || same(a.out) ||
        std::any_of(a.more_out.begin(), a.more_out.begin() + static_cast<long>(i), same))
      throw InputError("--more-out", a.more_out[i], "must be a folder of its own (not --out, not repeated)");
  }
  variants(Box3(Vec3::Zero(), Vec3::Ones()), 0.0, a.prepare.graph.scoring.max_range_m, a);
  *eval_params = a.eval;
  eval_params->camera = a.prepare.scan.camera.intrinsics();
  eval_params->check();
  return fractions;
}

// Everything in the scene that is not ground, seen from above.
TopDownInput topDownScene(const Job& job) {
  TopDownInput top;
  top.roi = job.roi.bounds();
  for (size_t i = 0; i < job.scene.mesh.triangles.size(); ++i) {
    const auto& t = job.scene.mesh.triangles[i];
    std::array<Vec2, 3> tri;
    bool ground = true;
    for (int k = 0; k < 3; ++k) {
      tri[k] = job.scene.mesh.vertices_m[t[k]].head<2>().cast<double>();
      ground &= std::abs(job.scene.mesh.vertices_m[t[k]].z() - job.scene.ground_z_m) < 0.05;
    }
    if (!ground) top.triangles.push_back(tri);
  }
  return top;
}

// One row of the table: the plan, its evaluation, and what the run prints and writes of it.
struct Row {
  std::string name;
  Scores s;
  double objective = 0;
  size_t captures = 0, matching = 0;
  double length = 0, time = 0, planning = 0;
  bool recheck_ok = true;
};

std::string csvLine(const Row& r) {
  char line[512];
  std::snprintf(line, sizeof(line), "%s,%.2f,%.2f,%.2f,%.2f,%zu,%zu,%.1f,%.1f,%.2f,%s\n", r.name.c_str(), r.s.precision,
                r.s.recall, r.s.fscore, r.objective, r.captures, r.matching, r.length, r.time, r.planning,
                r.recheck_ok ? "ok" : "FAILED");
  return line;
}

// The plan's path and views over the scene, seen from above.
void writePicture(const std::string& path, TopDownInput pic, const Row& row, const Plan& plan) {
  pic.title = row.name + ": F " + toText(std::round(row.s.fscore * 10) / 10) + "%, " + toText(row.captures) +
              " views, " + toText(std::round(plan.length_m)) + " m";
  for (const auto& seg : plan.segments)
    for (const Vec3& q : seg) pic.path.push_back(q.head<2>());
  for (const PlanViewpoint& pv : plan.viewpoints)
    (pv.type == PlanViewpoint::Type::kMatching ? pic.matching : pic.captures).push_back(pv.pose.position_m.head<2>());
  topDownView(path, pic);
}

// The objective of the method at fractions of the budget (planning only; the full budget's is known).
Series objectiveCurve(Preparation& p, const Variant& v, const Args& a, const std::vector<double>& fractions,
                      double full_objective) {
  Series curve;
  curve.name = v.name;
  for (double f : fractions) {
    PlanJobOptions o = v.options;
    o.budget.value = a.plan.budget.value * f;
    o.optimiser.milp.time_limit_s = std::min(a.plan.optimiser.milp.time_limit_s, a.chart_milp_time_s);
    curve.x.push_back(o.budget.value);
    curve.y.push_back(f == 1.0 ? full_objective : planJob(p, o).plan.objective);
  }
  return curve;
}

// The paper's table: the best precision, recall and F-score in bold.
std::string resultsTable(const std::vector<Row>& rows, const std::string& heading) {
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
  std::string md = heading +
                   "\n\n| Method | Precision | Recall | F-Score | objective | views | length (m) |\n"
                   "|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    char tail[128];
    std::snprintf(tail, sizeof(tail), " | %.0f | %zu+%zu | %.0f |\n", r.objective, r.captures, r.matching, r.length);
    md += "| " + r.name + " | " + cell(r.s.precision, best_p) + " | " + cell(r.s.recall, best_r) + " | " +
          cell(r.s.fscore, best_f) + tail;
  }
  return md;
}

// One evaluation of every plan: a noise seed, the folder its tables go to and what it has so far.
// The evaluation is deterministic in the captures (in order) and the noise seed, so a plan
// another method already gave (the portfolio's is always one of its seeds') is not rendered,
// fused and scored again: its result is reused, named in the log.
struct Output {
  EvalParams params;
  std::string dir;
  std::string log;  // the lines printed for it (the extra outputs' bench.txt)
  std::string csv =
      "method,precision,recall,fscore,objective,captures,matching,length_m,total_time_s,planning_s,recheck\n";
  std::vector<Row> rows;
  std::vector<Series> curves;
  struct Evaluated {
    std::vector<ViewPose> captures;
    EvalResult result;
    std::string method;
  };
  std::vector<Evaluated> evaluated;
};

bool samePoses(const std::vector<ViewPose>& x, const std::vector<ViewPose>& y) {
  if (x.size() != y.size()) return false;
  for (size_t i = 0; i < x.size(); ++i)
    if (x[i].position_m != y[i].position_m || x[i].yaw_rad != y[i].yaw_rad || x[i].pitch_rad != y[i].pitch_rad)
      return false;
  return true;
}

void run(const Args& a) {
  Stopwatch total;
  EvalParams eval_params;
  const std::vector<double> fractions = checkArgs(a, &eval_params);
  // The plans do not depend on the noise seed: with --more-noise-seeds each is planned once and
  // evaluated under every seed, into its own folder (the protocol's noise cells of a graph seed).
  std::vector<Output> outputs(1 + a.more_noise_seeds.size());
  for (size_t i = 0; i < outputs.size(); ++i) {
    outputs[i].params = eval_params;
    if (i > 0) outputs[i].params.fusion.seed = a.more_noise_seeds[i - 1];
    outputs[i].dir = i == 0 ? a.out : a.more_out[i - 1];
  }
  auto tell = [&](Output& out, const std::string& line) {
    if (&out == &outputs[0]) say(line);
    out.log += line + "\n";
  };
  Preparation p(a.prepare, scoringProgress());
  const ViewpointGraph& graph = p.graph();
  const Job& job = p.job();
  const double prepare_s = total.seconds();
  const std::string budget = toText(a.plan.budget.value) + " " + a.plan.budget.unit();
  for (Output& out : outputs)
    tell(out, "bench: " + job.scene.name + ", " + toText(graph.nodeCount()) + " candidates, budget " + budget +
                  ", noise seed " + toText(out.params.fusion.seed) + "; ground truth ...");
  const GroundTruth gt = makeGroundTruth(job, eval_params, false);  // the same for every noise seed
  for (Output& out : outputs)
    tell(out, "  map and graph " + toText(std::round(prepare_s)) + " s, ground truth " + toText(gt.resampled.size()) +
                  " points from " + toText(gt.raw_points) + " samples " + toText(std::round(gt.seconds)) + " s");
  const MeshRaycaster scene(job.scene.mesh);
  const TopDownInput top = topDownScene(job);

  // Every variant plans on the same preparation and options but its method, so a method's path
  // as published is planned once: its +improved row (and the portfolio, from the recursion's)
  // improves that path. It saves the MILP's second CBC run, and the rows then show exactly what
  // the help adds to the published path.
  std::map<std::string, ViewpointPath> published;
  for (const Variant& v : variants(job.roi.bounds(), job.scene.ground_z_m, p.graphOptions().scoring.max_range_m, a)) {
    const PlanMethod& method = findPlanMethod(v.options.method);
    const auto given = published.find(method.improves);
    const bool handed = !method.improves.empty() && given != published.end();
    const PlanJobResult r = planJob(p, v.options, {}, handed ? &given->second : nullptr);
    if (!r.published.method.empty()) published.emplace(r.published.method, r.published);
    const Plan& plan = r.plan;
    const std::vector<ViewPose> captures = captureViews(plan);
    Stopwatch chart_watch;
    Series curve = objectiveCurve(p, v, a, fractions, plan.objective);
    const double chart_s = chart_watch.seconds();
    for (Output& out : outputs) {
      writeJsonFile(out.dir + "/plan_" + slug(v.name) + ".json", planToJson(plan, r.check_errors));
      std::string reused;
      EvalResult e;
      for (const Output::Evaluated& done : out.evaluated)
        if (samePoses(done.captures, captures)) {
          e = done.result;
          e.total_s = 0;
          reused = done.method;
          break;
        }
      if (reused.empty()) {
        e = evaluateViews(job, scene, captures, gt, out.params, false);
        out.evaluated.push_back({captures, e, v.name});
      }
      const size_t caps = plan.captures();
      const Row row{v.name,           e.scores,          plan.objective,   caps, plan.viewpoints.size() - caps,
                    plan.length_m,    plan.total_time_s, plan.planning_s, r.check_errors.empty()};
      out.rows.push_back(row);
      out.csv += csvLine(row);
      out.curves.push_back(curve);
      writePicture(out.dir + "/plan_" + slug(v.name) + ".png", top, row, plan);
      char line[512];
      std::snprintf(line, sizeof(line),
                    "  %-26s P %5.1f  R %5.1f  F %5.1f | objective %9.1f, %3zu views, %6.0f m, planned %5.1f s, "
                    "evaluated %5.1f s, chart %5.1f s%s%s%s",
                    v.name.c_str(), e.scores.precision, e.scores.recall, e.scores.fscore, plan.objective, caps,
                    plan.length_m, plan.planning_s, e.total_s, chart_s, row.recheck_ok ? "" : "  RECHECK FAILED",
                    handed ? ("  (improved " + method.improves + "'s planned path)").c_str() : "",
                    (reused.empty() ? "" : "  (the plan of " + reused + ": its evaluation)").c_str());
      tell(out, line);
    }
  }
  // Written last folder first: the first one's results.csv says the whole run is done (the
  // protocol resumes on it); in each folder its log comes before its results.csv. An extra
  // folder's time is in the first one's total, not counted twice.
  const std::string heading =
      "Scene `" + job.scene.name + "`, budget " + budget + ", " + toText(graph.nodeCount()) + " candidates.";
  for (size_t i = outputs.size(); i-- > 0;) {
    Output& out = outputs[i];
    const std::string md = resultsTable(out.rows, heading);
    const std::string wrote =
        "\n" + md + "\nwrote " + out.dir + "/{results.md,results.csv,objective.png,plan_*.png,plan_*.json}";
    if (i > 0) {
      tell(out, wrote + "; planned in the run writing " + a.out + ", whose time includes this one's (0 s)");
      writeFileAtomic(out.dir + "/bench.txt", [&](std::ostream& o) { o << out.log; });
    } else {
      say(wrote + " (" + toText(std::round(total.seconds())) + " s)");  // the caller's log of the run
    }
    writeFileAtomic(out.dir + "/results.md", [&](std::ostream& o) { o << md; });
    lineChart(out.dir + "/objective.png", "objective vs budget", "budget (m)", "objective", out.curves);
    writeFileAtomic(out.dir + "/results.csv", [&](std::ostream& o) { o << out.csv; });
  }
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("bench", "Plan and evaluate every method at one budget (the paper's tables)");
  bindFields(*cmd, args->prepare);
  bindFields(*cmd, args->plan, {"budget", "time_limit_s", "optimiser", "objective", "assembly"});
  addBudgetAliases(*cmd, args->plan.budget);
  bindFields(*cmd, args->eval);
  cmd->add_option("--methods", args->methods,
                  "only these (method names or table names, comma separated): " + planMethodNames());
  cmd->add_option("--budget-fractions", args->fractions, "budgets of the objective chart, as fractions")
      ->capture_default_str();
  cmd->add_option("--chart-milp-time", args->chart_milp_time_s,
                  "MILP time limit of the chart's smaller budgets (s; the table's run has --milp-time)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output folder")->capture_default_str();
  cmd->add_option("--more-noise-seeds", args->more_noise_seeds,
                  "evaluate the same plans under these noise seeds too (comma separated; plans do not depend on it)")
      ->delimiter(',');
  cmd->add_option("--more-out", args->more_out, "the output folder of each --more-noise-seeds seed (comma separated)")
      ->delimiter(',');
  cmd->callback([args] { run(*args); });
}

}  // namespace plan3d::cli
