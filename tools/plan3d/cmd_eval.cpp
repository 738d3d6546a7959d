// plan3d eval: render the plan's capture views from the ground-truth mesh, fuse, and score the
// reconstruction (precision / recall / F-score, Tanks and Temples style).
#include <cstdio>
#include <memory>

#include "cli_common.hpp"
#include "core/timer.hpp"
#include "io/plan_json.hpp"
#include "io/ply.hpp"
#include "pipeline/evaluate.hpp"

namespace plan3d::cli {
namespace {

struct Args {
  SiteOptions site;
  ScanOptions scan;
  EvalParams eval;
  std::vector<std::string> plan_files;  ///< the flights made: their captures are evaluated together
  std::string json;
  std::string save_clouds;
  bool with_initial = false;
};

void run(const Args& a) {
  Stopwatch total;
  EvalParams params = a.eval;
  params.camera = a.scan.camera.intrinsics();
  params.check();  // bad options fail first, fast
  a.scan.check();
  const Job job = loadJob(a.site);
  std::vector<ViewPose> views;
  Plan plan;
  for (const std::string& f : a.plan_files) {
    plan = loadPlan(f);
    const std::vector<ViewPose> v = captureViews(plan);
    views.insert(views.end(), v.begin(), v.end());
  }
  size_t initial = 0;
  if (a.with_initial) {
    const InitialScan scan = runInitialScan(job, a.scan);
    initial = scan.views.size();
    views.insert(views.end(), scan.views.begin(), scan.views.end());
  }
  const GroundTruth gt = makeGroundTruth(job, params, !a.save_clouds.empty());
  const MeshRaycaster scene(job.scene.mesh);
  const EvalResult r = evaluateViews(job, scene, views, gt, params, !a.save_clouds.empty());
  if (!a.save_clouds.empty()) {
    writePly(a.save_clouds + "/fused.ply", r.fused);
    writePly(a.save_clouds + "/gt.ply", gt.raw);
    writePly(a.save_clouds + "/gt_resampled.ply", gt.resampled);  // recall's reference
  }
  Json j = evalToJson(r, gt, params);
  j["scene"] = job.scene.name;
  j["plan"] = a.plan_files.size() == 1 ? Json(a.plan_files[0]) : Json(a.plan_files);
  j["method"] = plan.method;
  j["capture_views"] = views.size() - initial;
  j["initial_views"] = initial;
  j["timings_s"]["total"] = total.seconds();
  if (!a.json.empty()) writeJsonFile(a.json, j);
  char line[512];
  std::snprintf(line, sizeof(line),
                "eval: %s (%s), %zu views%s: precision %.1f%%, recall %.1f%%, F-score %.1f%%\n"
                "points: %zu fused in the ROI (%zu resampled), ground truth %zu (%zu resampled, spacing %.4f m)\n"
                "%.1f s total%s%s",
                a.plan_files.back().c_str(), plan.method.c_str(), views.size(), a.with_initial ? " incl. the initial scan" : "",
                r.scores.precision, r.scores.recall, r.scores.fscore, r.fused_points, r.scores.reconstructed_points,
                gt.raw_points, r.scores.ground_truth_points, gt.mean_spacing_m, total.seconds(),
                a.json.empty() ? "" : "; wrote ", a.json.c_str());
  say(line);
}

}  // namespace

Json evalToJson(const EvalResult& r, const GroundTruth& gt, const EvalParams& params) {
  Json j;
  j["precision"] = r.scores.precision;
  j["recall"] = r.scores.recall;
  j["fscore"] = r.scores.fscore;
  j["points"] = {{"measurements", r.raw_points},
                 {"fused", r.fused_points},
                 {"reconstructed", r.scores.reconstructed_points},
                 {"ground_truth_samples", gt.raw_points},
                 {"ground_truth", r.scores.ground_truth_points},
                 {"ground_truth_hidden", gt.hidden_points}};
  j["ground_truth_spacing_m"] = {{"step", gt.spacing_m}, {"mean_nearest_neighbour", gt.mean_spacing_m}};
  j["params"] = optionsToJson(params);
  j["timings_s"] = {{"ground_truth", gt.seconds}, {"fusion", r.fuse_s}, {"scoring", r.score_s}};
  return j;
}

void addEvalCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval", "Score a plan: render, fuse, precision / recall / F-score vs the mesh");
  bindFields(*cmd, args->site);
  bindFields(*cmd, args->scan);
  bindFields(*cmd, args->eval);
  cmd->add_option("--plan", args->plan_files,
                  "plan.json to evaluate; repeatable: the captures of every flight given, together")
      ->required();
  cmd->add_option("--json", args->json, "JSON results to write");
  cmd->add_option("--save-clouds", args->save_clouds, "write fused.ply and gt.ply (before resampling) and gt_resampled.ply (recall's reference) here");
  cmd->add_flag("--with-initial", args->with_initial, "also use the initial scan's images");
  cmd->callback([args] { run(*args); });
}

}  // namespace plan3d::cli
