// gpeio settings: the back-end's settings table (gpeio/backend/backend_settings.h), as the
// `--set` keys with their docs, or as the Markdown reference of tools/README.md; with
// --frontend the front-end's table of estimator/frontend/README.md
// (gpeio/frontend/settings_table.h).
#include <iostream>

#include "commands.h"

#if GPEIO_HAVE_BACKEND
#include "gpeio/backend/backend_settings.h"
#endif
#if GPEIO_HAVE_FRONTEND
#include "gpeio/frontend/settings_table.h"
#endif

namespace gpeio::tools {

void registerSettings(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "settings", "List the back-end settings (gpeio run --set keys) and the named profiles, or "
                  "the front-end's settings (--frontend)");
  auto markdown = std::make_shared<bool>(false);
  auto frontend = std::make_shared<bool>(false);
#if GPEIO_HAVE_BACKEND
  cmd->add_flag("--markdown", *markdown, "Print the settings table of tools/README.md instead");
#endif
#if GPEIO_HAVE_FRONTEND
  cmd->add_flag("--frontend", *frontend,
                "Print the front-end's settings table of estimator/frontend/README.md instead "
                "(TrackerConfig, FeatureManagerConfig: default, unit, meaning)");
#endif
  cmd->callback([markdown, frontend, result] {
#if GPEIO_HAVE_FRONTEND
    if (*frontend) {
      std::cout << frontend::frontendSettingsMarkdown();
      result->exit_code = 0;
      return;
    }
#endif
#if GPEIO_HAVE_BACKEND
    if (*markdown) {
      std::cout << backend::settingsMarkdown();
    } else {
      for (const backend::Setting& s : backend::backendSettings())
        std::cout << s.key << ": " << backend::settingHelp(s) << "\n";
      for (const std::string& p : backend::profileNames()) {
        std::cout << "--profile " << p << ":";
        for (const std::string& a : backend::profileAssignments(p)) std::cout << " " << a;
        std::cout << "\n";
      }
    }
    result->exit_code = 0;
#else
    (void)markdown;
    std::cerr << "gpeio settings: built without the back-end\n";
    result->exit_code = 2;
#endif
  });
}

}  // namespace gpeio::tools
