// Subcommand registration for the gpeio CLI. Each register function adds one subcommand
// to the app and binds its callback; the callback returns the process exit code via
// CommandResult. Keep each cmd_*.cpp small: parse options, call a library, write outputs.
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

namespace gpeio::tools {

/// Option check: a finite number in [lo, hi] ((lo, hi] with lo_open). Unlike CLI::Range it
/// refuses NaN (every comparison with NaN is false) and inf; the error names the value and
/// the allowed range (CLI11 adds the option's name).
inline CLI::Validator finiteIn(double lo, double hi, bool lo_open = false) {
  std::ostringstream range;
  range << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
  const std::string allowed = range.str();
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        const bool parsed = !s.empty() && end == s.c_str() + s.size();
        if (parsed && std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi) return {};
        return "value '" + s + "' is not a finite number in " + allowed;
      },
      "FINITE in " + allowed);
}

/// Exit code slot shared by the subcommands (set by the callback that ran).
struct CommandResult {
  int exit_code = 0;
};

/// A command this build has not the libraries for (`missing`): listed as unavailable, and
/// refused with a message naming them (exit 2).
inline void registerUnavailable(CLI::App& app, std::shared_ptr<CommandResult> result,
                                const std::string& name, const std::string& missing) {
  app.add_subcommand(name, "(unavailable: built without " + missing + ")")->callback([=] {
    std::cerr << "gpeio " << name << ": built without " << missing << "\n";
    result->exit_code = 2;
  });
}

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
void registerBenchPipeline(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerMontecarlo(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerMerge(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerReport(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerRun(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerSettings(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerTrack(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerEvalTracks(CLI::App& app, std::shared_ptr<CommandResult> result);
void registerTable1(CLI::App& app, std::shared_ptr<CommandResult> result);

}  // namespace gpeio::tools
