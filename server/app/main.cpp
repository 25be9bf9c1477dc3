// g2u: the Glove2UAV console executable; dispatches to subcommands.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "app/commands.hpp"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const g2u::app::Args&);
};

const Command kCommands[] = {
    {"serve", "the console: glove in, UAV out, recording, dashboard and API", g2u::app::run_serve},
    {"replay", "re-run a recorded session through the pipeline and compare", g2u::app::run_replay},
    {"export", "write a recorded session's streams as CSV files", g2u::app::run_export},
    {"config", "print the default settings, check a settings file, or document them", g2u::app::run_config},
    {"version", "print the version", g2u::app::run_version},
    {"estimate", "run the wrist orientation estimator over an IMU CSV", g2u::app::run_estimate},
    {"glove-sim", "the virtual glove: synthetic IMUs streaming protocol v1 over UDP",
     g2u::app::run_glove_sim},
    {"glove", "pair the operator's glove: a key that authenticates its frames", g2u::app::run_glove},
    {"drone-sim", "a simulated PX4-like multicopter speaking MAVLink v2 over UDP", g2u::app::run_drone_sim},
};

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "g2u %s: Glove2UAV operator console\n\n"
               "usage: g2u COMMAND [OPTIONS]   (g2u COMMAND --help for a command's options)\n\n"
               "commands:\n",
               G2U_VERSION);
  for (const Command& c : kCommands) std::fprintf(out, "  %-12s %s\n", c.name, c.summary);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return g2u::app::kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return g2u::app::kExitOk;
  }
  if (name == "--version") {
    std::printf("g2u %s\n", G2U_VERSION);
    return g2u::app::kExitOk;
  }
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    try {
      return c.run(g2u::app::Args(argv + 2, argv + argc));
    } catch (const g2u::app::UsageError& e) {
      std::fprintf(stderr, "g2u %s: %s (see g2u %s --help)\n", c.name, e.what(), c.name);
      return g2u::app::kExitUsage;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "g2u %s: error: %s\n", c.name, e.what());
      return g2u::app::kExitFailure;
    }
  }
  std::fprintf(stderr, "g2u: unknown command '%s'\n\n", name.c_str());
  print_usage(stderr);
  return g2u::app::kExitUsage;
}
