// plan3d: viewpoint and trajectory planning for aerial multi-view stereo (after Plan3D, Hepp,
// Niessner, Hilliges, ACM TOG 2018). One binary, one subcommand per job.
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"

int main(int argc, char** argv) {
  CLI::App app{"plan3d: plans camera-drone flights for 3D reconstruction of buildings"};
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (0 = all cores)")
      ->envname("PLAN3D_THREADS")
      ->capture_default_str();
  std::unique_ptr<plan3d::ThreadLimit> limit;
  app.parse_complete_callback([&] { limit = std::make_unique<plan3d::ThreadLimit>(threads); });
  plan3d::cli::addMapCommand(app, &threads);
  plan3d::cli::addGraphCommand(app);
  plan3d::cli::addPlanCommand(app);
  plan3d::cli::addEvalCommand(app);
  plan3d::cli::addBenchCommand(app);
  plan3d::cli::addExportCommands(app);
#ifdef PLAN3D_WITH_DDS
  plan3d::cli::addDdsCommands(app);
  plan3d::cli::addFlyCommand(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const plan3d::cli::Unanswered& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return e.exit_code;
  } catch (const plan3d::InputError& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
