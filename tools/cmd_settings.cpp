// gpeio settings: the back-end's settings table (gpeio/backend/backend_settings.h), as the
// `--set` keys with their docs, or as the Markdown reference of tools/README.md.
#include <iostream>

#include "commands.h"

#if GPEIO_HAVE_BACKEND
#include "gpeio/backend/backend_settings.h"
#endif

namespace gpeio::tools {

void registerSettings(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto* cmd = app.add_subcommand(
      "settings", "List the back-end settings (gpeio run --set keys) and the named profiles");
#if GPEIO_HAVE_BACKEND
  auto markdown = std::make_shared<bool>(false);
  cmd->add_flag("--markdown", *markdown, "Print the settings table of tools/README.md instead");
  cmd->callback([markdown, result] {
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
  });
#else
  cmd->callback([result] {
    std::cerr << "gpeio settings: built without the back-end\n";
    result->exit_code = 2;
  });
#endif
}

}  // namespace gpeio::tools
