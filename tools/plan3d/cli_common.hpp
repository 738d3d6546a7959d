#pragma once
/// What the plan3d subcommands share: their options are the core's option structs, bound
/// field by field (bind.hpp), and the pipeline's stages (pipeline/prepare.hpp).

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bind.hpp"
#include "io/graph_file.hpp"
#include "io/json_io.hpp"
#include "pipeline/evaluate.hpp"
#include "pipeline/plan_job.hpp"
#include "pipeline/prepare.hpp"

namespace plan3d::cli {

/// A call that ended without an answer. main() exits with `exit_code`, so that a script can tell
/// "try again" from a failure (1) or a bad input (2): kNoAnswer when no service, no reply within
/// the timeout or the service left the domain; kInterrupted on Ctrl-C / SIGTERM (128 + SIGINT,
/// as shells report it).
struct Unanswered : std::runtime_error {
  enum Code { kNoAnswer = 3, kInterrupted = 130 };
  Unanswered(Code c, const std::string& what) : std::runtime_error(what), exit_code(c) {}
  int exit_code;
};

/// The PrepareOptions keys each command binds.
inline const std::vector<std::string> kMapKeys = {"site", "scan", "resolution_m", "max_range_m", "bounded_map"};
inline const std::vector<std::string> kGraphKeys = {"site",        "scan",  "resolution_m", "max_range_m",
                                                    "bounded_map", "graph", "map_file"};

/// --budget-m X and --budget-s X: a distance or flight-time budget (sugar for --budget-kind and --budget).
void addBudgetAliases(CLI::App& cmd, Budget& budget);

/// Prints scoring progress to stderr.
Preparation::Progress scoringProgress();

/// JSON summary of a graph build.
Json graphSummary(Preparation& p, bool list);

Json evalToJson(const EvalResult& r, const GroundTruth& gt, const EvalParams& params);

/// Prints a line to stdout and flushes (progress that a user watches).
void say(const std::string& line);

void addMapCommand(CLI::App& app, int* threads);
void addGraphCommand(CLI::App& app);
void addPlanCommand(CLI::App& app);
void addEvalCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);
/// plan3d export and plan3d pattern: missions and map layers in WGS84 (cmd_export.cpp).
void addExportCommands(CLI::App& app);
void addDdsCommands(CLI::App& app);
/// plan3d fly: a simulated drone publishing depth images, camera info and poses (DDS).
void addFlyCommand(CLI::App& app);

}  // namespace plan3d::cli
