// Subcommand registration for the gpeio CLI. Each register function adds one subcommand
// to the app and binds its callback; the callback returns the process exit code via
// CommandResult. Keep each cmd_*.cpp small: parse options, call a library, write outputs.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>

namespace gpeio::tools {

/// Exit code slot shared by the subcommands (set by the callback that ran).
struct CommandResult {
  int exit_code = 0;
};

void registerInspect(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerConvert(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerBenchIo(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerDemo(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerEval(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerSimulate(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerBenchSim(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerBenchPreint(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerBenchInertial(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerBenchFrontend(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerBenchBackend(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerMontecarlo(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerMerge(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerReport(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerRun(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerTrack(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerEvalTracks(CLI::App& app, std::shared_ptr<CommandResult> result);

}  // namespace gpeio::tools
