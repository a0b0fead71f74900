// gpeio: event-inertial odometry with a unified Gaussian-process framework.
// `gpeio --help` lists the subcommands; `gpeio <cmd> --help` documents each.
#include <malloc.h>

#include <iostream>

#include "commands.h"
#include "gpeio/core/io/output_file.h"

int main(int argc, char** argv) {
  // The back-end allocates and frees multi-megabyte dense matrices at every solve (Ceres'
  // reduced system, the marginalization and covariance systems). With glibc's defaults those
  // go to fresh mmap pages or are trimmed back to the kernel, so every solve page-faults them
  // in again (5 % of a CT-IMU run's CPU in `perf`). Keep freed memory in the heap instead; the
  // resident size stays at the peak working set. A process-wide setting, so it lives here in
  // the executable, never in a library.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  CLI::App app{
      "gpeio: asynchronous event-inertial odometry (CT-IMU and GP-IMU twins), its simulator "
      "and its verification harness"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gpeio 0.1.0");
  auto result = std::make_shared<gpeio::tools::CommandResult>();
  gpeio::tools::registerInspect(app, result);
  gpeio::tools::registerConvert(app, result);
  gpeio::tools::registerBenchIo(app, result);
  gpeio::tools::registerDemo(app, result);
  gpeio::tools::registerEval(app, result);
  gpeio::tools::registerSimulate(app, result);
  gpeio::tools::registerBenchSim(app, result);
  gpeio::tools::registerBenchPreint(app, result);
  gpeio::tools::registerBenchInertial(app, result);
  gpeio::tools::registerBenchFrontend(app, result);
  gpeio::tools::registerBenchBackend(app, result);
  gpeio::tools::registerBenchPipeline(app, result);
  gpeio::tools::registerMontecarlo(app, result);
  gpeio::tools::registerMerge(app, result);
  gpeio::tools::registerReport(app, result);
  gpeio::tools::registerRun(app, result);
  gpeio::tools::registerSettings(app, result);
  gpeio::tools::registerTrack(app, result);
  gpeio::tools::registerEvalTracks(app, result);
  gpeio::tools::registerTable1(app, result);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const gpeio::io::OutputError& e) {
    std::cerr << "gpeio: error: " << e.what() << "\n";
    return 74;  // EX_IOERR: an output could not be written (e.g. a full disk)
  } catch (const std::exception& e) {
    std::cerr << "gpeio: error: " << e.what() << "\n";
    return 1;
  }
  return result->exit_code;
}
