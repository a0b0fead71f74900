// gpeio merge: the options; the harness library (gpeio::harness, merge.h) joins the montecarlo
// shard folders of one study into one study folder.
#include "commands.h"
#include "gpeio/harness/merge.h"

namespace gpeio::tools {

void registerMerge(CLI::App& app, std::shared_ptr<CommandResult> result) {
  auto out = std::make_shared<std::string>();
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto force = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("merge", "Merge montecarlo shard folders of one study");
  cmd->add_option("--out", *out, "Merged study folder (must not exist unless --force)")->required();
  cmd->add_option("shards", *inputs, "Shard output folders")->required()->check(CLI::ExistingDirectory);
  cmd->add_flag("--force", *force, "Replace an existing --out");
  cmd->callback([=] { result->exit_code = harness::mergeStudy(*out, *inputs, *force); });
}

}  // namespace gpeio::tools
