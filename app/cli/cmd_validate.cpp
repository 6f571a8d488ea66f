// duet validate FILE... (or --keys-markdown)

#include <cstdio>

#include "commands.hpp"
#include "duet/error.hpp"
#include "expect.hpp"
#include "settings_table.hpp"

namespace duet::app {

void add_validate_commands(Commands& c) {
  struct Args {
    std::vector<std::string> files, sets;
    bool keys_markdown = false;
  };
  auto args = std::make_shared<Args>();

  CLI::App* validate = c.root.add_subcommand("validate", "Check scenario files without running them");
  validate->add_option("files", args->files, "Scenario files");
  validate->add_option("--set", args->sets, "Override a scenario key: KEY=VALUE");
  validate->add_flag("--keys-markdown", args->keys_markdown,
                     "Print the reference of the settings keys (the table of docs/scenarios.md) and exit");
  validate->callback([args, &c] {
    if (args->keys_markdown) {
      std::fputs(settings_markdown().c_str(), stdout);
      c.exit_code = kExitOk;
      return;
    }
    if (args->files.empty()) throw CLI::RequiredError("files");
    int bad = 0;
    for (const std::string& f : args->files) {
      try {
        load_scenario(f, args->sets);
        std::printf("%s: ok\n", f.c_str());
      } catch (const InputError& e) {
        std::fprintf(stderr, "duet: error: %s\n", e.what());
        ++bad;
      }
    }
    c.exit_code = bad ? kExitBadInput : kExitOk;
  });
}

}  // namespace duet::app
