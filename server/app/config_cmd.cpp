// g2u config: print the default settings, check a settings file, or print the settings table.
#include <cstdio>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/config.hpp"

namespace g2u::app {

namespace {
constexpr const char* kUsage = R"(usage: g2u config --defaults | --check FILE | --doc

  --defaults    print the default settings as JSON (a starting point for --config FILE)
  --check FILE  validate a settings file: every field error is listed; exit 1 when invalid
  --doc         print the table of every setting (unit, range, default, meaning) as Markdown;
                docs/config.md embeds it
)";
}  // namespace

int run_config(const Args& args) {
  const Cli cli(args, {"--check"}, {"--defaults", "--doc"});
  if (cli.help()) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  if (cli.flag("--defaults")) {
    std::printf("%s\n", to_json(default_config()).dump(2).c_str());
    return kExitOk;
  }
  if (cli.flag("--doc")) {
    std::fputs(config_markdown().c_str(), stdout);
    return kExitOk;
  }
  if (const auto file = cli.get("--check")) {
    try {
      load_config_file(*file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return kExitFailure;
    }
    std::printf("%s: ok\n", file->c_str());
    return kExitOk;
  }
  throw UsageError("give --defaults, --check FILE or --doc");
}

}  // namespace g2u::app
