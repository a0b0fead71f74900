// gpeio: event-inertial odometry with a unified Gaussian-process framework.
// `gpeio --help` lists the subcommands; `gpeio <cmd> --help` documents each.
#include <iostream>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "gpeio: asynchronous event-inertial odometry (CT-IMU and GP-IMU twins), its simulator "
      "and its verification harness"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gpeio 0.1.0");
  auto result = std::make_shared<gpeio::tools::CommandResult>();
  gpeio::tools::registerInspect(app, result);
  gpeio::tools::registerBenchIo(app, result);
  gpeio::tools::registerDemo(app, result);
  gpeio::tools::registerEval(app, result);
  gpeio::tools::registerSimulate(app, result);
  gpeio::tools::registerBenchSim(app, result);
  gpeio::tools::registerBenchPreint(app, result);
  gpeio::tools::registerBenchInertial(app, result);
  gpeio::tools::registerBenchFrontend(app, result);
  gpeio::tools::registerBenchBackend(app, result);
  gpeio::tools::registerMontecarlo(app, result);
  gpeio::tools::registerMerge(app, result);
  gpeio::tools::registerReport(app, result);
  gpeio::tools::registerRun(app, result);
  gpeio::tools::registerTrack(app, result);
  gpeio::tools::registerEvalTracks(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "gpeio: error: " << e.what() << "\n";
    return 1;
  }
  return result->exit_code;
}
